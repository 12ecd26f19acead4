//! The render plan: what the drawn options and the adapter decide about the
//! GPU work, resolved once per option set, with the reason for each choice.
//!
//! The plan names the way of tracing (the fragment or compute form, the
//! seed's passes or adaptive antialiasing's, and how the fragment form of
//! adaptive antialiasing shares its full path), how the traced frame
//! reaches the target (written there, or traced into a texture of its own
//! and copied), and the shader's pipeline constants, computed here once.
//! It holds only what the pipelines depend on: two option sets with the
//! same plan draw through the same pipelines. [`RenderPlan::new`] is the
//! one place that decides the tracer, and [`RenderPlan::build`] the one
//! factory of tracers: the window, `render`, `record`, `bench` and the
//! tests all build through it.

use super::drawn::{Drawn, TracedPass};
use crate::config::{AntialiasingMode, Options};
use crate::render::forms::adaptive::FullPathSharing;
use crate::render::forms::copy::{COPY, COPY_COMPUTE};
use crate::render::forms::pass::Pass;
use crate::render::forms::tracing::Tracing;
use crate::render::interface::formats::{Target, FLOAT_FORMAT, FRAME_FORMAT};
use crate::render::interface::frame::LiveUniforms;
use crate::render::passes::pass_tracer::{PassTracer, TracerSpec};
use crate::render::shader::source::{WgslSource, CPU_ADAPTER};

/// How the traced frame reaches the target.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Route {
    /// The passes draw or write the target itself.
    Direct,
    /// They trace into a texture of this format of their own, which a copy
    /// pass puts onto the target: the compute form's frame where the
    /// target is no storage texture it can write, and any frame traced at
    /// a `RENDER_SCALE` other than 1 (filtered onto the target).
    Copied(wgpu::TextureFormat),
}

/// What the pipelines of a frame are built from.
#[derive(Debug, Clone, PartialEq)]
pub struct RenderPlan {
    pub tracing: Tracing,
    pub route: Route,
    /// The shader's pipeline constants: the options' own and
    /// [`CPU_ADAPTER`].
    pub constants: Vec<(&'static str, f64)>,
    /// What the renderer draws onto.
    pub target: Target,
}

/// The keys [`adapts`] reads: what decides between the grid and adaptive
/// antialiasing (the page gets the decision for each of their values).
pub const ADAPTS_BY: [&str; 3] = ["ANTIALIASING_ENABLED", "ANTIALIASING_MODE", "SAMPLE_GRID"];

/// Whether `options` ask for adaptive antialiasing: adaptive mode with
/// samples to adapt, the seed's nine (antialiasing on, no `SAMPLE_GRID`)
/// or a `SAMPLE_GRID` of 2 × 2 or more.
pub fn adapts(options: &Options) -> bool {
    let samples = options.sample_grid >= 2 || (options.sample_grid == 0 && options.antialiasing_enabled);
    options.antialiasing_mode == AntialiasingMode::Adaptive && samples
}

/// Whether `options` trace a frame of their own at a `RENDER_SCALE` other
/// than 1, filtered onto the target. The scale decides, not the rounded
/// size: a scale a hair from 1 can round to the target's size, and its
/// frame is still traced in 32-bit floats.
pub fn traces_scaled(options: &Options) -> bool {
    options.render_scale != 1.0
}

impl RenderPlan {
    /// The plan for `drawn` onto `target` on `device`.
    pub fn new(device: &wgpu::Device, target: Target, drawn: &Drawn) -> Self {
        let options = drawn.options();
        let (compute, route) = decide(drawn, target);
        let tracing = match (adapts(options), compute) {
            (true, true) => Tracing::AdaptiveCompute,
            (true, false) => Tracing::Adaptive(FullPathSharing::for_device(device)),
            (false, true) => Tracing::Compute,
            (false, false) => Tracing::Fragment,
        };
        Self { tracing, route, constants: pipeline_constants(options, device), target }
    }

    /// The passes of the plan: its way of tracing's, then the copy where
    /// the frame is copied: from compute where compute traces it and can
    /// write the target, else by a full-screen triangle.
    pub fn passes(&self) -> Vec<Pass> {
        let mut passes = self.tracing.passes();
        if let Route::Copied(_) = self.route {
            let by_compute = self.tracing.is_compute() && self.target.takes_compute_writes();
            passes.push(if by_compute { COPY_COMPUTE } else { COPY });
        }
        passes
    }

    /// Builds the plan's tracer from `source`, for `drawn` (the options it
    /// was made of, up to what it leaves out: their continuous options and
    /// scale go into its first frames).
    pub fn build(&self, device: &wgpu::Device, source: &WgslSource, drawn: &Drawn) -> PassTracer {
        let own_output = match self.route {
            Route::Direct => None,
            Route::Copied(format) => Some(format),
        };
        let passes = self.passes();
        let spec =
            TracerSpec { passes: &passes, constants: &self.constants, target_format: self.target.format, own_output };
        let options = drawn.options();
        PassTracer::new(device, source, &spec, LiveUniforms::of(options), options.render_scale)
    }

    /// Why `drawn` (the options it was made of) got this plan: a sentence
    /// for the tracing and, where it has one, one for its sharing and one
    /// for its route.
    pub fn reasons(&self, drawn: &Drawn) -> Vec<String> {
        let options = drawn.options();
        let samples = if !options.antialiasing_enabled && options.sample_grid == 0 {
            "one sample a pixel: ANTIALIASING_ENABLED = false".to_string()
        } else if options.sample_grid > 0 && adapts(options) {
            format!(
                "{0} × {0} samples where they can change the pixel: SAMPLE_GRID = {0}, ANTIALIASING_MODE = \"adaptive\"",
                options.sample_grid
            )
        } else if options.sample_grid > 0 {
            format!("{0} × {0} samples a pixel: SAMPLE_GRID = {0}", options.sample_grid)
        } else if adapts(options) {
            "the seed's nine samples where they can change the pixel: ANTIALIASING_MODE = \"adaptive\"".to_string()
        } else {
            "the seed's nine samples in every pixel: ANTIALIASING_MODE = \"grid\"".to_string()
        };
        let pass = match self.tracing {
            Tracing::Compute | Tracing::AdaptiveCompute => "through the compute entry points: PASS = \"compute\"",
            Tracing::Fragment | Tracing::Adaptive(_) if drawn.pass() == TracedPass::Compute => {
                "through the fragment pass: a float target keeps the values that compute would round to 8 bits"
            }
            Tracing::Fragment | Tracing::Adaptive(_) => "through the fragment pass",
        };
        let mut reasons = vec![format!("{samples}, {pass}")];
        match self.tracing {
            Tracing::Adaptive(FullPathSharing::Vector) => reasons
                .push("the full path shared by SIMD vector: a CPU adapter with subgroups of eight lanes".to_string()),
            Tracing::Adaptive(FullPathSharing::Quad) => {
                reasons.push("the full path shared by quad of pixels: the form every adapter runs".to_string())
            }
            Tracing::AdaptiveCompute => {
                reasons.push("the full path over a list of the pixels that need it, dispatched indirectly".to_string())
            }
            Tracing::Fragment | Tracing::Compute => {}
        }
        match self.route {
            Route::Copied(FLOAT_FORMAT) => reasons.push(format!(
                "traced at RENDER_SCALE = {} into 32-bit floats and filtered onto the target",
                options.render_scale
            )),
            Route::Copied(_) => reasons.push(
                "copied onto the target by a full-screen pass: it is no storage texture the compute pass can write"
                    .to_string(),
            ),
            Route::Direct if self.tracing.is_compute() => reasons
                .push("written straight into the target, a storage texture the compute pass can write".to_string()),
            Route::Direct => {}
        }
        reasons
    }

    /// The plan in words, for the log: the tracing, its sharing and route.
    pub fn describe(&self) -> String {
        let sharing = match self.tracing {
            Tracing::Adaptive(FullPathSharing::Vector) => ", full path shared by SIMD vector",
            Tracing::Adaptive(FullPathSharing::Quad) => ", full path shared by quad",
            _ => "",
        };
        let route = match self.route {
            Route::Copied(FLOAT_FORMAT) => ", traced at a render scale",
            Route::Copied(_) => ", copied onto the target",
            Route::Direct if self.tracing.is_compute() => ", written directly",
            Route::Direct => "",
        };
        format!("{}{sharing}{route}", self.tracing.name())
    }

    /// What differs from `earlier`, in words: the tracer and every pipeline
    /// constant that changed (`DEPTH 3 → 4`).
    pub fn changes_from(&self, earlier: &RenderPlan) -> String {
        let mut changes = Vec::new();
        if self.tracing != earlier.tracing || self.route != earlier.route {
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

/// Whether `drawn` is traced by the compute entry points onto `target`, and
/// how its frame reaches the target: what the plan decides without the
/// device.
fn decide(drawn: &Drawn, target: Target) -> (bool, Route) {
    let scaled = traces_scaled(drawn.options());
    // What the tracing passes write: the target, or the scaled frame.
    let written = if scaled { Target::storage(FLOAT_FORMAT) } else { target };
    // A 32-bit float target that compute could not write (the offscreen
    // one that keeps the shader's values) gets the fragment pass, which
    // draws them unrounded; compute would round them through 8 bits.
    let compute = drawn.pass() == TracedPass::Compute && (!written.holds_floats() || written.takes_compute_writes());
    let route = if scaled {
        Route::Copied(FLOAT_FORMAT)
    } else if compute && !target.takes_compute_writes() {
        Route::Copied(FRAME_FORMAT)
    } else {
        Route::Direct
    };
    (compute, route)
}

/// The pipeline constants of `options` on `device`: the options' own and
/// [`CPU_ADAPTER`].
pub fn pipeline_constants(options: &Options, device: &wgpu::Device) -> Vec<(&'static str, f64)> {
    let mut constants = options.pipeline_constants();
    let cpu = device.adapter_info().device_type == wgpu::DeviceType::Cpu;
    constants.push((CPU_ADAPTER, f64::from(u8::from(cpu))));
    constants
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::TracePass;

    fn route_of(options: Options, target: Target) -> (bool, Route) {
        decide(&Drawn::named(&options).expect("a named pass"), target)
    }

    /// Compute writes the targets it can write as they are (the 8-bit
    /// storage ones and the scaled frame's 32-bit floats); a 32-bit float
    /// target it cannot write keeps the fragment pass, which draws the
    /// shader's values into it unrounded.
    #[test]
    fn compute_takes_the_targets_it_writes_and_no_float_target_it_would_round() {
        let compute = Options { pass: TracePass::Compute, ..Options::default() };
        assert_eq!(route_of(compute, Target::storage(FRAME_FORMAT)), (true, Route::Direct));
        assert_eq!(route_of(compute, Target::attachment(FRAME_FORMAT)), (true, Route::Copied(FRAME_FORMAT)));
        assert_eq!(route_of(compute, Target::attachment(FLOAT_FORMAT)), (false, Route::Direct));
        let scaled = Options { render_scale: 1.5, ..compute };
        assert_eq!(route_of(scaled, Target::attachment(FLOAT_FORMAT)), (true, Route::Copied(FLOAT_FORMAT)));
        let fragment = Options { pass: TracePass::Fragment, ..Options::default() };
        assert_eq!(route_of(fragment, Target::storage(FRAME_FORMAT)), (false, Route::Direct));
    }

    /// No key besides [`ADAPTS_BY`] moves [`adapts`]: each other key at
    /// its extremes leaves an adaptive and a grid frame as they were.
    #[test]
    fn adapts_reads_only_its_keys() {
        use crate::config::{ConfigBuilder, ValueKind, OPTION_SPECS};
        let adaptive = Options { antialiasing_mode: AntialiasingMode::Adaptive, ..Options::default() };
        for base in [adaptive, Options::default()] {
            for spec in OPTION_SPECS.iter().filter(|spec| !ADAPTS_BY.contains(&spec.key)) {
                let values: Vec<toml::Value> = match spec.kind {
                    ValueKind::Boolean => vec![true.into(), false.into()],
                    ValueKind::Choice(choices) => choices.iter().map(|choice| (*choice).into()).collect(),
                    ValueKind::Integer { min, max } => vec![min.into(), max.into()],
                    ValueKind::Number { min, max } => vec![min.into(), max.into()],
                };
                for value in values {
                    let mut builder = ConfigBuilder::from_options(base);
                    builder.apply_panel_value(spec.key, value.clone()).unwrap();
                    // A pair of keys may refuse an extreme together (the
                    // field of view's oscillation); those say nothing here.
                    let Ok(options) = builder.finish() else { continue };
                    assert_eq!(adapts(&options), adapts(&base), "{} = {value}", spec.key);
                }
            }
        }
    }
}
