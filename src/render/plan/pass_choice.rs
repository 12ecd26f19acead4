//! `PASS = "auto"`: the fragment pass or the compute entry point, whichever
//! this adapter runs faster. Both draw the same pixels; which is faster
//! depends on the adapter (docs/speed.md has the pass table). An adapter
//! measured here is looked up in a table; any other is timed at start-up,
//! a few small frames of each, side by side. Where that timing fails the
//! fragment pass traces and the choice's reason says why: every caller
//! takes it the same way (the window shows it, the commands print it).

use super::drawn::{Drawn, TracedPass};
use super::render_plan::RenderPlan;
use crate::config::{Options, TracePass};
use crate::gpu::Gpu;
use crate::render::interface::formats::{Target, FRAME_FORMAT};
use crate::render::passes::timing::{time_side_by_side, TimingError};
use crate::render::passes::tracer::Tracer;
use crate::render::shader::source::WgslSource;
use crate::statistics::median;

/// Adapters whose faster pass was measured side by side, by a part of their
/// name, with where the measurement is written down.
const MEASURED: &[(&str, TracePass, &str)] = &[
    (
        "llvmpipe",
        TracePass::Fragment,
        "measured on lavapipe: fragment 226.6 ms, compute 240.5 ms at 640×360 (docs/speed.md)",
    ),
    (
        "NVIDIA H100",
        TracePass::Compute,
        "measured on an H100: fragment 26.5 ms, compute 0.839 ms at 1920×1080 (docs/speed.md)",
    ),
    (
        "NVIDIA H200",
        TracePass::Compute,
        "measured on an H200: fragment 26.5 ms, compute 0.825 ms at 1920×1080 (docs/speed.md)",
    ),
];

/// The size and number of the frames timed at start-up (after the warm-up
/// ones): enough for a GPU to tell the two apart, little enough to cost a
/// fraction of a second.
const PROBE_SIZE: (u32, u32) = (320, 180);
const PROBE_FRAMES: usize = 4;

/// The pass chosen, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct PassChoice {
    pub pass: TracedPass,
    pub reason: String,
    /// Whether "auto" fell back to the fragment pass because timing the
    /// passes failed: the reason says why, and every caller shows it.
    pub fell_back: bool,
}

impl PassChoice {
    fn named(pass: TracedPass, reason: String) -> Self {
        Self { pass, reason, fell_back: false }
    }
}

/// The pass `options` ask for on `gpu`'s adapter: as set, or, for "auto",
/// from the table or a short timing of both; the fragment pass where that
/// timing fails, with the failure as its reason.
pub fn choose_pass(gpu: &Gpu, options: &Options, source: &WgslSource) -> PassChoice {
    if let Some(pass) = TracedPass::named(options.pass) {
        return PassChoice::named(pass, format!("PASS = \"{}\"", options.pass.name()));
    }
    let adapter = gpu.adapter_description();
    if let Some((_, pass, reason)) = MEASURED.iter().find(|(name, _, _)| adapter.contains(name)) {
        let pass = TracedPass::named(*pass).expect("the table names passes");
        return PassChoice::named(pass, format!("PASS = \"auto\": {}, {reason}", pass.option().name()));
    }
    match time_both_passes(gpu, options, source) {
        Ok((fragment, compute)) => {
            let pass = if compute < fragment { TracedPass::Compute } else { TracedPass::Fragment };
            let (width, height) = PROBE_SIZE;
            PassChoice::named(
                pass,
                format!(
                    "PASS = \"auto\": {}, timed here: fragment {fragment:.2} ms, compute {compute:.2} ms at \
                     {width}×{height}",
                    pass.option().name()
                ),
            )
        }
        Err(error) => PassChoice {
            pass: TracedPass::Fragment,
            reason: format!("PASS = \"auto\" could not time the passes ({error}); the fragment pass traces"),
            fell_back: true,
        },
    }
}

/// The median frame times in milliseconds of the fragment pass and the
/// compute entry point at [`PROBE_SIZE`], timed side by side.
fn time_both_passes(gpu: &Gpu, options: &Options, source: &WgslSource) -> Result<(f64, f64), TimingError> {
    let device = &gpu.device;
    let target = Target::storage(FRAME_FORMAT);
    let tracer = |pass: TracedPass| {
        let drawn = Drawn::new(options, pass);
        RenderPlan::new(device, target, &drawn).build(device, source, &drawn)
    };
    let (mut fragment, mut compute) = (tracer(TracedPass::Fragment), tracer(TracedPass::Compute));
    let mut tracers: [&mut dyn Tracer; 2] = [&mut fragment, &mut compute];
    let (times, _) = time_side_by_side(gpu, PROBE_SIZE, PROBE_FRAMES, &mut tracers)?;
    Ok((median(&times[0]), median(&times[1])))
}

/// `options` as drawn on `gpu`: "auto" replaced by the pass chosen.
pub fn resolve_pass(gpu: &Gpu, options: &Options, source: &WgslSource) -> (Drawn, PassChoice) {
    let choice = choose_pass(gpu, options, source);
    (Drawn::new(options, choice.pass), choice)
}

/// The pass of a renderer that lives through changes of the options (the
/// window's): PASS as last resolved, and what "auto" chose, kept while PASS
/// stays "auto", so that editing another option does not time the passes
/// again.
#[derive(Debug, Clone, PartialEq)]
pub struct PassInForce {
    /// What "auto" chose; `None` while PASS names a pass itself.
    auto: Option<TracedPass>,
    /// The pass in force, and why.
    pub choice: PassChoice,
}

impl PassInForce {
    /// The pass `options` ask for on `gpu` (see [`resolve_pass`]), and
    /// them as drawn.
    pub fn new(gpu: &Gpu, options: &Options, source: &WgslSource) -> (Self, Drawn) {
        let (drawn, choice) = resolve_pass(gpu, options, source);
        let auto = (options.pass == TracePass::Auto).then_some(choice.pass);
        (Self { auto, choice }, drawn)
    }

    /// `options` as drawn: "auto" keeps the pass it chose while PASS stays
    /// "auto"; another PASS, or a new "auto", chooses again.
    pub fn resolve(&mut self, gpu: &Gpu, options: &Options, source: &WgslSource) -> Drawn {
        if let Some(pass) = self.auto.filter(|_| options.pass == TracePass::Auto) {
            return Drawn::new(options, pass);
        }
        let (chosen, drawn) = Self::new(gpu, options, source);
        *self = chosen;
        drawn
    }
}
