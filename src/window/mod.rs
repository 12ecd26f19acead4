//! The demo window: winit and a wgpu surface around the renderer.
//!
//! The window animates continuously, feeds the shader Shadertoy's `iTime`,
//! `iResolution` and `iMouse`, and treats a 0×0 (minimized) window, an
//! occluded one and an outdated or lost surface as normal events: it skips
//! frames instead of failing, and stops redrawing while nothing is visible so
//! that a minimized window does not spin the CPU.
//!
//! This file is the event loop; `state` holds the open window and draws,
//! `surface` the GPU parts, `keys` the bindings, `title` the status line,
//! `converge` the C key's average, `mouse` and `clock` Shadertoy's inputs.
//! May import `config`, `gpu`, `render` and `output`.

mod clock;
mod converge;
mod keys;
mod mouse;
mod panel;
mod state;
mod surface;
mod title;

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{anyhow, Context as _};
use winit::application::ApplicationHandler;
use winit::event::{ElementState, MouseButton, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::window::WindowId;

pub use keys::key_help;
pub use mouse::ShadertoyMouse;

use crate::config::watch::{ConfigChange, ConfigWatcher, FileWatcher, POLL_INTERVAL};
use crate::config::Options;
use crate::render::WgslSource;
use state::WindowState;

/// The original page's canvas size.
pub const DEFAULT_WINDOW_SIZE: (u32, u32) = (1000, 563);

/// What the window starts with.
pub struct WindowSetup {
    pub options: Options,
    /// Initial size in logical pixels.
    pub size: (u32, u32),
    /// The config file and `--set` overrides, re-read when the file changes.
    pub watch: Option<ConfigWatcher>,
    pub shader: WgslSource,
    /// The `--shader` file, rebuilt when it changes.
    pub shader_file: Option<PathBuf>,
}

/// Opens the window and runs until it is closed or Esc is pressed.
pub fn run(setup: WindowSetup) -> anyhow::Result<()> {
    check_display()?;
    let event_loop = EventLoop::new()
        .map_err(|error| anyhow!("cannot open a window ({error}); to render without a display use `spheres render`"))?;
    event_loop.set_control_flow(ControlFlow::Poll);
    let shader_watch = setup.shader_file.clone().map(FileWatcher::new);
    let mut app = App { setup, shader_watch, state: None, failure: None };
    event_loop.run_app(&mut app).context("the window's event loop failed")?;
    match app.failure {
        Some(error) => Err(error),
        None => Ok(()),
    }
}

/// Fails early, with advice, when there is no display server to talk to.
fn check_display() -> anyhow::Result<()> {
    #[cfg(all(unix, not(target_os = "macos")))]
    {
        let has = |name: &str| std::env::var_os(name).is_some_and(|value| !value.is_empty());
        if !has("DISPLAY") && !has("WAYLAND_DISPLAY") {
            return Err(anyhow!(
                "no display: neither DISPLAY nor WAYLAND_DISPLAY is set. \
                 To render a frame without a window use `spheres render --out frame.png`"
            ));
        }
    }
    Ok(())
}

struct App {
    setup: WindowSetup,
    shader_watch: Option<FileWatcher>,
    state: Option<WindowState>,
    /// The error that ended the event loop, reported after it returns.
    failure: Option<anyhow::Error>,
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.state.is_some() {
            return;
        }
        let watched = self.setup.watch.as_ref().map(|watch| watch.path().to_path_buf());
        match WindowState::new(event_loop, &self.setup.options, self.setup.size, &self.setup.shader, watched) {
            Ok(state) => {
                state.window.request_redraw();
                self.state = Some(state);
            }
            Err(error) => {
                self.failure = Some(error);
                event_loop.exit();
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(state) = self.state.as_mut() else { return };
        // The panel first: a click or a key it takes is not the scene's.
        let taken = state.panel_takes(&event);
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::ModifiersChanged(modifiers) => state.modifiers = modifiers.state(),
            // Synthetic presses are keys that were already down when the
            // window gained focus: not presses meant for this window.
            WindowEvent::KeyboardInput { event, is_synthetic: false, .. }
                if event.state == ElementState::Pressed && !taken =>
            {
                if let Some(action) = keys::action_for(&event.logical_key, state.modifiers, event.repeat) {
                    if !state.perform(action) {
                        event_loop.exit();
                    }
                }
            }
            WindowEvent::Resized(size) => state.resize(size.width, size.height),
            WindowEvent::ScaleFactorChanged { .. } => {
                let size = state.window.inner_size();
                state.resize(size.width, size.height);
            }
            WindowEvent::Occluded(occluded) => {
                let has_area = state.parts.size().0 > 0;
                state.set_visible(!occluded && has_area);
            }
            WindowEvent::CursorMoved { position, .. } => {
                let height = state.window.inner_size().height;
                state.mouse.cursor_moved(ShadertoyMouse::to_shadertoy(position.x, position.y, height));
            }
            WindowEvent::CursorLeft { .. } => state.mouse.cursor_left(),
            // A press on the panel does not steer; a release always ends a drag.
            WindowEvent::MouseInput { state: button_state, button: MouseButton::Left, .. } => match button_state {
                ElementState::Pressed if !taken => state.mouse.button_pressed(),
                ElementState::Pressed => {}
                ElementState::Released => state.mouse.button_released(),
            },
            WindowEvent::RedrawRequested => {
                if let Err(error) = state.draw() {
                    self.failure = Some(error);
                    event_loop.exit();
                }
            }
            _ => {}
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        if let (Some(state), Some(watch)) = (self.state.as_mut(), self.setup.watch.as_mut()) {
            match watch.poll(Instant::now()) {
                Some(ConfigChange::Applied(options)) => state.apply_config(options, watch.path()),
                Some(ConfigChange::Refused(error)) => state.refuse_config(&error.to_string()),
                None => {}
            }
        }
        if let (Some(state), Some(watch)) = (self.state.as_mut(), self.shader_watch.as_mut()) {
            if let Some(contents) = watch.poll(Instant::now()) {
                let path = watch.path().display().to_string();
                state.reload_shader(&path, contents);
            }
        }
        // Animate while visible; otherwise sleep until an event arrives, or
        // until a watched file is due to be looked at again.
        match self.state.as_ref() {
            // MAX_FPS: wait until the next frame is due.
            Some(state) if state.visible && state.next_frame_due().is_some_and(|due| due > Instant::now()) => {
                let due = state.next_frame_due().expect("checked above");
                event_loop.set_control_flow(ControlFlow::WaitUntil(due));
            }
            Some(state) if state.visible => {
                event_loop.set_control_flow(ControlFlow::Poll);
                state.window.request_redraw();
            }
            _ if self.setup.watch.is_some() || self.shader_watch.is_some() => {
                event_loop.set_control_flow(ControlFlow::WaitUntil(Instant::now() + POLL_INTERVAL))
            }
            _ => event_loop.set_control_flow(ControlFlow::Wait),
        }
    }
}
