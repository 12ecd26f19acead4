//! The renderer: the scene's frames into any texture view of one format,
//! through the tracer that the options' render plan names.
//!
//! The window, the offscreen path and the tests are thin callers of
//! [`Renderer`]. A change of options costs what it changes: the continuous
//! options go into the next frame's uniforms (nothing is built), the
//! window's own keys do not reach the renderer's pipelines at all, and a
//! change of the plan (a discrete option, the pass) switches to a tracer
//! built for it, kept from earlier when the plan was in force before, else
//! built now (0.1 to 0.7 s on lavapipe), which the log says with
//! `RUST_LOG=spheres=info`.

use std::time::Instant;

use super::interface::SCALED_FORMAT;
use super::plan::{RenderPlan, Target};
use super::scale::{traced_size, Scaler};
use super::shader::{ShaderError, WgslSource};
use super::tracer::{PassTimestamps, Tracer};
use super::{FrameInputs, LiveUniforms};
use crate::config::Options;

/// How many tracers of earlier plans are kept besides the current one, so
/// that switching back (antialiasing off and on, DEPTH down and up) costs
/// no build. Each keeps its textures at the size it last drew.
const KEPT_TRACERS: usize = 3;

/// The compiled raytracer for one target format, one set of options and
/// one shader.
pub struct Renderer {
    device: wgpu::Device,
    target: Target,
    options: Options,
    source: WgslSource,
    plan: RenderPlan,
    tracer: Box<dyn Tracer>,
    /// The continuous options in force, which every tracer taken into use
    /// is given (they may have come by `set_live` after `options`).
    live: LiveUniforms,
    /// Tracers of earlier plans for the same shader, the most recent last.
    kept: Vec<(RenderPlan, Box<dyn Tracer>)>,
    /// How many tracers were built so far, the first included.
    builds: usize,
    /// The frame traced at `RENDER_SCALE`, when that is not 1.
    scaler: Scaler,
}

impl Renderer {
    /// Builds the tracer of `options`' plan for `target_format`, which
    /// must not be sRGB (the original writes linear values straight into 8
    /// bits). `PASS = "auto"` is resolved by the caller, who knows the
    /// adapter ([`super::resolve_pass`]); left unresolved it is the
    /// fragment pass. `source` has passed its check (see [`WgslSource`]);
    /// wgpu's own refusals reach the device's error handler.
    pub fn new(
        device: &wgpu::Device,
        target_format: wgpu::TextureFormat,
        options: &Options,
        source: &WgslSource,
    ) -> Self {
        Self::onto(device, Target::attachment(target_format), options, source)
    }

    /// Like [`Self::new`], onto `target`: a storage-capable target of the
    /// compute format is written by the compute pass without its copy.
    pub fn onto(device: &wgpu::Device, target: Target, options: &Options, source: &WgslSource) -> Self {
        let plan = RenderPlan::new(device, frame_target(target, options), options);
        let why = format!("the first frame ({})", plan.reasons(options).join("; "));
        let tracer = build_logged(device, &plan, options, source, &why);
        Self {
            device: device.clone(),
            target,
            options: *options,
            source: source.clone(),
            plan,
            tracer,
            live: LiveUniforms::of(options),
            kept: Vec::new(),
            builds: 1,
            scaler: Scaler::new(device, target.format),
        }
    }

    /// How many tracers this renderer has built, the first one included: a
    /// change of only the live options, or back to a kept plan, adds none.
    pub fn builds(&self) -> usize {
        self.builds
    }

    /// The options in force (the pass resolved).
    pub fn options(&self) -> &Options {
        &self.options
    }

    /// The shader in force.
    pub fn source(&self) -> &WgslSource {
        &self.source
    }

    /// Replaces the shader. Built inside an error scope, so a shader that
    /// wgpu refuses leaves the last good tracer in place. The tracers kept
    /// for other plans belong to the old shader and go.
    pub fn set_shader(&mut self, source: &WgslSource) -> Result<(), ShaderError> {
        let scope = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let why = format!("the shader {}", source.path());
        let mut tracer = build_logged(&self.device, &self.plan, &self.options, source, &why);
        tracer.set_live(&self.live);
        if let Some(error) = pollster::block_on(scope.pop()) {
            return Err(ShaderError::Refused { path: source.path().to_string(), message: error.to_string() });
        }
        self.tracer = tracer;
        self.source = source.clone();
        self.kept.clear();
        self.builds += 1;
        Ok(())
    }

    /// Takes `options` for the frames that follow: their continuous options
    /// at once, and the tracer of their plan where that changed, kept from
    /// earlier or built now.
    pub fn set_options(&mut self, options: &Options) {
        let plan = RenderPlan::new(&self.device, frame_target(self.target, options), options);
        if plan != self.plan {
            let why = plan.changes_from(&self.plan);
            let tracer = match self.kept.iter().position(|(kept, _)| *kept == plan) {
                Some(index) => {
                    log::info!("reused tracer {} kept from earlier ({why})", plan.describe());
                    self.kept.remove(index).1
                }
                None => {
                    self.builds += 1;
                    build_logged(&self.device, &plan, options, &self.source, &why)
                }
            };
            let earlier = std::mem::replace(&mut self.plan, plan);
            self.kept.push((earlier, std::mem::replace(&mut self.tracer, tracer)));
            if self.kept.len() > KEPT_TRACERS {
                self.kept.remove(0);
            }
        }
        self.live = LiveUniforms::of(options);
        self.tracer.set_live(&self.live);
        self.options = *options;
    }
}

/// What the tracer draws onto for `options`: the renderer's target, or at
/// a `RENDER_SCALE` other than 1 the scaled frame ([`SCALED_FORMAT`]).
fn frame_target(target: Target, options: &Options) -> Target {
    if traces_scaled(options) {
        Target::storage(SCALED_FORMAT)
    } else {
        target
    }
}

/// Whether `options` trace a frame of their own at a `RENDER_SCALE` other
/// than 1, filtered onto the target.
fn traces_scaled(options: &Options) -> bool {
    options.render_scale != 1.0
}

/// Builds `plan`'s tracer and logs one line that says what, why and how
/// long it took.
fn build_logged(
    device: &wgpu::Device,
    plan: &RenderPlan,
    options: &Options,
    source: &WgslSource,
    why: &str,
) -> Box<dyn Tracer> {
    let started = Instant::now();
    let tracer = plan.build(device, options, source);
    let ms = started.elapsed().as_secs_f64() * 1000.0;
    log::info!("built tracer {} onto {:?} for {why} in {ms:.0} ms", plan.describe(), plan.target.format);
    tracer
}

impl Tracer for Renderer {
    fn set_live(&mut self, live: &LiveUniforms) {
        self.live = *live;
        self.tracer.set_live(live);
    }

    /// Whichever tracer the plan chose, into `target` or, at a
    /// `RENDER_SCALE` other than 1, into a texture of the scaled size that
    /// is then filtered onto `target` (the timestamps bracket the tracer).
    fn encode(
        &mut self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        inputs: &FrameInputs,
        timestamps: Option<PassTimestamps<'_>>,
    ) {
        // The scale decides, not the rounded size: a scale a hair from 1 can
        // round to the target's size, and its tracer still draws 32-bit
        // floats; nor the plan's target, which a caller's own 32-bit float
        // storage target would equal.
        if !traces_scaled(&self.options) {
            self.tracer.encode(queue, encoder, target, inputs, timestamps);
        } else {
            let traced = traced_size(inputs.size, self.options.render_scale);
            let scaled = inputs.traced_at(traced);
            self.tracer.encode(queue, encoder, self.scaler.target(traced), &scaled, timestamps);
            self.scaler.draw(queue, encoder, target, inputs.size);
        }
    }
}
