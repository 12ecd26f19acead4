//! The benchmark: the tracers `spheres bench` names, timed side by side
//! through [`time_side_by_side`] (warm-up frames, then each frame on its
//! own, the animation advancing 1/60 s a frame, every tracer drawing each
//! frame in turn), reported as medians with their spread.

use crate::config::{AntialiasingMode, Options};
use crate::gpu::Gpu;
use crate::render::{
    time_side_by_side, Drawn, GlslError, OffscreenError, RenderPlan, Renderer, ShadertoyHost, Target, TimingError,
    TimingSource, TracedPass, Tracer, Tracing, WgslSource, FRAME_FORMAT,
};
use crate::statistics::median;

/// The built-in tracers `spheres bench --entry` names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Entry {
    /// The product's full-screen fragment pass, in one pass: every sample
    /// of the options' sampling in every pixel.
    Fragment,
    /// `ANTIALIASING_MODE = "adaptive"`: the centre samples, then the
    /// others only where they can change the pixel (the options'
    /// `SAMPLE_GRID`, or the seed's nine); all three passes timed.
    Adaptive,
    /// `PASS = "compute"`: the same functions from `cs_main` into a storage
    /// texture. Only that pass is timed, not the copy onto the target that
    /// follows it in the window and `render`: on lavapipe, timestamps around
    /// a compute pass that a render pass follows read far too little.
    Compute,
    /// Adaptive antialiasing in compute form (`PASS = "compute"`): the
    /// probe, the listing and the full path over the list; all three timed.
    AdaptiveCompute,
    /// What the window draws each frame: the renderer with the tracer that
    /// the options and `PASS` choose, `RENDER_SCALE` included, onto an 8-bit
    /// storage-capable target as onto a surface that allows storage (the
    /// compute pass writes it without a copy; docs/speed.md).
    Window,
    /// Not the port: the original's algorithm restated in GLSL
    /// (`shaders/original.glsl`) through the Shadertoy host.
    Glsl,
}

impl Entry {
    /// The entry of the tracer the drawn options make the window and
    /// `render` use on `device` (their render plan's).
    pub fn chosen_by(device: &wgpu::Device, drawn: &Drawn) -> Self {
        match RenderPlan::new(device, Target::storage(FRAME_FORMAT), drawn).tracing {
            Tracing::AdaptiveCompute => Entry::AdaptiveCompute,
            Tracing::Adaptive(_) => Entry::Adaptive,
            Tracing::Compute => Entry::Compute,
            Tracing::Fragment => Entry::Fragment,
        }
    }

    /// The name the report's header and ratios use.
    pub fn name(self) -> &'static str {
        match self {
            Entry::Fragment => "Fragment",
            Entry::Adaptive => "Adaptive",
            Entry::Compute => "Compute",
            Entry::AdaptiveCompute => "AdaptiveCompute",
            Entry::Window => "Window",
            Entry::Glsl => "Glsl",
        }
    }

    /// The value of `--entry` that names it (`adaptive-compute`).
    pub fn flag(self) -> String {
        use clap::ValueEnum;
        // clap gives every variant a value (none is skipped).
        self.to_possible_value().expect("every entry has a flag").get_name().to_string()
    }

    /// The tracer, drawing into [`FRAME_FORMAT`] storage targets: the
    /// window's renderer for `drawn`, or one way of tracing of it alone at
    /// the target's size (built by the same render plans); fragment and
    /// compute take their WGSL from `source`.
    pub fn tracer(self, device: &wgpu::Device, drawn: &Drawn, source: &WgslSource) -> Box<dyn Tracer> {
        let target = Target::storage(FRAME_FORMAT);
        let options = drawn.options();
        let (mode, pass) = match self {
            Entry::Fragment => (AntialiasingMode::Grid, TracedPass::Fragment),
            Entry::Adaptive => (AntialiasingMode::Adaptive, TracedPass::Fragment),
            Entry::Compute => (AntialiasingMode::Grid, TracedPass::Compute),
            Entry::AdaptiveCompute => (AntialiasingMode::Adaptive, TracedPass::Compute),
            Entry::Window => return Box::new(Renderer::new(device, target, drawn, source)),
            Entry::Glsl => return Box::new(ShadertoyHost::original(device, FRAME_FORMAT, options)),
        };
        // Adaptive antialiasing adapts the options' SAMPLE_GRID, or the
        // seed's nine where they have no grid of 2 × 2 or more.
        let seeds = mode == AntialiasingMode::Adaptive && options.sample_grid < 2;
        let alone = Options {
            antialiasing_mode: mode,
            antialiasing_enabled: options.antialiasing_enabled || seeds,
            sample_grid: if seeds { 0 } else { options.sample_grid },
            render_scale: 1.0,
            ..*options
        };
        let drawn = Drawn::new(&alone, pass);
        Box::new(RenderPlan::new(device, target, &drawn).build(device, source, &drawn))
    }
}

/// A tracer and the names the report gives it.
pub struct NamedTracer {
    /// In the header and the ratios: an entry's name, a GLSL file's path.
    pub name: String,
    /// At the start of its line of times: an entry's name in lower case.
    pub line_label: String,
    pub tracer: Box<dyn Tracer>,
}

impl NamedTracer {
    pub fn entry(device: &wgpu::Device, entry: Entry, drawn: &Drawn, source: &WgslSource) -> Self {
        Self { name: entry.name().to_string(), line_label: entry.flag(), tracer: entry.tracer(device, drawn, source) }
    }

    /// A Shadertoy `mainImage` shader (`bench --glsl FILE`) through the
    /// Shadertoy host, with `ANTIALIASING_ENABLED` and `DEPTH` as defines.
    pub fn glsl(device: &wgpu::Device, name: &str, source: &str, options: &Options) -> Result<Self, MeasureError> {
        let host = ShadertoyHost::with_options(device, FRAME_FORMAT, source, options)
            .map_err(|error| MeasureError::Glsl { name: name.to_string(), error })?;
        Ok(Self { name: name.to_string(), line_label: name.to_string(), tracer: Box::new(host) })
    }
}

/// One measured configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct Measurement {
    pub median_ms: f64,
    pub min_ms: f64,
    pub max_ms: f64,
    pub frames: usize,
    pub source: TimingSource,
}

impl Measurement {
    /// The slowest frame's time over the fastest's.
    pub fn spread(&self) -> f64 {
        self.max_ms / self.min_ms
    }
}

/// Frames of one configuration whose slowest took more than this many
/// times the fastest make medians, and their ratios, that move from run to
/// run: on lavapipe, adaptive against the grid, the spread of a run's
/// frames followed how far its ratio moved from the next run's
/// (docs/speed.md, "Figures behind the code").
pub const WIDE_SPREAD: f64 = 1.25;

/// A warning for the report where any of `measurements` spread more than
/// [`WIDE_SPREAD`], else `None`.
pub fn wide_spread_note(measurements: &[Measurement]) -> Option<String> {
    let widest = measurements.iter().map(Measurement::spread).fold(1.0, f64::max);
    (widest > WIDE_SPREAD).then(|| {
        format!(
            "note: a slowest frame took {widest:.2} times its fastest, so these medians and ratios may move \
             between runs (a busy machine, or many threads for small frames): compare several runs"
        )
    })
}

/// Why a measurement could not be made.
#[derive(Debug, thiserror::Error)]
pub enum MeasureError {
    #[error("--frames must be at least 1")]
    NoFrames,
    #[error("name at least one --entry or --glsl")]
    NothingToTime,
    #[error("a frame of {width}×{height} pixels is not possible: width and height must each be from 1 to {max} on this adapter")]
    BadSize { width: u32, height: u32, max: u32 },
    #[error(transparent)]
    Timing(#[from] TimingError),
    #[error("wgpu reported errors while benchmarking: {0}")]
    Validation(String),
    #[error(transparent)]
    Offscreen(#[from] OffscreenError),
    #[error("{name} is not a Shadertoy shader the host can run:\n{error}")]
    Glsl { name: String, error: GlslError },
    #[error("cannot write {path}: {reason}")]
    Write { path: String, reason: std::io::Error },
    #[error("cannot draw the chart {path}: {message}")]
    Chart { path: String, message: String },
    #[error("cannot read {path}: {reason}")]
    Read { path: String, reason: String },
}

pub use crate::render::WARM_UP_FRAMES;

/// Times `frames` frames of `drawn` at `size` through the tracer they
/// choose (see [`Entry::chosen_by`]).
pub fn measure(gpu: &Gpu, drawn: &Drawn, size: (u32, u32), frames: usize) -> Result<Measurement, MeasureError> {
    let entry = Entry::chosen_by(&gpu.device, drawn);
    let tracer = NamedTracer::entry(&gpu.device, entry, drawn, &WgslSource::embedded());
    let mut measurements = measure_side_by_side(gpu, size, frames, &mut [tracer])?;
    Ok(measurements.remove(0))
}

/// Refuses no frames, and a size this adapter cannot draw.
pub fn check_frames_and_size(gpu: &Gpu, size: (u32, u32), frames: usize) -> Result<(), MeasureError> {
    if frames == 0 {
        return Err(MeasureError::NoFrames);
    }
    let max = gpu.max_texture_size();
    if size.0 == 0 || size.1 == 0 || size.0 > max || size.1 > max {
        return Err(MeasureError::BadSize { width: size.0, height: size.1, max });
    }
    Ok(())
}

/// Times `tracers` side by side, each drawing into the same
/// [`FRAME_FORMAT`] target; one measurement per tracer, in order.
pub fn measure_side_by_side(
    gpu: &Gpu,
    size: (u32, u32),
    frames: usize,
    tracers: &mut [NamedTracer],
) -> Result<Vec<Measurement>, MeasureError> {
    check_frames_and_size(gpu, size, frames)?;
    if tracers.is_empty() {
        return Err(MeasureError::NothingToTime);
    }
    let mut tracers: Vec<&mut dyn Tracer> =
        tracers.iter_mut().map(|named| -> &mut dyn Tracer { &mut *named.tracer }).collect();
    let (times, source) = time_side_by_side(gpu, size, frames, &mut tracers)?;
    let errors = gpu.take_errors();
    if !errors.is_empty() {
        return Err(MeasureError::Validation(errors.join("; ")));
    }
    Ok(times
        .into_iter()
        .map(|times| Measurement {
            median_ms: median(&times),
            min_ms: times[0],
            max_ms: times[times.len() - 1],
            frames,
            source,
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn measured(min_ms: f64, max_ms: f64) -> Measurement {
        Measurement { median_ms: min_ms, min_ms, max_ms, frames: 8, source: TimingSource::WallClock }
    }

    #[test]
    fn frames_as_close_as_an_idle_hosts_get_no_note() {
        assert_eq!(wide_spread_note(&[measured(49.7, 51.8), measured(22.4, 23.0)]), None);
    }

    #[test]
    fn one_tracer_spread_as_on_a_shared_vm_gets_the_note_with_its_spread() {
        let note = wide_spread_note(&[measured(49.7, 51.8), measured(28.7, 46.2)]).expect("a note");
        assert!(note.contains("1.61 times"), "{note}");
    }
}
