//! The options panel (P) and the help overlay (H), drawn with egui over the
//! frame on screen, after it: never into screenshots, clips or `render`,
//! which trace their frames again offscreen.
//!
//! The panel shows every config key with the widget its kind calls for (a
//! checkbox, a slider over the key's range, a list of choices) and applies a
//! change through the same checks as the config file and `--set`; a refusal
//! is shown in the panel and the options stay. It also shows the time, the
//! playback speed and the frame time as a small graph.
//!
//! egui lays the panel out and draws it only when it changes: an input it
//! answers, an animation of its own, an option or the budget's point
//! changed, or [`REFRESH`] since the last time (the clock and the graph);
//! in between, the frame gets the kept layer (`panel_layer`). The clock
//! (while running) and the graph change only at those refreshes, so the
//! passes egui asks for after an input tessellate to the triangles already
//! drawn where nothing else moved, and the layer is not drawn again.

use std::collections::VecDeque;
use std::path::Path;
use std::time::{Duration, Instant};

use winit::window::Window;

use super::host::Frame;
use super::keys::{key_help_lines, Action};
use super::panel_layer::PanelLayer;
use crate::config::{describe_kind, ConfigBuilder, Options, ValueKind, OPTION_SPECS};

/// Frame times the graph shows.
const GRAPH_FRAMES: usize = 120;

/// How often the panel is drawn again for what changes by itself (the
/// time, the frame-time graph) when nothing else changed: twice a second
/// keeps the clock readable, and on a CPU adapter, where a drawing costs
/// more than the cheapest frame (docs/window.md, "What the panel costs"),
/// costs one frame in so many that the title's median does not see it.
pub const REFRESH: Duration = Duration::from_millis(500);

/// What the panel asks the window to do after a frame.
#[derive(Debug, Clone, PartialEq)]
pub enum PanelRequest {
    /// Options changed in the panel, already checked.
    SetOptions(Options),
    /// A button that does what a key does.
    Act(Action),
}

/// What the panel shows of the window.
pub struct PanelView<'a> {
    pub options: &'a Options,
    pub time: f64,
    pub speed: f64,
    pub paused: bool,
    /// The config file being watched, whose next save replaces the options.
    pub watched: Option<&'a Path>,
    /// The frame budget and the point it chose, while one is in force.
    pub budget: Option<&'a str>,
    /// What a larger budget would buy next, once the budget knows.
    pub budget_next: Option<&'a str>,
}

/// The panel's parts that change by themselves, as last shown.
struct LiveValues {
    at: Instant,
    time: f64,
    frame_times: Vec<f32>,
}

pub struct Panel {
    context: egui::Context,
    state: egui_winit::State,
    layer: PanelLayer,
    pub open: bool,
    pub help_open: bool,
    /// Why the last edit was refused, until the next one.
    refusal: Option<String>,
    frame_times: VecDeque<f32>,
    /// What the clock and the graph show until the next [`REFRESH`].
    live: Option<LiveValues>,
    /// When egui lays out and draws the panel again at the latest (an
    /// input or an animation brings it forward); `None`: at once.
    redraw_at: Option<Instant>,
    /// What the last drawing showed that does not change by itself.
    drawn_state: String,
}

impl Panel {
    /// The panel for a window whose frames are drawn in `format`; it needs
    /// a font (see [`crate::font`]).
    pub fn new(
        window: &Window,
        device: &wgpu::Device,
        format: wgpu::TextureFormat,
    ) -> Result<Self, crate::font::NoFont> {
        let context = egui::Context::default();
        let mut fonts = egui::FontDefinitions::empty();
        fonts.font_data.insert("DejaVu Sans".into(), egui::FontData::from_owned(crate::font::dejavu_sans()?).into());
        for family in [egui::FontFamily::Proportional, egui::FontFamily::Monospace] {
            fonts.families.entry(family).or_default().push("DejaVu Sans".into());
        }
        context.set_fonts(fonts);
        // Square windows without shadows: each an opaque rectangle, which
        // the layer copies over the frame (`panel_layer`). No animations:
        // a hover fading in would draw the layer again on every frame of
        // the fade, on a CPU adapter each drawing dearer than the frame.
        context.all_styles_mut(|style| {
            style.animation_time = 0.0;
            let visuals = &mut style.visuals;
            visuals.window_shadow = egui::Shadow::NONE;
            visuals.popup_shadow = egui::Shadow::NONE;
            visuals.window_corner_radius = egui::CornerRadius::ZERO;
            visuals.menu_corner_radius = egui::CornerRadius::ZERO;
        });
        let max_texture_side = device.limits().max_texture_dimension_2d as usize;
        let state = egui_winit::State::new(
            context.clone(),
            egui::ViewportId::ROOT,
            window,
            Some(window.scale_factor() as f32),
            None,
            Some(max_texture_side),
        );
        Ok(Self {
            context,
            state,
            layer: PanelLayer::new(device, format),
            open: false,
            help_open: false,
            refusal: None,
            frame_times: VecDeque::new(),
            live: None,
            redraw_at: None,
            drawn_state: String::new(),
        })
    }

    /// Whether anything of the panel is on screen.
    pub fn shown(&self) -> bool {
        self.open || self.help_open
    }

    /// Passes a window event to egui; true when egui takes it (a click on
    /// the panel, a key into one of its fields), so the window ignores it.
    pub fn on_event(&mut self, window: &Window, event: &winit::event::WindowEvent) -> bool {
        if !self.shown() {
            return false;
        }
        let response = self.state.on_window_event(window, event);
        if response.repaint {
            self.redraw_at = None;
        }
        response.consumed
    }

    pub fn record_frame_time(&mut self, milliseconds: f64) {
        self.frame_times.push_back(milliseconds as f32);
        if self.frame_times.len() > GRAPH_FRAMES {
            self.frame_times.pop_front();
        }
    }

    /// Lays the panel out and draws it into its layer where it changed,
    /// then lays the layer over `target` (the frame, already drawn) in
    /// `encoder`; returns what its widgets asked for.
    pub fn draw(
        &mut self,
        frame: &Frame<'_>,
        encoder: &mut wgpu::CommandEncoder,
        view: &PanelView<'_>,
    ) -> Vec<PanelRequest> {
        let (window, device, queue, size) = (frame.window, &frame.gpu.device, &frame.gpu.queue, frame.size);
        let now = Instant::now();
        // Paused, the clock moves only by a step or a seek, and a key's
        // step is shown at once, as is a key's change of speed.
        let paused_time = view.paused.then(|| format!("{:.3}", view.time));
        let state = format!(
            "{size:?} {} {} {:?} {:?} {:?} {:?} {:?} {} {paused_time:?}",
            self.open,
            self.help_open,
            view.options.key_values(),
            view.budget,
            view.budget_next,
            view.paused,
            self.refusal,
            view.speed
        );
        let due = self.redraw_at.is_none_or(|at| now >= at) || state != self.drawn_state;
        let mut requests = Vec::new();
        if due {
            if self.live.as_ref().is_none_or(|live| now - live.at >= REFRESH) {
                let frame_times = self.frame_times.iter().copied().collect();
                self.live = Some(LiveValues { at: now, time: view.time, frame_times });
            }
            let input = self.state.take_egui_input(window);
            let context = self.context.clone();
            let mut output = context.run_pass(input, |context| {
                if self.open {
                    self.options_window(context, view, &mut requests);
                }
                if self.help_open {
                    help_window(context);
                }
            });
            self.state.handle_platform_output(window, output.platform_output);
            let pixels_per_point = output.pixels_per_point;
            let jobs = self.context.tessellate(output.shapes, pixels_per_point);
            let screen = egui_wgpu::ScreenDescriptor { size_in_pixels: [size.0, size.1], pixels_per_point };
            // New and changed textures before painting, freed ones after.
            let textures_changed = !output.textures_delta.set.is_empty();
            for (id, deltas) in output.textures_delta.set.drain() {
                for delta in deltas {
                    self.layer.painter.update_texture(device, queue, id, &delta);
                }
            }
            if textures_changed || !self.layer.shows(&jobs, &screen) {
                self.layer.paint(device, queue, encoder, jobs, screen);
            }
            for id in output.textures_delta.free.drain() {
                self.layer.painter.free_texture(&id);
            }
            // egui's own animations (a hover fading in) ask for sooner.
            let asked =
                output.viewport_output.get(&egui::ViewportId::ROOT).map_or(REFRESH, |viewport| viewport.repaint_delay);
            self.redraw_at = Some(now + asked.min(REFRESH));
            // What the panel asked for may change what it shows.
            self.drawn_state = if requests.is_empty() { state } else { String::new() };
        }
        self.layer.lay_over(encoder, frame.texture, frame.view, size, frame.accepts_copies);
        requests
    }

    fn options_window(&mut self, context: &egui::Context, view: &PanelView<'_>, requests: &mut Vec<PanelRequest>) {
        let height = context.content_rect().height();
        egui::Window::new("Options").default_pos([12.0, 12.0]).resizable(false).show(context, |ui| {
            self.time_controls(ui, view, requests);
            ui.separator();
            self.frame_time_graph(ui);
            ui.separator();
            // The keys scroll when the window is too low for all of them.
            // (The budget's lines below them keep about 80 px of the height.)
            egui::ScrollArea::vertical().max_height((height - 300.0).max(120.0)).show(ui, |ui| {
                egui::Grid::new("keys").num_columns(2).striped(true).show(ui, |ui| {
                    for spec in OPTION_SPECS {
                        ui.label(spec.key).on_hover_text(format!(
                            "{}. Allowed: {}.",
                            spec.help,
                            describe_kind(spec.kind)
                        ));
                        if let Some(value) = option_widget(ui, spec.key, spec.kind, view.options) {
                            let mut builder = ConfigBuilder::from_options(*view.options);
                            match builder.apply_panel_value(spec.key, value).and_then(|()| builder.finish()) {
                                Ok(options) => {
                                    self.refusal = None;
                                    requests.push(PanelRequest::SetOptions(options));
                                }
                                Err(error) => self.refusal = Some(error.to_string()),
                            }
                        }
                        ui.end_row();
                    }
                });
            });
            if let Some(refusal) = &self.refusal {
                ui.colored_label(egui::Color32::from_rgb(255, 110, 110), refusal);
            }
            if let Some(path) = view.watched {
                ui.label(format!("Saving {} replaces these settings with the file's.", path.display()));
            }
            // Below the keys, so that their places stay put.
            ui.separator();
            ui.horizontal_wrapped(|ui| {
                let on = view.budget.is_some();
                if ui.button(if on { "budget off" } else { "budget on" }).clicked() {
                    requests.push(PanelRequest::Act(Action::ToggleBudget));
                }
                match view.budget {
                    Some(budget) => ui
                        .label(budget)
                        .on_hover_text("The budget sets ANTIALIASING_*, SAMPLE_GRID, DEPTH and RENDER_SCALE."),
                    None => ui.label("FRAME_BUDGET_MS = 0: the frame as set"),
                };
            });
            if let Some(next) = view.budget_next {
                ui.label(next).on_hover_text(
                    "The cheapest point of the error table clearly more exact than the chosen one, and its time \
                     as the costs learned here predict it: the budget is left unspent where that is over it.",
                );
            }
        });
    }

    fn time_controls(&self, ui: &mut egui::Ui, view: &PanelView<'_>, requests: &mut Vec<PanelRequest>) {
        // Paused, the time as it is (its changes bring a pass: `draw`).
        let live_time = self.live.as_ref().map_or(view.time, |live| live.time);
        ui.label(format!(
            "time {:.3} s · speed ×{} · {}",
            if view.paused { view.time } else { live_time },
            view.speed,
            if view.paused { "paused" } else { "running" }
        ));
        ui.horizontal_wrapped(|ui| {
            let mut button = |ui: &mut egui::Ui, text: &str, action: Action| {
                if ui.button(text).clicked() {
                    requests.push(PanelRequest::Act(action));
                }
            };
            button(ui, if view.paused { "resume" } else { "pause" }, Action::TogglePause);
            button(ui, "−1 s", Action::Seek(-1.0));
            button(ui, "+1 s", Action::Seek(1.0));
            button(ui, "◀ frame", Action::Step(-1));
            button(ui, "frame ▶", Action::Step(1));
            button(ui, "÷2", Action::Slower);
            button(ui, "×2", Action::Faster);
            button(ui, "reverse", Action::Reverse);
            button(ui, "0", Action::Restart);
        });
    }

    /// The last frames' times as a line, with their median.
    fn frame_time_graph(&self, ui: &mut egui::Ui) {
        let frame_times = self.live.as_ref().map_or(&[][..], |live| &live.frame_times);
        let mut sorted: Vec<f64> = frame_times.iter().map(|&ms| f64::from(ms)).collect();
        sorted.sort_by(f64::total_cmp);
        let median = if sorted.is_empty() { 0.0 } else { crate::statistics::median(&sorted) };
        let highest = sorted.last().copied().unwrap_or(1.0).max(1.0) as f32;
        ui.label(format!(
            "frame time: median {median:.1} ms, at most {highest:.1} ms over the last {} frames",
            sorted.len()
        ));
        let (response, painter) =
            ui.allocate_painter(egui::vec2(ui.available_width().max(240.0), 48.0), egui::Sense::hover());
        let rect = response.rect;
        painter.rect_filled(rect, 2.0, egui::Color32::from_gray(30));
        let points: Vec<egui::Pos2> = frame_times
            .iter()
            .enumerate()
            .map(|(index, time)| {
                let x = rect.left() + rect.width() * index as f32 / (GRAPH_FRAMES - 1) as f32;
                egui::pos2(x, rect.bottom() - rect.height() * time / highest)
            })
            .collect();
        painter.add(egui::Shape::line(points, egui::Stroke::new(1.5, egui::Color32::from_rgb(120, 200, 255))));
    }
}

/// The widget for one key; the new value when the user changed it.
fn option_widget(ui: &mut egui::Ui, key: &str, kind: ValueKind, options: &Options) -> Option<toml::Value> {
    let text = options.value_text(key).expect("every key has a value");
    let current: toml::Value = toml::from_str::<toml::Table>(&format!("v = {text}")).ok()?.remove("v")?;
    match kind {
        ValueKind::Boolean => {
            let mut value = current.as_bool()?;
            ui.checkbox(&mut value, "").changed().then_some(toml::Value::Boolean(value))
        }
        ValueKind::Integer { min, max } => {
            let mut value = current.as_integer()?;
            ui.add(egui::Slider::new(&mut value, min..=max)).changed().then_some(toml::Value::Integer(value))
        }
        ValueKind::Number { min, max } => {
            let mut value = current.as_float().or_else(|| current.as_integer().map(|v| v as f64))?;
            let wide = max >= 1000.0 * min.max(1.0);
            ui.add(egui::Slider::new(&mut value, min..=max).logarithmic(wide))
                .changed()
                .then_some(toml::Value::Float(value))
        }
        ValueKind::Choice(choices) => {
            let mut value = current.as_str()?.to_string();
            let before = value.clone();
            egui::ComboBox::from_id_salt(key).selected_text(&value).show_ui(ui, |ui| {
                for choice in choices {
                    ui.selectable_value(&mut value, choice.to_string(), *choice);
                }
            });
            (value != before).then_some(toml::Value::String(value))
        }
    }
}

fn help_window(context: &egui::Context) {
    egui::Window::new("Keys").anchor(egui::Align2::RIGHT_TOP, [-12.0, 12.0]).resizable(false).show(context, |ui| {
        ui.label("Drag with the left mouse button to steer the camera.");
        for line in key_help_lines() {
            ui.label(line);
        }
    });
}
