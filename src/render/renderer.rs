//! The renderer: the scene's frames into any texture view of one format,
//! through the tracer that the options' `PASS` names.
//!
//! The window, the offscreen path and the tests are thin callers of
//! [`Renderer`]. The options reach the shader as pipeline constants, so
//! changing one rebuilds the tracer (milliseconds) while each frame only
//! uploads 48 bytes of uniforms and draws.

use super::adaptive::AdaptiveTracer;
use super::adaptive_compute::AdaptiveComputeTracer;
use super::compute::ComputeTracer;
use super::compute_copy::ComputeCopyTracer;
use super::fragment::FragmentTracer;
use super::shader::{ShaderError, WgslSource};
use super::tracer::{PassTimestamps, Tracer};
use super::FrameInputs;
use crate::config::{AntialiasingMode, Options, TracePass};

/// The compiled raytracer for one target format, one set of options and
/// one shader.
pub struct Renderer {
    device: wgpu::Device,
    target_format: wgpu::TextureFormat,
    options: Options,
    source: WgslSource,
    tracer: Box<dyn Tracer>,
}

impl Renderer {
    /// Builds the tracer `options.pass` names for `target_format`, which
    /// must not be sRGB (the original writes linear values straight into 8
    /// bits). `PASS = "auto"` is resolved by the caller, who knows the
    /// adapter (`measure::pass_choice`); left unresolved it is the fragment
    /// pass. A float target always gets the fragment pass: it exists to see
    /// the shader's values before rounding, and the compute pass stores them
    /// in 8 bits first. `source` has passed its check (see [`WgslSource`]);
    /// wgpu's own refusals reach the device's error handler.
    pub fn new(
        device: &wgpu::Device,
        target_format: wgpu::TextureFormat,
        options: &Options,
        source: &WgslSource,
    ) -> Self {
        let tracer = build_tracer(device, target_format, options, source);
        Self { device: device.clone(), target_format, options: *options, source: source.clone(), tracer }
    }

    /// The options the current tracer was built with.
    pub fn options(&self) -> &Options {
        &self.options
    }

    /// The shader in force.
    pub fn source(&self) -> &WgslSource {
        &self.source
    }

    /// Replaces the shader. Built inside an error scope, so a shader that
    /// wgpu refuses leaves the last good tracer in place.
    pub fn set_shader(&mut self, source: &WgslSource) -> Result<(), ShaderError> {
        let scope = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let tracer = build_tracer(&self.device, self.target_format, &self.options, source);
        if let Some(error) = pollster::block_on(scope.pop()) {
            return Err(ShaderError::Refused { path: source.path().to_string(), message: error.to_string() });
        }
        self.tracer = tracer;
        self.source = source.clone();
        Ok(())
    }

    /// Rebuilds the tracer when the options changed.
    pub fn set_options(&mut self, options: &Options) {
        if *options != self.options {
            self.tracer = build_tracer(&self.device, self.target_format, options, &self.source);
            self.options = *options;
        }
    }
}

/// Whether `options` ask for adaptive antialiasing: the seed's grid
/// (antialiasing on, no `SAMPLE_GRID`) in adaptive mode.
pub fn adapts(options: &Options) -> bool {
    options.antialiasing_enabled && options.sample_grid == 0 && options.antialiasing_mode == AntialiasingMode::Adaptive
}

fn build_tracer(
    device: &wgpu::Device,
    target_format: wgpu::TextureFormat,
    options: &Options,
    source: &WgslSource,
) -> Box<dyn Tracer> {
    // RGBA or BGRA in 8 bits: 4 bytes a pixel; the float targets have more.
    let finer_than_8_bits = target_format.block_copy_size(None).is_some_and(|bytes| bytes > 4);
    if options.pass != TracePass::Compute || finer_than_8_bits {
        return if adapts(options) {
            Box::new(AdaptiveTracer::new(device, target_format, options, source))
        } else {
            Box::new(FragmentTracer::new(device, target_format, options, source))
        };
    }
    let tracer: Box<dyn Tracer> = if adapts(options) {
        Box::new(AdaptiveComputeTracer::new(device, options, source))
    } else {
        Box::new(ComputeTracer::new(device, options, source))
    };
    Box::new(ComputeCopyTracer::new(device, target_format, tracer))
}

impl Tracer for Renderer {
    /// Whichever tracer the options chose.
    fn encode(
        &self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        inputs: &FrameInputs,
        timestamps: Option<PassTimestamps<'_>>,
    ) {
        self.tracer.encode(queue, encoder, target, inputs, timestamps);
    }
}
