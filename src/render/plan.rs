//! The render plan: what the options and the adapter decide about the GPU
//! work, resolved once per option set, with the reason for each choice.
//!
//! The plan names the tracer (one pass or adaptive antialiasing's three,
//! fragment or compute), how adaptive antialiasing shares its full path,
//! and the shader's pipeline constants. It holds only what the pipelines
//! depend on: two option sets with the same plan draw through the same
//! pipelines, and the continuous options ([`super::LiveUniforms`]) and the
//! window's own keys are not in it. [`TracerKind::choose`] is the one place
//! that decides the tracer; the window, `render`, `record`, `bench` and the
//! browser page all ask it.

use super::adaptive::{AdaptiveTracer, FullPathSharing};
use super::adaptive_compute::AdaptiveComputeTracer;
use super::compute::ComputeTracer;
use super::compute_copy::ComputeCopyTracer;
use super::fragment::FragmentTracer;
use super::interface::{compute_storage_name, COMPUTE_FORMAT};
use super::shader::{self, WgslSource};
use super::tracer::Tracer;
use crate::config::{AntialiasingMode, Options, TracePass};

/// What a renderer draws onto: the format, and whether the target may be
/// bound as a storage texture. The compute pass writes such a target of
/// its own format directly; any other target gets its frame through the
/// copy pass.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Target {
    pub format: wgpu::TextureFormat,
    pub storage: bool,
}

impl Target {
    /// A target drawn into as a render attachment only (a window's surface).
    pub fn attachment(format: wgpu::TextureFormat) -> Self {
        Self { format, storage: false }
    }

    /// A target with `STORAGE_BINDING` usage as well.
    pub fn storage(format: wgpu::TextureFormat) -> Self {
        Self { format, storage: true }
    }

    /// `base` with `STORAGE_BINDING` added for a storage target: the usage
    /// its texture must be made with.
    pub fn usage(self, base: wgpu::TextureUsages) -> wgpu::TextureUsages {
        if self.storage {
            base | wgpu::TextureUsages::STORAGE_BINDING
        } else {
            base
        }
    }

    /// Whether the compute entry points can write it as it is: a storage
    /// texture of a format they write (see `compute_storage_name`).
    pub fn takes_compute_writes(self) -> bool {
        self.storage && compute_storage_name(self.format).is_some()
    }
}

/// Which tracer draws the frames.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TracerKind {
    /// `fs_main` over one full-screen triangle.
    Fragment,
    /// Adaptive antialiasing's three full-screen passes.
    Adaptive,
    /// `cs_main`, then a copy onto the target.
    Compute,
    /// Adaptive antialiasing's three dispatches, then a copy onto the target.
    AdaptiveCompute,
}

impl TracerKind {
    /// The tracer for `options` (their `PASS` already resolved: "auto" is
    /// taken as the fragment pass) drawing onto `target`. A 32-bit float
    /// target without storage usage (the offscreen `LINEAR_FORMAT` one,
    /// which exists to see the shader's values exactly) gets a fragment
    /// pass, since compute would reach it through its own 8-bit texture; a
    /// storage one, as the scaled frame
    /// ([`super::interface::SCALED_FORMAT`]) is, the compute pass writes
    /// itself, unrounded.
    pub fn choose(options: &Options, target: Target) -> Self {
        let full_floats = target.format.block_copy_size(None).is_some_and(|bytes| bytes > 8);
        let compute = options.pass == TracePass::Compute && (!full_floats || target.takes_compute_writes());
        match (adapts(options), compute) {
            (true, true) => Self::AdaptiveCompute,
            (true, false) => Self::Adaptive,
            (false, true) => Self::Compute,
            (false, false) => Self::Fragment,
        }
    }

    /// Its name in the log and the browser page's settings.
    pub fn name(self) -> &'static str {
        match self {
            Self::Fragment => "fragment",
            Self::Adaptive => "adaptive",
            Self::Compute => "compute",
            Self::AdaptiveCompute => "adaptive-compute",
        }
    }

    /// Whether it is adaptive antialiasing in either form.
    pub fn is_adaptive(self) -> bool {
        matches!(self, Self::Adaptive | Self::AdaptiveCompute)
    }
}

/// Whether `options` ask for adaptive antialiasing: the seed's grid
/// (antialiasing on, no `SAMPLE_GRID`) in adaptive mode.
pub fn adapts(options: &Options) -> bool {
    options.antialiasing_enabled && options.sample_grid == 0 && options.antialiasing_mode == AntialiasingMode::Adaptive
}

/// What the pipelines of a frame are built from.
#[derive(Debug, Clone, PartialEq)]
pub struct RenderPlan {
    pub tracer: TracerKind,
    /// How adaptive antialiasing shares the full path; `None` for the others.
    pub sharing: Option<FullPathSharing>,
    /// The shader's pipeline constants (see [`shader::pipeline_constants`]).
    pub constants: Vec<(&'static str, f64)>,
    /// Whether a compute tracer writes the target itself (no copy pass).
    pub direct: bool,
    /// What the tracer draws onto: the caller's target, or at a render
    /// scale other than 1 the renderer's scaled frame.
    pub target: Target,
}

impl RenderPlan {
    /// The plan for `options` (their `PASS` resolved) onto `target` on
    /// `device`.
    pub fn new(device: &wgpu::Device, target: Target, options: &Options) -> Self {
        let tracer = TracerKind::choose(options, target);
        let sharing = match tracer {
            TracerKind::Adaptive => Some(FullPathSharing::for_device(device)),
            // The compute form lists the full path's pixels instead.
            TracerKind::AdaptiveCompute => Some(FullPathSharing::Quad),
            TracerKind::Fragment | TracerKind::Compute => None,
        };
        let compute = matches!(tracer, TracerKind::Compute | TracerKind::AdaptiveCompute);
        let direct = compute && target.takes_compute_writes();
        Self { tracer, sharing, constants: shader::pipeline_constants(options, device), direct, target }
    }

    /// Builds the plan's tracer: `options` must be the ones it was made of,
    /// up to what it leaves out (the live options set the tracer's first
    /// uniforms).
    pub fn build(&self, device: &wgpu::Device, options: &Options, source: &WgslSource) -> Box<dyn Tracer> {
        let target_format = self.target.format;
        // The compute tracers write the target's format where they write it
        // directly, else their own 8-bit texture, copied.
        let writes = if self.direct { target_format } else { COMPUTE_FORMAT };
        match self.tracer {
            TracerKind::Fragment => Box::new(FragmentTracer::new(device, target_format, options, source)),
            TracerKind::Adaptive => {
                let sharing = self.sharing.unwrap_or(FullPathSharing::Quad);
                Box::new(AdaptiveTracer::with_sharing(device, target_format, options, source, sharing))
            }
            TracerKind::Compute | TracerKind::AdaptiveCompute => {
                let tracer: Box<dyn Tracer> = if self.tracer == TracerKind::Compute {
                    Box::new(ComputeTracer::writing(device, options, source, writes))
                } else {
                    Box::new(AdaptiveComputeTracer::writing(device, options, source, writes))
                };
                if self.direct {
                    tracer
                } else {
                    Box::new(ComputeCopyTracer::new(device, target_format, tracer))
                }
            }
        }
    }

    /// Why `options` (the ones it was made of) got this plan: a sentence
    /// for the tracer and, with adaptive antialiasing, one for its sharing.
    pub fn reasons(&self, options: &Options) -> Vec<String> {
        let samples = if !options.antialiasing_enabled {
            "one sample a pixel: ANTIALIASING_ENABLED = false".to_string()
        } else if options.sample_grid > 0 {
            format!("{0} × {0} samples a pixel: SAMPLE_GRID = {0}", options.sample_grid)
        } else if adapts(options) {
            "the seed's nine samples where they can change the pixel: ANTIALIASING_MODE = \"adaptive\"".to_string()
        } else {
            "the seed's nine samples in every pixel: ANTIALIASING_MODE = \"grid\"".to_string()
        };
        let pass = match self.tracer {
            TracerKind::Compute | TracerKind::AdaptiveCompute => "through the compute entry points: PASS = \"compute\"",
            TracerKind::Fragment | TracerKind::Adaptive if options.pass == TracePass::Compute => {
                "through the fragment pass: a float target keeps the values that compute would round to 8 bits"
            }
            TracerKind::Fragment | TracerKind::Adaptive => "through the fragment pass",
        };
        let mut reasons = vec![format!("{samples}, {pass}")];
        match (self.tracer, self.sharing) {
            (TracerKind::Adaptive, Some(FullPathSharing::Vector)) => reasons
                .push("the full path shared by SIMD vector: a CPU adapter with subgroups of eight lanes".to_string()),
            (TracerKind::Adaptive, Some(FullPathSharing::Quad)) => {
                reasons.push("the full path shared by quad of pixels: the form every adapter runs".to_string())
            }
            (TracerKind::AdaptiveCompute, _) => {
                reasons.push("the full path over a list of the pixels that need it, dispatched indirectly".to_string())
            }
            _ => {}
        }
        match self.tracer {
            TracerKind::Compute | TracerKind::AdaptiveCompute if self.direct => reasons
                .push("written straight into the target, a storage texture the compute pass can write".to_string()),
            TracerKind::Compute | TracerKind::AdaptiveCompute => reasons.push(
                "copied onto the target by a full-screen pass: it is no storage texture the compute pass can write"
                    .to_string(),
            ),
            _ => {}
        }
        reasons
    }

    /// The plan in words, for the log: the tracer and its sharing.
    pub fn describe(&self) -> String {
        let sharing = match self.sharing {
            Some(FullPathSharing::Vector) => ", full path shared by SIMD vector",
            Some(FullPathSharing::Quad) if self.tracer == TracerKind::Adaptive => ", full path shared by quad",
            _ => "",
        };
        let copy = match self.tracer {
            TracerKind::Compute | TracerKind::AdaptiveCompute if self.direct => ", written directly",
            TracerKind::Compute | TracerKind::AdaptiveCompute => ", copied onto the target",
            _ => "",
        };
        format!("{}{sharing}{copy}", self.tracer.name())
    }

    /// What differs from `earlier`, in words: the tracer and every pipeline
    /// constant that changed (`DEPTH 3 → 4`).
    pub fn changes_from(&self, earlier: &RenderPlan) -> String {
        let mut changes = Vec::new();
        if self.tracer != earlier.tracer || self.sharing != earlier.sharing || self.direct != earlier.direct {
            changes.push(format!("tracer {} → {}", earlier.describe(), self.describe()));
        }
        if self.target != earlier.target {
            changes.push(format!("target {:?} → {:?}", earlier.target.format, self.target.format));
        }
        for (name, value) in &self.constants {
            let before = earlier.constants.iter().find(|(other, _)| other == name).map(|(_, value)| *value);
            if before != Some(*value) {
                let before = before.map_or_else(|| "unset".to_string(), |value| value.to_string());
                changes.push(format!("{name} {before} → {value}"));
            }
        }
        if changes.is_empty() {
            "nothing the pipelines depend on".to_string()
        } else {
            changes.join(", ")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::interface::SCALED_FORMAT;
    use crate::render::LINEAR_FORMAT;

    /// Compute writes the targets it can write as they are (the 8-bit
    /// storage ones and the scaled frame's 32-bit floats); a 32-bit float
    /// target it cannot write keeps the fragment pass, which draws the
    /// shader's values into it unrounded.
    #[test]
    fn compute_takes_the_targets_it_writes_and_no_float_target_it_would_round() {
        let compute = Options { pass: TracePass::Compute, ..Options::default() };
        let adaptive = Options { antialiasing_mode: AntialiasingMode::Adaptive, ..compute };
        for (options, on_compute) in [(compute, TracerKind::Compute), (adaptive, TracerKind::AdaptiveCompute)] {
            assert_eq!(TracerKind::choose(&options, Target::storage(SCALED_FORMAT)), on_compute);
            assert_eq!(TracerKind::choose(&options, Target::storage(COMPUTE_FORMAT)), on_compute);
            assert_eq!(TracerKind::choose(&options, Target::attachment(COMPUTE_FORMAT)), on_compute);
        }
        assert_eq!(TracerKind::choose(&compute, Target::attachment(LINEAR_FORMAT)), TracerKind::Fragment);
        assert_eq!(TracerKind::choose(&adaptive, Target::attachment(LINEAR_FORMAT)), TracerKind::Adaptive);
        let fragment = Options { pass: TracePass::Fragment, ..Options::default() };
        assert_eq!(TracerKind::choose(&fragment, Target::storage(SCALED_FORMAT)), TracerKind::Fragment);
    }
}
