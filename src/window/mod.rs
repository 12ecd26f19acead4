//! The demo window: winit and a wgpu surface around the renderer.
//!
//! The window animates continuously, feeds the shader Shadertoy's `iTime`,
//! `iResolution` and `iMouse`, and treats a 0×0 (minimized) window, an
//! occluded one and an outdated or lost surface as normal events: it skips
//! frames instead of failing, and stops redrawing while nothing is visible so
//! that a minimized window does not spin the CPU.
//!
//! Two rooms, as wgpu's own examples keep their framework apart from the
//! example: the host (`host`: the window, its surface and device, acquiring
//! and presenting frames, a lost device) and the app (`app`: the options,
//! the renderer, the frame budget, the keys, the panel, the title). This
//! file is the event loop between them; `surface` holds the GPU parts,
//! `keys` the bindings, `title` the status line, `frame_budget` the
//! budget's life in the window, `converge` the C key's average,
//! `screenshot` the S key, `mouse` and `clock` Shadertoy's inputs.
//! May import `config`, `gpu`, `budget`, `render` and `output`.

mod app;
mod clock;
mod converge;
mod frame_budget;
mod host;
mod keys;
mod mouse;
mod panel;
mod panel_layer;
mod screenshot;
mod surface;
mod title;

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{anyhow, Context as _};
use winit::application::ApplicationHandler;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, ControlFlow};
use winit::window::WindowId;

pub use keys::key_help;
pub use mouse::ShadertoyMouse;
pub use panel::REFRESH as PANEL_REFRESH;

use crate::config::watch::{ConfigChange, ConfigWatcher, FileWatcher, POLL_INTERVAL};
use crate::config::Options;
use crate::render::WgslSource;
use app::{DemoApp, Reply};
use host::Host;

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
    let event_loop = winit::event_loop::EventLoop::new()
        .map_err(|error| anyhow!("cannot open a window ({error}); to render without a display use `spheres render`"))?;
    event_loop.set_control_flow(ControlFlow::Poll);
    let shader_watch = setup.shader_file.clone().map(FileWatcher::new);
    let mut handler = EventLoop { setup, shader_watch, open: None, failure: None };
    event_loop.run_app(&mut handler).context("the window's event loop failed")?;
    match handler.failure {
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

struct EventLoop {
    setup: WindowSetup,
    shader_watch: Option<FileWatcher>,
    /// The host and its app, once the window is open.
    open: Option<(Host, DemoApp)>,
    /// The error that ended the event loop, reported after it returns.
    failure: Option<anyhow::Error>,
}

impl ApplicationHandler for EventLoop {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.open.is_some() {
            return;
        }
        let setup = &self.setup;
        match Host::new(event_loop, setup.size, setup.options.present_mode) {
            Ok(host) => {
                let watched = setup.watch.as_ref().map(|watch| watch.path().to_path_buf());
                let app = DemoApp::new(&host, &setup.options, &setup.shader, watched);
                host.request_redraw();
                self.open = Some((host, app));
            }
            Err(error) => {
                self.failure = Some(error);
                event_loop.exit();
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some((host, app)) = self.open.as_mut() else { return };
        let shown_again = match event {
            WindowEvent::CloseRequested => {
                event_loop.exit();
                None
            }
            WindowEvent::Resized(size) => host.resize(size.width, size.height),
            WindowEvent::ScaleFactorChanged { .. } => host.fit_to_window(),
            WindowEvent::Occluded(occluded) => host.occluded(occluded),
            WindowEvent::RedrawRequested => {
                if let Err(error) = host.draw(app) {
                    self.failure = Some(error);
                    event_loop.exit();
                }
                None
            }
            _ => {
                if app.on_event(host, &event) == Reply::Quit {
                    event_loop.exit();
                }
                None
            }
        };
        if let Some(hidden) = shown_again {
            host::App::shown_again(app, hidden);
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        if let (Some((host, app)), Some(watch)) = (self.open.as_mut(), self.setup.watch.as_mut()) {
            match watch.poll(Instant::now()) {
                Some(ConfigChange::Applied(options)) => app.apply_config(host, options, watch.path()),
                Some(ConfigChange::Refused(error)) => app.refuse_config(&error.to_string()),
                None => {}
            }
        }
        if let (Some((host, app)), Some(watch)) = (self.open.as_mut(), self.shader_watch.as_mut()) {
            if let Some(contents) = watch.poll(Instant::now()) {
                let path = watch.path().display().to_string();
                app.reload_shader(host, &path, contents);
            }
        }
        // Animate while visible; otherwise sleep until an event arrives, or
        // until a watched file is due to be looked at again.
        let watching = self.setup.watch.is_some() || self.shader_watch.is_some();
        match self.open.as_ref() {
            Some((host, app)) if host.visible() => match host.next_frame_due(app.max_fps()) {
                // MAX_FPS: wait until the next frame is due.
                Some(due) if due > Instant::now() => event_loop.set_control_flow(ControlFlow::WaitUntil(due)),
                _ => {
                    event_loop.set_control_flow(ControlFlow::Poll);
                    host.request_redraw();
                }
            },
            _ if watching => event_loop.set_control_flow(ControlFlow::WaitUntil(Instant::now() + POLL_INTERVAL)),
            _ => event_loop.set_control_flow(ControlFlow::Wait),
        }
    }
}
