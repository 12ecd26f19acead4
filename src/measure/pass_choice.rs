//! `PASS = "auto"`: the fragment pass or the compute entry point, whichever
//! this adapter runs faster. Both draw the same pixels; which is faster
//! depends on the adapter (on lavapipe the fragment pass, by 1.4× with
//! antialiasing and 4× without; some GPUs were seen to run fragment work far
//! slower than compute). An adapter measured here is looked up in a table;
//! any other is timed at start-up, a few small frames of each, side by side.

use super::bench::{measure_side_by_side, Entry, MeasureError, NamedTracer};
use crate::config::{Options, TracePass};
use crate::gpu::Gpu;
use crate::render::WgslSource;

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
];

/// The size and number of the frames timed at start-up: enough for a GPU to
/// tell the two apart, little enough to cost a fraction of a second.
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
pub fn choose_pass(gpu: &Gpu, options: &Options, source: &WgslSource) -> Result<PassChoice, MeasureError> {
    if options.pass != TracePass::Auto {
        return Ok(PassChoice { pass: options.pass, reason: format!("PASS = \"{}\"", options.pass.name()) });
    }
    let adapter = gpu.adapter_description();
    if let Some((_, pass, reason)) = MEASURED.iter().find(|(name, _, _)| adapter.contains(name)) {
        return Ok(PassChoice { pass: *pass, reason: format!("PASS = \"auto\": {}, {reason}", pass.name()) });
    }
    let tracers =
        [Entry::Fragment, Entry::Compute].map(|entry| NamedTracer::entry(&gpu.device, entry, options, source));
    let times = measure_side_by_side(gpu, PROBE_SIZE, PROBE_FRAMES, &tracers)?;
    let (fragment, compute) = (times[0].median_ms, times[1].median_ms);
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

/// `options` with "auto" replaced by the pass chosen for `gpu`.
pub fn resolve_pass(gpu: &Gpu, options: &Options, source: &WgslSource) -> Result<(Options, PassChoice), MeasureError> {
    let choice = choose_pass(gpu, options, source)?;
    Ok((Options { pass: choice.pass, ..*options }, choice))
}
