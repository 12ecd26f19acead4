//! The app in the window: what it draws and how it answers its input. It
//! holds the options as the user asked for them and draws them as the
//! frame budget and the pass choice resolve them, through a renderer onto
//! whatever target the host's surface is; it steers the camera, runs the
//! clock, answers the keys and the options panel, applies edits of the
//! config and shader files, and keeps the title up to date. The surface,
//! its frames and a lost device are the host's (`host`).

use std::time::{Duration, Instant};

use winit::event::{ElementState, MouseButton, WindowEvent};
use winit::keyboard::ModifiersState;

use super::clock::AnimationClock;
use super::converge::{Converging, CONVERGE_FRAMES};
use super::frame_budget::{budget_note, WindowBudget};
use super::host::{App, Frame, Host};
use super::keys::{self, Action, FRAME_STEP};
use super::mouse::ShadertoyMouse;
use super::panel::{Panel, PanelRequest, PanelView};
use super::screenshot::save_screenshot;
use super::title::{Activity, TitleBar};
use crate::budget::{CostKey, Point};
use crate::config::{AntialiasingMode, Options};
use crate::render::{FrameInputs, PassInForce, Recording, Renderer, ShaderError, Tracer as _, WgslSource};

/// What the window's input asks of the event loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reply {
    Continue,
    Quit,
}

pub struct DemoApp {
    /// The options as the user set them, `PASS = "auto"` included.
    asked: Options,
    /// The pass "auto" chose, kept while PASS stays "auto".
    pass: PassInForce,
    renderer: Renderer,
    budget: WindowBudget,
    mouse: ShadertoyMouse,
    clock: AnimationClock,
    title: TitleBar,
    /// The inputs of the last frame drawn, for screenshots.
    last_inputs: Option<FrameInputs>,
    /// While paused, after C.
    converging: Option<Converging>,
    /// The options panel and the help overlay; None without a font.
    panel: Option<Panel>,
    /// What the panel asked for during the last frame.
    requests: Vec<PanelRequest>,
    /// Whether the frame budget moved to another point during the last
    /// frame, which the next one draws.
    budget_moved: bool,
    /// The keyboard's modifiers, for Shift+arrows.
    modifiers: ModifiersState,
    /// The config file whose next save replaces the options, for the panel.
    watched: Option<std::path::PathBuf>,
}

impl DemoApp {
    /// The app drawing `options` with `shader` onto `host`'s surface.
    pub fn new(host: &Host, options: &Options, shader: &WgslSource, watched: Option<std::path::PathBuf>) -> Self {
        // (The host follows FULLSCREEN at once: the compositor's resize
        // comes as an event.)
        let now = Instant::now();
        let mut title = TitleBar::new(now);
        let gpu = host.gpu();
        let (pass, drawn) = PassInForce::new(gpu, options, shader);
        let renderer = Renderer::new(&gpu.device, host.target(), &drawn, shader);
        let panel = Panel::new(host.window(), &gpu.device, host.view_format())
            .map_err(|error| title.show(format!("no options panel: {error}"), now))
            .ok();
        title.show(pass.choice.reason.clone(), now);
        let mut app = Self {
            asked: *options,
            pass,
            renderer,
            budget: WindowBudget::new(),
            mouse: ShadertoyMouse::new(options.mouse_mode),
            clock: AnimationClock::new(now),
            title,
            last_inputs: None,
            converging: None,
            panel,
            requests: Vec::new(),
            budget_moved: false,
            modifiers: ModifiersState::empty(),
            watched,
        };
        app.update_budget(host, true);
        host.set_fullscreen(options.fullscreen);
        app
    }

    /// The options the frames are drawn with: the user's, at the point the
    /// frame budget chose while there is one.
    fn drawn(&self) -> Options {
        self.budget.drawn(&self.asked)
    }

    fn shader(&self) -> &WgslSource {
        self.renderer.source()
    }

    /// The animation's `MAX_FPS`, for the host's pacing.
    pub fn max_fps(&self) -> f64 {
        self.asked.max_fps
    }

    /// Takes the options a user set (a key, the panel, a saved config
    /// file): the renderer builds only where their render plan changed
    /// (see `Renderer::set_options`), the window's own keys touch no
    /// pipeline. `PASS = "auto"` keeps the pass it chose while PASS stays
    /// "auto"; a change of PASS chooses again.
    pub fn set_options(&mut self, host: &mut Host, options: &Options) {
        let changes: Vec<String> = self
            .asked
            .key_values()
            .into_iter()
            .zip(options.key_values())
            .filter(|(before, after)| before != after)
            .map(|((key, before), (_, after))| format!("{key} {before} → {after}"))
            .collect();
        if !changes.is_empty() {
            log::info!("options changed: {}", changes.join(", "));
        }
        let present_mode_changed = options.present_mode != self.asked.present_mode;
        host.set_fullscreen(options.fullscreen);
        let point_changed = Point::of(options) != Point::of(&self.asked);
        self.asked = *options;
        self.update_budget(host, point_changed);
        self.mouse.set_mode(options.mouse_mode);
        if present_mode_changed {
            if let Some(note) = host.set_present_mode(options.present_mode) {
                self.title.show(note, Instant::now());
            }
        }
        self.title.refresh_soon(Instant::now());
    }

    /// Starts, retunes or ends the frame budget, then draws its point.
    fn update_budget(&mut self, host: &Host, point_changed: bool) {
        let key = CostKey::new(&host.gpu().adapter_description(), self.shader().code());
        if self.budget.update(&self.asked, point_changed, host.size(), key) {
            let refresh_ms = host
                .window()
                .current_monitor()
                .and_then(|monitor| monitor.refresh_rate_millihertz())
                .map(|millihertz| 1.0e6 / f64::from(millihertz));
            if let Some(note) = budget_note(&self.asked, refresh_ms) {
                self.title.show(note, Instant::now());
            }
        }
        self.apply_drawn_options(host);
    }

    /// Hands the drawn options to the renderer, `PASS = "auto"` resolved:
    /// it builds only where their render plan changed.
    fn apply_drawn_options(&mut self, host: &Host) {
        let fell_back = self.pass.choice.fell_back;
        let drawn = self.pass.resolve(host.gpu(), &self.drawn(), self.renderer.source());
        if self.pass.choice.fell_back && !fell_back {
            self.title.show(self.pass.choice.reason.clone(), Instant::now());
        }
        self.renderer.set_options(&drawn);
    }

    /// A good edit of the config file: apply it.
    pub fn apply_config(&mut self, host: &mut Host, options: Options, path: &std::path::Path) {
        self.set_options(host, &options);
        self.title.config_error = None;
        self.title.show(format!("applied {}", path.display()), Instant::now());
    }

    /// A broken edit: keep the last good options, say why until fixed.
    pub fn refuse_config(&mut self, error: &str) {
        eprintln!("config not applied, the last good settings stay: {error}");
        self.title.config_error = Some(error.to_string());
        self.title.refresh_soon(Instant::now());
    }

    /// A saved shader: build it, or keep the last good one and say why.
    /// The frame budget goes on with the costs of the shader now drawn.
    pub fn reload_shader(&mut self, host: &Host, path: &str, contents: Option<String>) {
        let now = Instant::now();
        let result = match contents {
            Some(code) => WgslSource::from_code(path, code).and_then(|source| self.renderer.set_shader(&source)),
            None => Err(ShaderError::Unreadable {
                path: path.to_string(),
                reason: std::io::Error::new(std::io::ErrorKind::NotFound, "missing or unreadable"),
            }),
        };
        match result {
            Ok(()) => {
                self.title.shader_error = None;
                self.title.show(format!("reloaded {path}"), now);
                self.update_budget(host, false);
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

    /// A window event: the panel first (a click or a key it takes is not
    /// the scene's), then the keys and the mouse.
    pub fn on_event(&mut self, host: &mut Host, event: &WindowEvent) -> Reply {
        let taken = self.panel.as_mut().is_some_and(|panel| panel.on_event(host.window(), event));
        match event {
            WindowEvent::ModifiersChanged(modifiers) => self.modifiers = modifiers.state(),
            // Synthetic presses are keys that were already down when the
            // window gained focus: not presses meant for this window.
            WindowEvent::KeyboardInput { event, is_synthetic: false, .. }
                if event.state == ElementState::Pressed && !taken =>
            {
                if let Some(action) = keys::action_for(&event.logical_key, self.modifiers, event.repeat) {
                    return self.perform(host, action);
                }
            }
            WindowEvent::CursorMoved { position, .. } => {
                let height = host.window().inner_size().height;
                self.mouse.cursor_moved(ShadertoyMouse::to_shadertoy(position.x, position.y, height));
            }
            WindowEvent::CursorLeft { .. } => self.mouse.cursor_left(),
            // A press on the panel does not steer; a release always ends a drag.
            WindowEvent::MouseInput { state, button: MouseButton::Left, .. } => match state {
                ElementState::Pressed if !taken => self.mouse.button_pressed(),
                ElementState::Pressed => {}
                ElementState::Released => self.mouse.button_released(),
            },
            _ => {}
        }
        Reply::Continue
    }

    /// Does what a key (or a panel button) asks.
    fn perform(&mut self, host: &mut Host, action: Action) -> Reply {
        let now = Instant::now();
        let mut options = self.asked;
        let refused = |title: &mut TitleBar, result: Result<(), String>| {
            if let Err(message) = result {
                title.show(message, now);
            }
        };
        let clock = &mut self.clock;
        match action {
            Action::TogglePause => clock.toggle_pause(now),
            Action::Seek(seconds) => refused(&mut self.title, clock.seek(now, seconds)),
            Action::Step(frames) if clock.is_paused() => {
                refused(&mut self.title, clock.seek(now, f64::from(frames) * FRAME_STEP))
            }
            Action::Step(_) => self.title.show("stepping works on a still frame: pause with Space first".into(), now),
            Action::Slower => refused(&mut self.title, clock.set_speed(now, clock.speed() / 2.0)),
            Action::Faster => refused(&mut self.title, clock.set_speed(now, clock.speed() * 2.0)),
            Action::Reverse => refused(&mut self.title, clock.set_speed(now, -clock.speed())),
            Action::TogglePanel | Action::ToggleHelp => match self.panel.as_mut() {
                Some(panel) if action == Action::TogglePanel => panel.open = !panel.open,
                Some(panel) => panel.help_open = !panel.help_open,
                None => self.title.show(format!("no options panel: {}", crate::font::NoFont), now),
            },
            Action::Restart => clock.restart(now),
            Action::ToggleAntialiasing => options.antialiasing_enabled = !options.antialiasing_enabled,
            Action::ToggleAntialiasingMode => {
                options.antialiasing_mode = match options.antialiasing_mode {
                    AntialiasingMode::Grid => AntialiasingMode::Adaptive,
                    AntialiasingMode::Adaptive => AntialiasingMode::Grid,
                }
            }
            Action::ToggleAntialiasingDebug => options.antialiasing_debug = !options.antialiasing_debug,
            Action::DepthUp => options.depth = keys::depth_step(options.depth, 1),
            Action::DepthDown => options.depth = keys::depth_step(options.depth, -1),
            Action::ToggleBudget => options.frame_budget_ms = self.budget.toggled(options.frame_budget_ms),
            Action::Screenshot => self.save_screenshot(host),
            Action::ToggleConverging => self.toggle_converging(host),
            Action::ToggleFullscreen => options.fullscreen = !options.fullscreen,
            Action::LoseDevice => host.lose_device(),
            Action::Quit => return Reply::Quit,
        }
        self.set_options(host, &options);
        Reply::Continue
    }

    /// Starts (or stops) averaging jittered frames of the paused instant.
    fn toggle_converging(&mut self, host: &Host) {
        if self.converging.take().is_some() {
            return;
        }
        let message = if !self.clock.is_paused() {
            "converging works on a still frame: pause with Space first".to_string()
        } else if self.drawn().render_scale != 1.0 {
            "converging shows the frame at the window's own size: set RENDER_SCALE to 1".to_string()
        } else if !host.accepts_copies() {
            "this window's surface cannot show the converging frame".to_string()
        } else if let Some(inputs) = self.last_inputs {
            // The shader on screen, which may be a reloaded --shader file.
            match Converging::start(host.gpu(), &self.drawn(), inputs, self.shader()) {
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

    /// Renders the frame on screen again offscreen and writes it as a PNG
    /// with its provenance; a failure is reported, and the window carries on.
    fn save_screenshot(&mut self, host: &Host) {
        let Some(inputs) = self.last_inputs else { return };
        let message = save_screenshot(host.gpu(), &self.drawn(), &inputs, self.shader());
        self.title.show(message, Instant::now());
    }

    /// Shows the converging average in `frame`; false when there is none or
    /// the inputs moved on, which ends it.
    fn show_converging(&mut self, frame: &Frame<'_>, inputs: &FrameInputs) -> bool {
        let drawn = self.drawn();
        let Some(converging) = self.converging.as_mut() else { return false };
        if !converging.belongs_to(inputs, &drawn) || !self.clock.is_paused() {
            self.converging = None;
            return false;
        }
        if let Err(error) = converging.show(frame.gpu, frame.texture, frame.surface_format) {
            log::error!("converging stopped: {error}");
            self.converging = None;
            return false;
        }
        true
    }
}

impl App for DemoApp {
    /// The converging average when one belongs to this frame, else a new
    /// frame; then the panel over it.
    fn draw(&mut self, frame: &Frame<'_>, encoder: &mut wgpu::CommandEncoder) {
        let now = Instant::now();
        let inputs = FrameInputs::new(self.clock.time(now), frame.size, self.mouse.uniform());
        if !self.show_converging(frame, &inputs) {
            let (queue, target) = (&frame.gpu.queue, frame.view);
            self.renderer.encode(Recording { queue, encoder, target, inputs: &inputs, timestamps: None });
        }
        if let Some(interval_ms) = frame.interval_ms {
            if let Some(panel) = self.panel.as_mut() {
                panel.record_frame_time(interval_ms);
            }
            // Not while converging, whose frames are no traced frames.
            if self.converging.is_none() && self.budget.frame(interval_ms, frame.size).is_some() {
                self.budget_moved = true;
            }
        }
        self.last_inputs = Some(inputs);
        let (budget_text, budget_next) = (self.budget.text(), self.budget.next_text());
        let Some(panel) = self.panel.as_mut().filter(|panel| panel.shown()) else { return };
        let view = PanelView {
            options: &self.asked,
            time: inputs.time,
            speed: self.clock.speed(),
            paused: self.clock.is_paused(),
            watched: self.watched.as_deref(),
            budget: budget_text.as_deref(),
            budget_next: budget_next.as_deref(),
        };
        self.requests = panel.draw(frame, encoder, &view);
    }

    /// The panel's requests, the budget's new point, and the title.
    fn presented(&mut self, host: &mut Host) {
        self.mouse.frame_drawn();
        if std::mem::take(&mut self.budget_moved) {
            self.apply_drawn_options(host);
        }
        for request in std::mem::take(&mut self.requests) {
            match request {
                PanelRequest::SetOptions(options) => self.set_options(host, &options),
                // The panel's buttons do what keys do; none of them quits.
                PanelRequest::Act(action) => {
                    self.perform(host, action);
                }
            }
        }
        let activity = match &self.converging {
            Some(converging) => Activity::Converging(converging.frames(), CONVERGE_FRAMES),
            None if self.clock.is_paused() => Activity::Paused,
            None => Activity::Running,
        };
        self.title.budget = self.budget.text();
        let clock = (self.last_inputs.map_or(0.0, |inputs| inputs.time), self.clock.speed());
        let drawn = self.drawn();
        let title = self.title.frame_presented(Instant::now(), host.size(), clock, &drawn, activity, &keys::key_help());
        if let Some(title) = title {
            host.window().set_title(&title);
        }
    }

    /// A new renderer and panel on the new device, with the options and
    /// shader in force.
    fn gpu_replaced(&mut self, host: &Host) {
        let gpu = host.gpu();
        let shader = self.shader().clone();
        let (pass, drawn) = PassInForce::new(gpu, &self.drawn(), &shader);
        self.pass = pass;
        self.renderer = Renderer::new(&gpu.device, host.target(), &drawn, &shader);
        self.converging = None;
        // Whatever lived on the old device goes with it.
        let (open, help_open) = self.panel.as_ref().map_or((false, false), |panel| (panel.open, panel.help_open));
        self.panel = Panel::new(host.window(), &gpu.device, host.view_format()).ok().map(|mut panel| {
            panel.open = open;
            panel.help_open = help_open;
            panel
        });
        self.title.show("the GPU device was lost; recovered with a new one".to_string(), Instant::now());
    }

    fn shown_again(&mut self, hidden: Duration) {
        self.clock.skip(hidden);
        self.title.forget_last_frame();
    }
}
