//! The demo window: winit and a wgpu surface around the [`Renderer`].
//!
//! The window animates continuously, feeds the shader Shadertoy's `iTime`,
//! `iResolution` and `iMouse`, and treats a 0×0 (minimized) window, an
//! occluded one and an outdated or lost surface as normal events: it skips
//! frames instead of failing, and stops redrawing while nothing is visible so
//! that a minimized window does not spin the CPU.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use anyhow::{anyhow, Context as _};
use winit::application::ApplicationHandler;
use winit::dpi::LogicalSize;
use winit::event::{ElementState, MouseButton, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::{Key, NamedKey};
use winit::window::{Fullscreen, Window, WindowId};

use crate::accumulate::Accumulator;
use crate::clock::AnimationClock;
use crate::config::Options;
use crate::config_watch::{ConfigChange, ConfigWatcher, POLL_INTERVAL};
use crate::file_watch::FileWatcher;
use crate::gpu::{self, Gpu};
use crate::mouse::ShadertoyMouse;
use crate::offscreen::OffscreenRenderer;
use crate::provenance::{self, Provenance};
use crate::renderer::{FrameInputs, Renderer};
use crate::shader::WgslSource;

/// The keys, for `--help`, the README and the title bar.
pub const KEY_HELP: &str =
    "Space pause, C converge (while paused), R restart, A antialiasing, Up/Down depth, S screenshot, F fullscreen, Esc quit";

/// Jittered frames the C key averages before it holds still.
pub const CONVERGE_FRAMES: u32 = 64;

/// How long a message (a saved screenshot, an error) stays in the title bar.
const MESSAGE_TIME: Duration = Duration::from_secs(4);

/// The original page's canvas size.
pub const DEFAULT_WINDOW_SIZE: (u32, u32) = (1000, 563);

/// How often the title bar's frame time is refreshed.
const TITLE_REFRESH: Duration = Duration::from_millis(500);

/// Opens the window and runs until it is closed or Esc is pressed.
/// Opens the window; with `watch`, edits of the config file apply live,
/// and with `shader_file`, edits of the shader (first read as `shader`).
pub fn run(
    options: Options,
    size: (u32, u32),
    watch: Option<ConfigWatcher>,
    shader: WgslSource,
    shader_file: Option<std::path::PathBuf>,
) -> anyhow::Result<()> {
    check_display()?;
    let event_loop = EventLoop::new()
        .map_err(|error| anyhow!("cannot open a window ({error}); to render without a display use `spheres render`"))?;
    event_loop.set_control_flow(ControlFlow::Poll);
    let shader_watch = shader_file.map(FileWatcher::new);
    let mut app = App { options, size, watch, shader, shader_watch, state: None, failure: None };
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
    options: Options,
    size: (u32, u32),
    watch: Option<ConfigWatcher>,
    /// The shader the window starts with.
    shader: WgslSource,
    shader_watch: Option<FileWatcher>,
    state: Option<WindowState>,
    /// The error that ended the event loop, reported after it returns.
    failure: Option<anyhow::Error>,
}

/// Everything that exists while the window is open.
struct WindowState {
    window: Arc<Window>,
    /// Surface, device and pipeline: replaced as a whole after a lost device.
    parts: GpuParts,
    /// The shader in force, to rebuild with after a lost device.
    shader: WgslSource,
    mouse: ShadertoyMouse,
    clock: AnimationClock,
    /// False while the window is minimized or fully covered.
    visible: bool,
    /// When the window stopped being visible, so that its clock can skip it.
    hidden_since: Option<Instant>,
    frame_times: FrameTimes,
    /// A message for the title bar and until when to show it.
    message: Option<(String, Instant)>,
    /// The inputs of the last frame drawn, for screenshots.
    last_inputs: Option<FrameInputs>,
    /// Why the config file's last edit was refused, until it is fixed.
    config_error: Option<String>,
    /// Why the shader file's last edit was refused, until it is fixed.
    shader_error: Option<String>,
    /// While paused, after C: jittered frames of the paused instant being
    /// averaged, with the inputs and options they belong to.
    converging: Option<(Accumulator, FrameInputs, Options)>,
}

/// What the window needs from the GPU, built at start and again after a
/// lost device.
struct GpuParts {
    surface: wgpu::Surface<'static>,
    surface_config: wgpu::SurfaceConfiguration,
    /// The non-sRGB view format the pipeline renders into.
    view_format: wgpu::TextureFormat,
    gpu: Gpu,
    renderer: Renderer,
    /// Set by wgpu's device-lost callback.
    device_lost: Arc<AtomicBool>,
    /// Whether the surface accepts copies, which showing the average needs.
    surface_accepts_copies: bool,
}

impl GpuParts {
    fn new(window: &Arc<Window>, options: &Options, shader: &WgslSource) -> anyhow::Result<Self> {
        let instance = gpu::new_instance();
        let surface =
            instance.create_surface(Arc::clone(window)).context("cannot create a drawing surface for the window")?;
        let gpu = Gpu::with_instance(instance, Some(&surface))?;
        let device_lost = Arc::new(AtomicBool::new(false));
        let flag = Arc::clone(&device_lost);
        gpu.device.set_device_lost_callback(move |reason, message| {
            log::error!("GPU device lost ({reason:?}): {message}");
            flag.store(true, Ordering::SeqCst);
        });
        let capabilities = surface.get_capabilities(&gpu.adapter);
        let (format, view_format) = choose_formats(&capabilities.formats).ok_or_else(|| {
            anyhow!("the window's surface offers no 8-bit RGBA or BGRA format: {:?}", capabilities.formats)
        })?;
        let physical = window.inner_size();
        // Copies into the surface show the converging average.
        let surface_accepts_copies = capabilities.usages.contains(wgpu::TextureUsages::COPY_DST);
        let usage = if surface_accepts_copies {
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_DST
        } else {
            wgpu::TextureUsages::RENDER_ATTACHMENT
        };
        let surface_config = wgpu::SurfaceConfiguration {
            usage,
            format,
            width: physical.width,
            height: physical.height,
            present_mode: wgpu::PresentMode::AutoVsync,
            desired_maximum_frame_latency: 2,
            alpha_mode: capabilities.alpha_modes.first().copied().unwrap_or(wgpu::CompositeAlphaMode::Auto),
            view_formats: if view_format == format { vec![] } else { vec![view_format] },
            ..surface
                .get_default_config(&gpu.adapter, physical.width.max(1), physical.height.max(1))
                .ok_or_else(|| anyhow!("the adapter cannot present to this window"))?
        };
        let renderer = Renderer::with_source(&gpu.device, view_format, options, shader);
        Ok(Self { surface, surface_config, view_format, gpu, renderer, device_lost, surface_accepts_copies })
    }
}

/// Frame times since the title bar was last refreshed.
struct FrameTimes {
    last_frame: Option<Instant>,
    last_title: Instant,
    milliseconds: Vec<f64>,
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.state.is_some() {
            return;
        }
        match WindowState::new(event_loop, &self.options, self.size, &self.shader) {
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
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            // Synthetic presses are keys that were already down when the
            // window gained focus: not presses meant for this window.
            WindowEvent::KeyboardInput { event, is_synthetic: false, .. } if event.state == ElementState::Pressed => {
                if event.logical_key == Key::Named(NamedKey::Escape) {
                    event_loop.exit();
                } else if !event.repeat
                    || matches!(event.logical_key, Key::Named(NamedKey::ArrowUp | NamedKey::ArrowDown))
                {
                    state.key_pressed(&event.logical_key);
                }
            }
            WindowEvent::Resized(size) => state.resize(size.width, size.height),
            WindowEvent::ScaleFactorChanged { .. } => {
                let size = state.window.inner_size();
                state.resize(size.width, size.height);
            }
            WindowEvent::Occluded(occluded) => {
                state.set_visible(!occluded && state.parts.surface_config.width > 0);
            }
            WindowEvent::CursorMoved { position, .. } => {
                let height = state.window.inner_size().height;
                state.mouse.cursor_moved(ShadertoyMouse::to_shadertoy(position.x, position.y, height));
            }
            WindowEvent::CursorLeft { .. } => state.mouse.cursor_left(),
            WindowEvent::MouseInput { state: button_state, button: MouseButton::Left, .. } => match button_state {
                ElementState::Pressed => state.mouse.button_pressed(),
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
        if let (Some(state), Some(watch)) = (self.state.as_mut(), self.watch.as_mut()) {
            match watch.poll(Instant::now()) {
                Some(ConfigChange::Applied(options)) => state.apply_config(options, watch),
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
        // until the config file is due to be looked at again.
        match self.state.as_ref() {
            Some(state) if state.visible => {
                event_loop.set_control_flow(ControlFlow::Poll);
                state.window.request_redraw();
            }
            _ if self.watch.is_some() || self.shader_watch.is_some() => {
                event_loop.set_control_flow(ControlFlow::WaitUntil(Instant::now() + POLL_INTERVAL))
            }
            _ => event_loop.set_control_flow(ControlFlow::Wait),
        }
    }
}

impl WindowState {
    fn new(
        event_loop: &ActiveEventLoop,
        options: &Options,
        size: (u32, u32),
        shader: &WgslSource,
    ) -> anyhow::Result<Self> {
        let attributes = Window::default_attributes()
            .with_title("Bouncing spheres")
            .with_inner_size(LogicalSize::new(size.0, size.1));
        let window = Arc::new(event_loop.create_window(attributes).context("cannot create the window")?);
        let parts = GpuParts::new(&window, options, shader)?;
        let physical = window.inner_size();
        let mut state = Self {
            window,
            parts,
            shader: shader.clone(),
            mouse: ShadertoyMouse::new(options.mouse_mode),
            clock: AnimationClock::new(Instant::now()),
            visible: true,
            hidden_since: None,
            frame_times: FrameTimes { last_frame: None, last_title: Instant::now(), milliseconds: Vec::new() },
            message: None,
            last_inputs: None,
            config_error: None,
            shader_error: None,
            converging: None,
        };
        state.resize(physical.width, physical.height);
        Ok(state)
    }

    /// After a lost device: a new instance, adapter, device, surface and
    /// pipeline for the same window, with the options and shader in force.
    fn recover_from_device_loss(&mut self) -> anyhow::Result<()> {
        let options = *self.parts.renderer.options();
        let parts = GpuParts::new(&self.window, &options, &self.shader)?;
        let (width, height) = (self.parts.surface_config.width, self.parts.surface_config.height);
        // The old surface goes first (field order), before its instance.
        self.parts = parts;
        self.converging = None;
        self.resize(width, height);
        let message = "the GPU device was lost; recovered with a new one".to_string();
        eprintln!("{message}");
        self.message = Some((message, Instant::now() + MESSAGE_TIME));
        Ok(())
    }

    /// After a lost surface: a new surface on the same device.
    fn recreate_surface(&mut self) -> anyhow::Result<()> {
        self.parts.surface = self
            .parts
            .gpu
            .instance
            .create_surface(Arc::clone(&self.window))
            .context("cannot create a new drawing surface for the window")?;
        let size = self.window.inner_size();
        self.resize(size.width, size.height);
        Ok(())
    }

    /// Reconfigures the surface; a 0×0 size (minimized) stops drawing until
    /// the window has an area again, since wgpu cannot configure 0×0.
    fn resize(&mut self, width: u32, height: u32) {
        if width == 0 || height == 0 {
            self.set_visible(false);
            return;
        }
        self.parts.surface_config.width = width;
        self.parts.surface_config.height = height;
        self.parts.surface.configure(&self.parts.gpu.device, &self.parts.surface_config);
        self.set_visible(true);
    }

    /// Stops or restarts drawing; the clock leaves out the hidden time, so
    /// the animation does not jump when the window comes back.
    fn set_visible(&mut self, visible: bool) {
        let now = Instant::now();
        if visible {
            if let Some(since) = self.hidden_since.take() {
                self.clock.skip(now - since);
                self.frame_times.last_frame = None;
            }
            self.window.request_redraw();
        } else if self.visible || self.hidden_since.is_none() {
            self.hidden_since.get_or_insert(now);
        }
        self.visible = visible;
    }

    /// A good edit of the config file: rebuild the pipeline with it.
    fn apply_config(&mut self, options: Options, watch: &ConfigWatcher) {
        self.parts.renderer.set_options(&self.parts.gpu.device, &options);
        self.mouse.set_mode(options.mouse_mode);
        self.config_error = None;
        let message = format!("applied {}", watch.path().display());
        eprintln!("{message}");
        self.message = Some((message, Instant::now() + MESSAGE_TIME));
        self.frame_times.last_title = Instant::now() - TITLE_REFRESH;
    }

    /// A saved shader: build it, or keep the last good pipeline and say why.
    fn reload_shader(&mut self, path: &str, contents: Option<String>) {
        let result = match contents {
            Some(code) => {
                let source = WgslSource { path: path.to_string(), code };
                let result = self.parts.renderer.set_shader(&self.parts.gpu.device, &source);
                if result.is_ok() {
                    self.shader = source;
                }
                result
            }
            None => Err(format!("{path}: cannot read the shader")),
        };
        match result {
            Ok(()) => {
                self.shader_error = None;
                let message = format!("reloaded {path}");
                eprintln!("{message}");
                self.message = Some((message, Instant::now() + MESSAGE_TIME));
            }
            Err(diagnostic) => {
                eprintln!("shader not applied, the last good one stays:\n{diagnostic}");
                // The title gets the first line: naga's "error: …".
                let first = diagnostic.lines().find(|line| !line.trim().is_empty()).unwrap_or("shader error").trim();
                self.shader_error = Some(first.to_string());
            }
        }
        self.frame_times.last_title = Instant::now() - TITLE_REFRESH;
    }

    /// A broken edit: keep the last good options, say why until fixed.
    fn refuse_config(&mut self, error: &str) {
        eprintln!("config not applied, the last good settings stay: {error}");
        self.config_error = Some(error.to_string());
        self.frame_times.last_title = Instant::now() - TITLE_REFRESH;
    }

    fn key_pressed(&mut self, key: &Key) {
        let now = Instant::now();
        let mut options = *self.parts.renderer.options();
        match key {
            Key::Named(NamedKey::Space) => self.clock.toggle_pause(now),
            Key::Named(NamedKey::ArrowUp) => options.depth = (options.depth + 1).min(16),
            Key::Named(NamedKey::ArrowDown) => options.depth = options.depth.saturating_sub(1).max(1),
            Key::Named(NamedKey::F11) => self.toggle_fullscreen(),
            Key::Character(text) => match text.to_lowercase().as_str() {
                " " => self.clock.toggle_pause(now),
                "r" => self.clock.restart(now),
                "a" => options.antialiasing_enabled = !options.antialiasing_enabled,
                "+" | "=" => options.depth = (options.depth + 1).min(16),
                "-" => options.depth = options.depth.saturating_sub(1).max(1),
                "s" => self.save_screenshot(),
                "c" => self.toggle_converging(),
                "f" => self.toggle_fullscreen(),
                // Only with SPHERES_TEST_KEYS=1: lose the device on purpose,
                // so that the tests can check the recovery.
                "l" if std::env::var_os("SPHERES_TEST_KEYS").is_some_and(|value| value == "1") => {
                    self.parts.gpu.device.destroy()
                }
                _ => {}
            },
            _ => {}
        }
        self.parts.renderer.set_options(&self.parts.gpu.device, &options);
        self.frame_times.last_title = now - TITLE_REFRESH;
    }

    /// C while paused: start (or stop) averaging jittered frames of the
    /// paused instant on screen, so that it converges towards the
    /// many-sample reference. Off by default: a paused frame stays still.
    fn toggle_converging(&mut self) {
        if self.converging.take().is_some() {
            return;
        }
        let message = if !self.clock.is_paused() {
            "converging works on a still frame: pause with Space first".to_string()
        } else if !self.parts.surface_accepts_copies {
            "this window's surface cannot show the converging frame".to_string()
        } else if let Some(inputs) = self.last_inputs {
            let options = *self.parts.renderer.options();
            let accumulator = Accumulator::new(&self.parts.gpu, &options, inputs.size)
                .map_err(|error| error.to_string())
                .and_then(|mut accumulator| {
                    // The shader on screen, which may be a reloaded --shader file.
                    accumulator.renderer_mut().renderer.set_shader(&self.parts.gpu.device, &self.shader)?;
                    Ok(accumulator)
                });
            match accumulator {
                Ok(accumulator) => {
                    self.converging = Some((accumulator, inputs, options));
                    return;
                }
                Err(error) => format!("cannot converge: {error}"),
            }
        } else {
            return;
        };
        self.message = Some((message, Instant::now() + MESSAGE_TIME));
    }

    /// Adds a frame to the converging average and copies it to `frame`;
    /// false when the inputs moved on, which ends the converging.
    fn show_converging(&mut self, frame: &wgpu::SurfaceTexture, inputs: &FrameInputs) -> bool {
        let options = *self.parts.renderer.options();
        let Some((accumulator, started, started_options)) = self.converging.as_mut() else { return false };
        if *started != *inputs || *started_options != options || !self.clock.is_paused() {
            self.converging = None;
            return false;
        }
        if accumulator.frames() < CONVERGE_FRAMES {
            if let Err(error) = accumulator.add_frame(&self.parts.gpu, inputs.time, inputs.mouse) {
                log::error!("converging stopped: {error}");
                self.converging = None;
                return false;
            }
        }
        let mut bytes = accumulator.image().into_raw();
        if matches!(self.parts.surface_config.format.remove_srgb_suffix(), wgpu::TextureFormat::Bgra8Unorm) {
            for pixel in bytes.chunks_exact_mut(4) {
                pixel.swap(0, 2);
            }
        }
        let (width, height) = inputs.size;
        self.parts.gpu.queue.write_texture(
            frame.texture.as_image_copy(),
            &bytes,
            wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(width * 4), rows_per_image: Some(height) },
            wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
        );
        true
    }

    fn toggle_fullscreen(&self) {
        let fullscreen = match self.window.fullscreen() {
            Some(_) => None,
            None => Some(Fullscreen::Borderless(None)),
        };
        self.window.set_fullscreen(fullscreen);
    }

    /// Renders the frame on screen again offscreen and writes it as a PNG
    /// with its provenance into the working directory; a failure is
    /// reported, and the window carries on.
    fn save_screenshot(&mut self) {
        let Some(inputs) = self.last_inputs else { return };
        let seconds =
            std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |since| since.as_millis());
        let path = std::path::PathBuf::from(format!("spheres-{seconds}.png"));
        let options = *self.parts.renderer.options();
        let result = OffscreenRenderer::new(&self.parts.gpu, &options, inputs.size)
            .map_err(anyhow::Error::from)
            .and_then(|mut renderer| {
                // The shader on screen, which may be a reloaded --shader file.
                renderer.renderer.set_shader(&self.parts.gpu.device, &self.shader).map_err(anyhow::Error::msg)?;
                Ok(renderer.render(&self.parts.gpu, inputs.time, inputs.mouse)?)
            })
            .and_then(|image| {
                let provenance = Provenance {
                    time: inputs.time,
                    mouse: inputs.mouse,
                    size: inputs.size,
                    options,
                    adapter: self.parts.gpu.adapter_description(),
                    accumulated_frames: 1,
                    shader: (self.shader.path != crate::shader::RAYTRACER_PATH).then(|| self.shader.path.clone()),
                };
                provenance::write_png(&path, &image, &provenance)
            });
        let message = match result {
            Ok(()) => format!("saved {}", path.display()),
            Err(error) => format!("screenshot failed: {error:#}"),
        };
        eprintln!("{message}");
        self.message = Some((message, Instant::now() + MESSAGE_TIME));
    }

    fn draw(&mut self) -> anyhow::Result<()> {
        if self.parts.device_lost.load(Ordering::SeqCst) {
            self.recover_from_device_loss()?;
        }
        if !self.visible {
            return Ok(());
        }
        let frame = match self.parts.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(frame) => frame,
            wgpu::CurrentSurfaceTexture::Suboptimal(frame) => {
                // Draw this one, then match the surface again.
                self.present(frame);
                let size = self.window.inner_size();
                self.resize(size.width, size.height);
                return Ok(());
            }
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => return Ok(()),
            wgpu::CurrentSurfaceTexture::Outdated => {
                let size = self.window.inner_size();
                self.resize(size.width, size.height);
                return Ok(());
            }
            wgpu::CurrentSurfaceTexture::Lost => {
                self.recreate_surface()?;
                return Ok(());
            }
            wgpu::CurrentSurfaceTexture::Validation => {
                // A destroyed or lost device shows up here first; polling
                // lets wgpu run the device-lost callback.
                let _ = self.parts.gpu.device.poll(wgpu::PollType::Poll);
                let errors = self.parts.gpu.take_errors();
                if self.parts.device_lost.load(Ordering::SeqCst) {
                    self.recover_from_device_loss()?;
                } else {
                    log::error!("the surface refused a frame: {}", errors.join("; "));
                }
                return Ok(());
            }
        };
        self.present(frame);
        Ok(())
    }

    fn present(&mut self, frame: wgpu::SurfaceTexture) {
        let view = frame.texture.create_view(&wgpu::TextureViewDescriptor {
            label: Some("window frame"),
            format: Some(self.parts.view_format),
            ..Default::default()
        });
        let inputs = FrameInputs {
            time: self.clock.time(Instant::now()),
            size: (self.parts.surface_config.width, self.parts.surface_config.height),
            mouse: self.mouse.uniform(),
            jitter: [0.0; 2],
        };
        if !self.show_converging(&frame, &inputs) {
            let mut encoder = self
                .parts
                .gpu
                .device
                .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("window frame") });
            self.parts.renderer.render(&self.parts.gpu.queue, &mut encoder, &view, &inputs, None);
            self.parts.gpu.queue.submit([encoder.finish()]);
        }
        self.window.pre_present_notify();
        self.parts.gpu.queue.present(frame);
        self.mouse.frame_drawn();
        self.last_inputs = Some(inputs);
        for error in self.parts.gpu.take_errors() {
            log::error!("{error}");
        }
        self.update_title();
    }

    fn update_title(&mut self) {
        let now = Instant::now();
        if let Some(last) = self.frame_times.last_frame.replace(now) {
            self.frame_times.milliseconds.push((now - last).as_secs_f64() * 1000.0);
        }
        if now - self.frame_times.last_title < TITLE_REFRESH || self.frame_times.milliseconds.is_empty() {
            return;
        }
        let times = &mut self.frame_times.milliseconds;
        times.sort_by(f64::total_cmp);
        let median = times[times.len() / 2];
        times.clear();
        self.frame_times.last_title = now;
        let options = self.parts.renderer.options();
        let status = match &self.message {
            _ if self.shader_error.is_some() => {
                format!("shader error, last good kept: {}", self.shader_error.as_deref().unwrap_or_default())
            }
            _ if self.config_error.is_some() => {
                format!("config error, last good settings kept: {}", self.config_error.as_deref().unwrap_or_default())
            }
            Some((message, until)) if *until > now => message.clone(),
            _ if self.converging.is_some() => {
                let frames = self.converging.as_ref().map_or(0, |(accumulator, _, _)| accumulator.frames());
                format!("paused, converging: {frames}/{CONVERGE_FRAMES} frames")
            }
            _ if self.clock.is_paused() => "paused".to_string(),
            _ => format!("drag to steer · {KEY_HELP}"),
        };
        self.window.set_title(&format!(
            "Bouncing spheres · {median:.1} ms ({:.0} fps) · {}×{} · AA {} · DEPTH {} · {status}",
            1000.0 / median,
            self.parts.surface_config.width,
            self.parts.surface_config.height,
            if options.antialiasing_enabled { "on" } else { "off" },
            options.depth,
        ));
    }
}

/// The surface format and the view format to render through. The original's
/// colours need a non-sRGB view; when the surface offers only sRGB formats,
/// the non-sRGB view of the same texture is used instead.
fn choose_formats(formats: &[wgpu::TextureFormat]) -> Option<(wgpu::TextureFormat, wgpu::TextureFormat)> {
    use wgpu::TextureFormat::{Bgra8Unorm, Bgra8UnormSrgb, Rgba8Unorm, Rgba8UnormSrgb};
    let linear = formats.iter().copied().find(|format| matches!(format, Bgra8Unorm | Rgba8Unorm));
    if let Some(format) = linear {
        return Some((format, format));
    }
    formats
        .iter()
        .copied()
        .find(|format| matches!(format, Bgra8UnormSrgb | Rgba8UnormSrgb))
        .map(|format| (format, format.remove_srgb_suffix()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prefers_a_linear_surface_format() {
        use wgpu::TextureFormat::{Bgra8Unorm, Bgra8UnormSrgb};
        assert_eq!(choose_formats(&[Bgra8UnormSrgb, Bgra8Unorm]), Some((Bgra8Unorm, Bgra8Unorm)));
    }

    #[test]
    fn renders_through_a_linear_view_of_an_srgb_surface() {
        use wgpu::TextureFormat::{Bgra8Unorm, Bgra8UnormSrgb, Rgba16Float};
        assert_eq!(choose_formats(&[Rgba16Float, Bgra8UnormSrgb]), Some((Bgra8UnormSrgb, Bgra8Unorm)));
        assert_eq!(choose_formats(&[Rgba16Float]), None);
    }
}
