//! `PASS = "auto"`: the fragment pass or the compute entry point, whichever
//! this adapter runs faster. Both draw the same pixels; which is faster
//! depends on the adapter (on lavapipe the fragment pass, by 1.4× with
//! antialiasing and 4× without; some GPUs were seen to run fragment work far
//! slower than compute). An adapter measured here is looked up in a table;
//! any other is timed at start-up, a few small frames of each, side by side.

use super::compute::{ComputeTracer, COMPUTE_FORMAT};
use super::fragment::FragmentTracer;
use super::timing::{median, time_side_by_side, TimingError};
use super::WgslSource;
use crate::config::{Options, TracePass};
use crate::gpu::Gpu;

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
    pub pass: TracePass,
    pub reason: String,
}

/// The pass `options` ask for on `gpu`'s adapter: as set, or, for "auto",
/// from the table or a short timing of both.
pub fn choose_pass(gpu: &Gpu, options: &Options, source: &WgslSource) -> Result<PassChoice, TimingError> {
    if options.pass != TracePass::Auto {
        return Ok(PassChoice { pass: options.pass, reason: format!("PASS = \"{}\"", options.pass.name()) });
    }
    let adapter = gpu.adapter_description();
    if let Some((_, pass, reason)) = MEASURED.iter().find(|(name, _, _)| adapter.contains(name)) {
        return Ok(PassChoice { pass: *pass, reason: format!("PASS = \"auto\": {}, {reason}", pass.name()) });
    }
    let (fragment, compute) = time_both_passes(gpu, options, source)?;
    let pass = if compute < fragment { TracePass::Compute } else { TracePass::Fragment };
    Ok(PassChoice {
        pass,
        reason: format!(
            "PASS = \"auto\": {}, timed here: fragment {fragment:.2} ms, compute {compute:.2} ms at {}×{}",
            pass.name(),
            PROBE_SIZE.0,
            PROBE_SIZE.1
        ),
    })
}

/// The median frame times in milliseconds of the fragment pass and the
/// compute entry point at [`PROBE_SIZE`], timed side by side.
fn time_both_passes(gpu: &Gpu, options: &Options, source: &WgslSource) -> Result<(f64, f64), TimingError> {
    let device = &gpu.device;
    let mut fragment = FragmentTracer::new(device, COMPUTE_FORMAT, options, source);
    let mut compute = ComputeTracer::new(device, options, source);
    let (times, _) = time_side_by_side(gpu, PROBE_SIZE, PROBE_FRAMES, &mut [&mut fragment, &mut compute])?;
    Ok((median(&times[0]), median(&times[1])))
}

/// `options` with "auto" replaced by the pass chosen for `gpu`.
pub fn resolve_pass(gpu: &Gpu, options: &Options, source: &WgslSource) -> Result<(Options, PassChoice), TimingError> {
    let choice = choose_pass(gpu, options, source)?;
    Ok((Options { pass: choice.pass, ..*options }, choice))
}

/// The pass of a renderer that lives through changes of the options (the
/// window's): PASS as last resolved, and what "auto" chose, kept while PASS
/// stays "auto", so that editing another option does not time the passes
/// again.
#[derive(Debug, Clone, PartialEq)]
pub struct PassInForce {
    /// What "auto" chose; `None` while PASS names a pass itself.
    auto: Option<TracePass>,
    /// The pass in force, and why.
    pub choice: PassChoice,
}

impl PassInForce {
    /// The pass `options` ask for on `gpu` (see [`resolve_pass`]), with
    /// them resolved.
    pub fn new(gpu: &Gpu, options: &Options, source: &WgslSource) -> Result<(Self, Options), TimingError> {
        let (resolved, choice) = resolve_pass(gpu, options, source)?;
        let auto = (options.pass == TracePass::Auto).then_some(choice.pass);
        Ok((Self { auto, choice }, resolved))
    }

    /// `options` with their pass resolved: "auto" keeps the pass it chose
    /// while PASS stays "auto"; another PASS, or a new "auto", chooses again.
    /// Where the timing fails, the fragment pass traces and the error says
    /// why.
    pub fn resolve(&mut self, gpu: &Gpu, options: &Options, source: &WgslSource) -> Result<Options, TimingError> {
        if let Some(pass) = self.auto.filter(|_| options.pass == TracePass::Auto) {
            return Ok(Options { pass, ..*options });
        }
        match Self::new(gpu, options, source) {
            Ok((chosen, resolved)) => {
                *self = chosen;
                Ok(resolved)
            }
            Err(error) => {
                self.auto = None;
                self.choice = PassChoice { pass: TracePass::Fragment, reason: format!("timing failed: {error}") };
                Err(error)
            }
        }
    }
}
