//! Everything that exists while the window is open, and what it does with
//! a frame: draw it, present it, or skip it (a 0×0, hidden or outdated
//! window, a lost surface or device) without failing.

use std::sync::Arc;
use std::time::Instant;

use anyhow::Context as _;
use winit::dpi::LogicalSize;
use winit::event_loop::ActiveEventLoop;
use winit::window::{Fullscreen, Window};

use super::clock::AnimationClock;
use super::converge::{Converging, CONVERGE_FRAMES};
use super::keys::{self, Action, FRAME_STEP};
use super::mouse::ShadertoyMouse;
use super::panel::{Panel, PanelRequest, PanelView};
use super::surface::GpuParts;
use super::title::{Activity, TitleBar};
use crate::budget::{BudgetController, ErrorTable, Point};
use crate::config::{AntialiasingMode, Options, PresentMode};
use crate::output::{write_png, Provenance};
use crate::render::{FrameInputs, OffscreenRenderer, Tracer as _, WgslSource, FRAME_FORMAT};

pub struct WindowState {
    pub window: Arc<Window>,
    /// Surface, device and renderer: replaced as a whole after a lost device.
    pub parts: GpuParts,
    pub mouse: ShadertoyMouse,
    clock: AnimationClock,
    /// False while the window is minimized or fully covered.
    pub visible: bool,
    /// When the window stopped being visible, so that its clock can skip it.
    hidden_since: Option<Instant>,
    title: TitleBar,
    /// The inputs of the last frame drawn, for screenshots.
    last_inputs: Option<FrameInputs>,
    /// While paused, after C.
    converging: Option<Converging>,
    /// The options panel and the help overlay; None without a font.
    panel: Option<Panel>,
    /// The keyboard's modifiers, for Shift+arrows.
    pub modifiers: winit::keyboard::ModifiersState,
    /// The config file whose next save replaces the options, for the panel.
    watched: Option<std::path::PathBuf>,
    /// When the last frame was presented, for MAX_FPS and the panel's graph.
    last_present: Option<Instant>,
    /// The options as the user set them, `PASS = "auto"` included; the
    /// renderer holds them with the pass it chose and, under a frame
    /// budget, the point the budget chose.
    asked: Options,
    /// The frame budget's controller, while `FRAME_BUDGET_MS` is above 0.
    budget: Option<BudgetController>,
    /// The budget the T key switches back on: the last one in force.
    budget_to_restore: f64,
}

/// The budget T switches on when none was set: a 60 Hz display's frame.
const DEFAULT_BUDGET_MS: f64 = 1000.0 / 60.0;

impl WindowState {
    pub fn new(
        event_loop: &ActiveEventLoop,
        options: &Options,
        size: (u32, u32),
        shader: &WgslSource,
        watched: Option<std::path::PathBuf>,
    ) -> anyhow::Result<Self> {
        let attributes = Window::default_attributes()
            .with_title("Bouncing spheres")
            .with_inner_size(LogicalSize::new(size.0, size.1));
        let window = Arc::new(event_loop.create_window(attributes).context("cannot create the window")?);
        let parts = GpuParts::new(&window, options, shader)?;
        let physical = window.inner_size();
        let now = Instant::now();
        let mut title = TitleBar::new(now);
        let panel = Panel::new(&window, &parts.gpu.device, parts.view_format)
            .map_err(|error| title.show(format!("no options panel: {error}"), now))
            .ok();
        let mut state = Self {
            window,
            parts,
            mouse: ShadertoyMouse::new(options.mouse_mode),
            clock: AnimationClock::new(now),
            visible: true,
            hidden_since: None,
            title,
            last_inputs: None,
            converging: None,
            panel,
            modifiers: winit::keyboard::ModifiersState::empty(),
            watched,
            last_present: None,
            asked: *options,
            budget: None,
            budget_to_restore: DEFAULT_BUDGET_MS,
        };
        state.title.show(state.parts.pass.choice.reason.clone(), now);
        if let Some(note) = state.parts.set_present_mode(options.present_mode) {
            state.title.show(note, now);
        }
        state.resize(physical.width, physical.height);
        state.set_options(options);
        Ok(state)
    }

    fn options(&self) -> Options {
        self.asked
    }

    /// The options the frames are drawn with: the user's, at the point the
    /// frame budget chose while there is one.
    fn drawn(&self) -> Options {
        match &self.budget {
            Some(budget) => budget.point().apply(&self.asked),
            None => self.asked,
        }
    }

    fn shader(&self) -> &WgslSource {
        self.parts.renderer.source()
    }

    /// After a lost device: a new instance, adapter, device, surface and
    /// renderer for the same window, with the options and shader in force.
    fn recover_from_device_loss(&mut self) -> anyhow::Result<()> {
        let parts = GpuParts::new(&self.window, &self.options(), &self.shader().clone())?;
        let (width, height) = self.parts.size();
        // The old surface goes first (field order), before its instance.
        self.parts = parts;
        self.converging = None;
        // Whatever lived on the old device goes with it.
        let (open, help_open) = self.panel.as_ref().map_or((false, false), |panel| (panel.open, panel.help_open));
        self.panel = Panel::new(&self.window, &self.parts.gpu.device, self.parts.view_format).ok().map(|mut panel| {
            panel.open = open;
            panel.help_open = help_open;
            panel
        });
        self.resize(width, height);
        // The new renderer has the user's options; the budget's point again.
        self.apply_drawn_options();
        self.title.show("the GPU device was lost; recovered with a new one".to_string(), Instant::now());
        Ok(())
    }

    /// Reconfigures the surface; a 0×0 size (minimized) stops drawing until
    /// the window has an area again, since wgpu cannot configure 0×0.
    pub fn resize(&mut self, width: u32, height: u32) {
        if width == 0 || height == 0 {
            self.set_visible(false);
            return;
        }
        self.parts.configure(width, height);
        self.set_visible(true);
    }

    /// Stops or restarts drawing; the clock leaves out the hidden time, so
    /// the animation does not jump when the window comes back.
    pub fn set_visible(&mut self, visible: bool) {
        let now = Instant::now();
        if visible {
            if let Some(since) = self.hidden_since.take() {
                self.clock.skip(now - since);
                self.title.forget_last_frame();
            }
            self.window.request_redraw();
        } else if self.visible || self.hidden_since.is_none() {
            self.hidden_since.get_or_insert(now);
        }
        self.visible = visible;
    }

    /// A good edit of the config file: apply it (see `set_options`).
    pub fn apply_config(&mut self, options: Options, path: &std::path::Path) {
        self.set_options(&options);
        self.title.config_error = None;
        self.title.show(format!("applied {}", path.display()), Instant::now());
    }

    /// A broken edit: keep the last good options, say why until fixed.
    pub fn refuse_config(&mut self, error: &str) {
        eprintln!("config not applied, the last good settings stay: {error}");
        self.title.config_error = Some(error.to_string());
        self.title.refresh_soon(Instant::now());
    }

    /// Applies what the options change: the renderer builds only where
    /// their render plan changed (see `Renderer::set_options`), the window's
    /// own keys touch no pipeline. `PASS = "auto"` keeps the pass it chose
    /// while PASS stays "auto"; a change of PASS chooses again.
    fn set_options(&mut self, options: &Options) {
        let changes: Vec<String> = self
            .options()
            .key_values()
            .into_iter()
            .zip(options.key_values())
            .filter(|(before, after)| before != after)
            .map(|((key, before), (_, after))| format!("{key} {before} → {after}"))
            .collect();
        if !changes.is_empty() {
            log::info!("options changed: {}", changes.join(", "));
        }
        let present_mode_changed = options.present_mode != self.options().present_mode;
        let point_changed = Point::of(options) != Point::of(&self.asked);
        self.asked = *options;
        self.update_budget(point_changed);
        self.apply_drawn_options();
        self.mouse.set_mode(options.mouse_mode);
        if present_mode_changed {
            if let Some(note) = self.parts.set_present_mode(options.present_mode) {
                self.title.show(note, Instant::now());
            }
            let (width, height) = self.parts.size();
            self.resize(width, height);
        }
    }

    /// Starts, retunes or ends the budget's controller for `FRAME_BUDGET_MS`.
    /// A point the user set while it runs (DEPTH, antialiasing, the scale)
    /// is where it starts again from.
    fn update_budget(&mut self, point_changed: bool) {
        let budget_ms = self.asked.frame_budget_ms;
        if budget_ms <= 0.0 {
            self.budget = None;
            return;
        }
        self.budget_to_restore = budget_ms;
        match self.budget.as_mut() {
            Some(budget) if !point_changed => budget.set_budget(budget_ms),
            _ => {
                let start = Point::of(&self.asked);
                self.budget = Some(BudgetController::new(budget_ms, ErrorTable::shipped(), start, self.parts.size()));
                if let Some(note) = self.budget_note(budget_ms) {
                    self.title.show(note, Instant::now());
                }
            }
        }
    }

    /// Why the frame interval cannot show a budget's cost, if it cannot:
    /// under vsync (or MAX_FPS) frames come no faster than the display (or
    /// the cap) lets them.
    fn budget_note(&self, budget_ms: f64) -> Option<String> {
        let refresh_ms = (self.asked.present_mode == PresentMode::Vsync)
            .then(|| self.window.current_monitor()?.refresh_rate_millihertz())
            .flatten()
            .map(|millihertz| 1.0e6 / f64::from(millihertz));
        let cap_ms = (self.asked.max_fps > 0.0).then(|| 1000.0 / self.asked.max_fps);
        let floor_ms = refresh_ms.into_iter().chain(cap_ms).fold(0.0, f64::max);
        (budget_ms < 0.95 * floor_ms).then(|| {
            format!(
                "FRAME_BUDGET_MS = {budget_ms} is below the {floor_ms:.1} ms that vsync or MAX_FPS hold each frame to, \
                 so the frame times cannot show what a frame costs: set PRESENT_MODE = \"immediate\" and MAX_FPS = 0, \
                 or a budget of at least {floor_ms:.1}"
            )
        })
    }

    /// Hands the drawn options to the renderer, `PASS = "auto"` resolved:
    /// it builds only where their render plan changed.
    fn apply_drawn_options(&mut self) {
        let drawn = self.drawn();
        let fell_back = self.parts.pass.choice.fell_back;
        let traced = self.parts.pass.resolve(&self.parts.gpu, &drawn, self.parts.renderer.source());
        if self.parts.pass.choice.fell_back && !fell_back {
            self.title.show(self.parts.pass.choice.reason.clone(), Instant::now());
        }
        self.parts.renderer.set_options(&traced);
    }

    /// The budget in force in words, for the title and the panel.
    fn budget_text(&self) -> Option<String> {
        let budget = self.budget.as_ref()?;
        let error = budget.error().map_or_else(|| "error unknown".to_string(), |error| format!("FLIP {error:.4}"));
        Some(format!("budget {} ms: {}, {error}", budget.budget_ms(), budget.point().describe()))
    }

    /// What a larger budget would buy next, in words: why a budget may be
    /// left unspent.
    fn budget_next_text(&self) -> Option<String> {
        let (point, error, predicted_ms) = self.budget.as_ref()?.next_more_exact()?;
        Some(format!("next more exact: {} (FLIP {error:.4}) at about {predicted_ms:.1} ms", point.describe()))
    }

    /// Whether the panel or the help overlay wants this event for itself.
    pub fn panel_takes(&mut self, event: &winit::event::WindowEvent) -> bool {
        match self.panel.as_mut() {
            Some(panel) => panel.on_event(&self.window, event),
            None => false,
        }
    }

    /// When the next frame may be drawn under MAX_FPS (None: at once).
    pub fn next_frame_due(&self) -> Option<Instant> {
        let max_fps = self.options().max_fps;
        let last = self.last_present?;
        (max_fps > 0.0).then(|| last + std::time::Duration::from_secs_f64(1.0 / max_fps))
    }

    /// A saved shader: build it, or keep the last good one and say why.
    pub fn reload_shader(&mut self, path: &str, contents: Option<String>) {
        let now = Instant::now();
        let result = match contents {
            Some(code) => WgslSource::from_code(path, code).and_then(|source| self.parts.renderer.set_shader(&source)),
            None => Err(crate::render::ShaderError::Unreadable {
                path: path.to_string(),
                reason: std::io::Error::new(std::io::ErrorKind::NotFound, "missing or unreadable"),
            }),
        };
        match result {
            Ok(()) => {
                self.title.shader_error = None;
                self.title.show(format!("reloaded {path}"), now);
            }
            Err(error) => {
                let diagnostic = error.to_string();
                eprintln!("shader not applied, the last good one stays:\n{diagnostic}");
                // The title gets the first line: naga's "error: …".
                let first = diagnostic.lines().find(|line| !line.trim().is_empty()).unwrap_or("shader error").trim();
                self.title.shader_error = Some(first.to_string());
                self.title.refresh_soon(now);
            }
        }
    }

    /// Does what a key asks; false when it asks to quit.
    pub fn perform(&mut self, action: Action) -> bool {
        let now = Instant::now();
        let mut options = self.options();
        let refused = |title: &mut TitleBar, result: Result<(), String>| {
            if let Err(message) = result {
                title.show(message, now);
            }
        };
        match action {
            Action::TogglePause => self.clock.toggle_pause(now),
            Action::Seek(seconds) => refused(&mut self.title, self.clock.seek(now, seconds)),
            Action::Step(frames) if self.clock.is_paused() => {
                refused(&mut self.title, self.clock.seek(now, f64::from(frames) * FRAME_STEP))
            }
            Action::Step(_) => self.title.show("stepping works on a still frame: pause with Space first".into(), now),
            Action::Slower => refused(&mut self.title, self.clock.set_speed(now, self.clock.speed() / 2.0)),
            Action::Faster => refused(&mut self.title, self.clock.set_speed(now, self.clock.speed() * 2.0)),
            Action::Reverse => refused(&mut self.title, self.clock.set_speed(now, -self.clock.speed())),
            Action::TogglePanel | Action::ToggleHelp => match self.panel.as_mut() {
                Some(panel) if action == Action::TogglePanel => panel.open = !panel.open,
                Some(panel) => panel.help_open = !panel.help_open,
                None => self.title.show(format!("no options panel: {}", crate::font::NoFont), now),
            },
            Action::Restart => self.clock.restart(now),
            Action::ToggleAntialiasing => options.antialiasing_enabled = !options.antialiasing_enabled,
            Action::ToggleAntialiasingMode => {
                options.antialiasing_mode = match options.antialiasing_mode {
                    AntialiasingMode::Grid => AntialiasingMode::Adaptive,
                    AntialiasingMode::Adaptive => AntialiasingMode::Grid,
                }
            }
            Action::ToggleAntialiasingDebug => options.antialiasing_debug = !options.antialiasing_debug,
            Action::DepthUp => options.depth = (options.depth + 1).min(16),
            Action::DepthDown => options.depth = options.depth.saturating_sub(1).max(1),
            Action::ToggleBudget => {
                options.frame_budget_ms = if options.frame_budget_ms > 0.0 { 0.0 } else { self.budget_to_restore }
            }
            Action::Screenshot => self.save_screenshot(),
            Action::ToggleConverging => self.toggle_converging(),
            Action::ToggleFullscreen => self.toggle_fullscreen(),
            Action::LoseDevice => self.parts.gpu.device.destroy(),
            Action::Quit => return false,
        }
        self.set_options(&options);
        self.title.refresh_soon(now);
        true
    }

    /// Starts (or stops) averaging jittered frames of the paused instant.
    fn toggle_converging(&mut self) {
        if self.converging.take().is_some() {
            return;
        }
        let message = if !self.clock.is_paused() {
            "converging works on a still frame: pause with Space first".to_string()
        } else if self.drawn().render_scale != 1.0 {
            "converging shows the frame at the window's own size: set RENDER_SCALE to 1".to_string()
        } else if !self.parts.surface_accepts_copies {
            "this window's surface cannot show the converging frame".to_string()
        } else if let Some(inputs) = self.last_inputs {
            // The shader on screen, which may be a reloaded --shader file.
            match Converging::start(&self.parts.gpu, &self.drawn(), inputs, self.shader()) {
                Ok(converging) => {
                    self.converging = Some(converging);
                    return;
                }
                Err(error) => format!("cannot converge: {error}"),
            }
        } else {
            return;
        };
        self.title.show(message, Instant::now());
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
        let millis =
            std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |since| since.as_millis());
        let path = std::path::PathBuf::from(format!("spheres-{millis}.png"));
        let options = self.drawn();
        let gpu = &self.parts.gpu;
        let result = OffscreenRenderer::with_shader(gpu, &options, inputs.size, FRAME_FORMAT, self.shader())
            .and_then(|mut renderer| renderer.render(gpu, inputs.time, inputs.mouse))
            .map_err(anyhow::Error::from)
            .and_then(|image| {
                let provenance = Provenance::new(&inputs, &options, &gpu.adapter_description(), self.shader());
                Ok(write_png(&path, &image, &provenance)?)
            });
        let message = match result {
            Ok(()) => format!("saved {}", path.display()),
            Err(error) => format!("screenshot failed: {error:#}"),
        };
        self.title.show(message, Instant::now());
    }

    pub fn draw(&mut self) -> anyhow::Result<()> {
        if self.parts.device_lost() {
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
                self.parts.recreate_surface(&self.window)?;
                let size = self.window.inner_size();
                self.resize(size.width, size.height);
                return Ok(());
            }
            wgpu::CurrentSurfaceTexture::Validation => {
                // A destroyed or lost device shows up here first; polling
                // lets wgpu run the device-lost callback.
                let _ = self.parts.gpu.device.poll(wgpu::PollType::Poll);
                let errors = self.parts.gpu.take_errors();
                if self.parts.device_lost() {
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

    /// The converging average when one belongs to this frame, else a new
    /// frame (traced at RENDER_SCALE and filtered onto the window when that
    /// is not 1); then the panel over it; then presents it.
    fn present(&mut self, frame: wgpu::SurfaceTexture) {
        let view = frame.texture.create_view(&wgpu::TextureViewDescriptor {
            label: Some("window frame"),
            format: Some(self.parts.view_format),
            ..Default::default()
        });
        let now = Instant::now();
        let window_size = self.parts.size();
        let options = self.options();
        let inputs = FrameInputs::new(self.clock.time(now), window_size, self.mouse.uniform());
        let mut encoder = self
            .parts
            .gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("window frame") });
        if !self.show_converging(&frame, &inputs) {
            self.parts.renderer.encode(&self.parts.gpu.queue, &mut encoder, &view, &inputs, None);
        }
        if let Some(last) = self.last_present {
            let frame_ms = (now - last).as_secs_f64() * 1000.0;
            if let Some(panel) = self.panel.as_mut() {
                panel.record_frame_time(frame_ms);
            }
            self.budget_frame(frame_ms, window_size);
        }
        let mut requests = Vec::new();
        let (budget_text, budget_next) = (self.budget_text(), self.budget_next_text());
        if let Some(panel) = self.panel.as_mut().filter(|panel| panel.shown()) {
            let panel_view = PanelView {
                options: &options,
                time: inputs.time,
                speed: self.clock.speed(),
                paused: self.clock.is_paused(),
                watched: self.watched.as_deref(),
                budget: budget_text.as_deref(),
                budget_next: budget_next.as_deref(),
            };
            let gpu = &self.parts.gpu;
            requests = panel.draw(&self.window, &gpu.device, &gpu.queue, &mut encoder, &view, window_size, &panel_view);
        }
        self.parts.gpu.queue.submit([encoder.finish()]);
        self.window.pre_present_notify();
        self.parts.gpu.queue.present(frame);
        self.last_present = Some(now);
        self.mouse.frame_drawn();
        self.last_inputs = Some(inputs);
        for error in self.parts.gpu.take_errors() {
            log::error!("{error}");
        }
        for request in requests {
            match request {
                PanelRequest::SetOptions(options) => {
                    self.set_options(&options);
                    self.title.refresh_soon(Instant::now());
                }
                PanelRequest::Act(action) => {
                    self.perform(action);
                }
            }
        }
        let activity = match &self.converging {
            Some(converging) => Activity::Converging(converging.frames(), CONVERGE_FRAMES),
            None if self.clock.is_paused() => Activity::Paused,
            None => Activity::Running,
        };
        let options = self.drawn();
        self.title.budget = self.budget_text();
        let clock = (inputs.time, self.clock.speed());
        if let Some(title) =
            self.title.frame_presented(Instant::now(), window_size, clock, &options, activity, &keys::key_help())
        {
            self.window.set_title(&title);
        }
    }

    /// Hands the interval since the last frame to the budget's controller
    /// (not while converging, whose frames are no traced frames), and
    /// draws at the point it moves to.
    fn budget_frame(&mut self, frame_ms: f64, window_size: (u32, u32)) {
        if self.converging.is_some() {
            return;
        }
        let Some(budget) = self.budget.as_mut() else { return };
        budget.set_size(window_size);
        if let Some(point) = budget.frame(frame_ms) {
            log::info!("frame budget {} ms: {}", budget.budget_ms(), point.describe());
            self.apply_drawn_options();
        }
    }

    /// Shows the converging average in `frame`; false when there is none or
    /// the inputs moved on, which ends it.
    fn show_converging(&mut self, frame: &wgpu::SurfaceTexture, inputs: &FrameInputs) -> bool {
        let options = self.options();
        let Some(converging) = self.converging.as_mut() else { return false };
        if !converging.belongs_to(inputs, &options) || !self.clock.is_paused() {
            self.converging = None;
            return false;
        }
        if let Err(error) = converging.show(&self.parts.gpu, &frame.texture, self.parts.surface_config.format) {
            log::error!("converging stopped: {error}");
            self.converging = None;
            return false;
        }
        true
    }
}
