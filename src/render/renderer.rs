//! The renderer: the scene's frames into any texture view of one format,
//! through the tracer that the drawn options' render plan builds.
//!
//! The window, the offscreen path and the tests are thin callers of
//! [`Renderer`]. A change of options costs what it changes: the continuous
//! options go into the next frame's uniforms and `RENDER_SCALE` into its
//! size (nothing is built), the window's own keys do not reach the
//! renderer at all, and a change of the plan (a discrete option, the pass)
//! switches to a tracer built for it, kept from earlier when the plan was
//! in force before, else built now, which the log says with
//! `RUST_LOG=spheres=info`.

use std::time::Instant;

use super::interface::formats::Target;
use super::interface::frame::LiveUniforms;
use super::passes::pass_tracer::PassTracer;
use super::passes::tracer::{Recording, Tracer};
use super::plan::drawn::Drawn;
use super::plan::render_plan::RenderPlan;
use super::shader::source::{ShaderError, WgslSource};

/// How many tracers of earlier plans are kept besides the current one, so
/// that switching back (antialiasing off and on, DEPTH down and up) costs
/// no build. Each keeps its textures at the size it last drew.
const KEPT_TRACERS: usize = 3;

/// The compiled raytracer for one target, one set of options and one
/// shader.
pub struct Renderer {
    device: wgpu::Device,
    target: Target,
    drawn: Drawn,
    source: WgslSource,
    plan: RenderPlan,
    tracer: PassTracer,
    /// The continuous options in force, which every tracer taken into use
    /// is given (they may have come by `set_live` after `drawn`).
    live: LiveUniforms,
    /// Tracers of earlier plans for the same shader, the most recent last.
    kept: Vec<(RenderPlan, PassTracer)>,
    /// How many tracers were built so far, the first included.
    builds: usize,
}

impl Renderer {
    /// Builds the tracer of `drawn`'s plan onto `target`, whose format must
    /// not be sRGB (the original writes linear values straight into 8
    /// bits); a storage-capable target of a format the compute entry points
    /// write is written by them without a copy. `source` has passed its
    /// check (see [`WgslSource`]); wgpu's own refusals reach the device's
    /// error handler.
    pub fn new(device: &wgpu::Device, target: Target, drawn: &Drawn, source: &WgslSource) -> Self {
        debug_assert!(!target.format.is_srgb(), "an sRGB target would encode the colours a second time");
        let plan = RenderPlan::new(device, target, drawn);
        let why = format!("the first frame ({})", plan.reasons(drawn).join("; "));
        let tracer = build_logged(device, &plan, drawn, source, &why);
        Self {
            device: device.clone(),
            target,
            drawn: *drawn,
            source: source.clone(),
            plan,
            tracer,
            live: LiveUniforms::of(drawn.options()),
            kept: Vec::new(),
            builds: 1,
        }
    }

    /// How many tracers this renderer has built, the first one included: a
    /// change of only the live options, or back to a kept plan, adds none.
    pub fn builds(&self) -> usize {
        self.builds
    }

    /// The options in force.
    pub fn drawn(&self) -> &Drawn {
        &self.drawn
    }

    /// The plan in force.
    pub fn plan(&self) -> &RenderPlan {
        &self.plan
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
        let mut tracer = build_logged(&self.device, &self.plan, &self.drawn, source, &why);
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

    /// Takes `drawn` for the frames that follow: their continuous options
    /// and scale at once, and the tracer of their plan where that changed,
    /// kept from earlier or built now.
    pub fn set_options(&mut self, drawn: &Drawn) {
        let plan = RenderPlan::new(&self.device, self.target, drawn);
        if plan != self.plan {
            let why = plan.changes_from(&self.plan);
            let tracer = match self.kept.iter().position(|(kept, _)| *kept == plan) {
                Some(index) => {
                    log::info!("reused tracer {} kept from earlier ({why})", plan.describe());
                    self.kept.remove(index).1
                }
                None => {
                    self.builds += 1;
                    build_logged(&self.device, &plan, drawn, &self.source, &why)
                }
            };
            let earlier = std::mem::replace(&mut self.plan, plan);
            self.kept.push((earlier, std::mem::replace(&mut self.tracer, tracer)));
            if self.kept.len() > KEPT_TRACERS {
                self.kept.remove(0);
            }
        }
        self.live = LiveUniforms::of(drawn.options());
        self.tracer.set_live(&self.live);
        self.tracer.set_scale(drawn.options().render_scale);
        self.drawn = *drawn;
    }
}

/// Builds `plan`'s tracer and logs one line that says what, why and how
/// long it took.
fn build_logged(device: &wgpu::Device, plan: &RenderPlan, drawn: &Drawn, source: &WgslSource, why: &str) -> PassTracer {
    let started = Instant::now();
    let tracer = plan.build(device, source, drawn);
    let ms = started.elapsed().as_secs_f64() * 1000.0;
    log::info!("built tracer {} onto {:?} for {why} in {ms:.0} ms", plan.describe(), plan.target.format);
    tracer
}

impl Tracer for Renderer {
    fn set_live(&mut self, live: &LiveUniforms) {
        self.live = *live;
        self.tracer.set_live(live);
    }

    /// The plan's tracer: into `target`, or at a `RENDER_SCALE` other than
    /// 1 into a texture of the scaled size that its last pass filters onto
    /// `target` (the timestamps bracket every pass).
    fn encode(&mut self, frame: Recording<'_, '_>) {
        self.tracer.encode(frame);
    }
}
