//! The product's pass: the raytracer's `fs_main` over one full-screen
//! triangle, its frame constants computed once per vertex by `vs_main`.

use super::full_screen::{draw_full_screen, full_screen_pipeline};
use super::shader::{self, WgslSource};
use super::tracer::{PassTimestamps, Tracer};
use super::uniforms::UniformBinding;
use super::{FrameInputs, FrameUniforms, LiveUniforms};
use crate::config::Options;

/// The compiled fragment pass for one target format and one set of options.
pub struct FragmentTracer {
    pipeline: wgpu::RenderPipeline,
    uniforms: UniformBinding,
    live: LiveUniforms,
}

impl FragmentTracer {
    /// Builds the pipeline for `target_format`. The format must not be an
    /// sRGB one: the original writes linear values straight into 8 bits.
    pub fn new(
        device: &wgpu::Device,
        target_format: wgpu::TextureFormat,
        options: &Options,
        source: &WgslSource,
    ) -> Self {
        debug_assert!(!target_format.is_srgb(), "an sRGB target would encode the colours a second time");
        let module = source.create_module(device);
        let uniforms = UniformBinding::new(
            device,
            "frame uniforms",
            // The vertex stage computes the frame's camera and sphere heights.
            wgpu::ShaderStages::VERTEX_FRAGMENT,
            std::mem::size_of::<FrameUniforms>(),
        );
        let layout = uniforms.pipeline_layout(device, "raytracer pipeline layout");
        let pipeline = full_screen_pipeline(
            device,
            &layout,
            (&module, shader::VERTEX_ENTRY),
            (&module, shader::FRAGMENT_ENTRY),
            &shader::pipeline_constants(options, device),
            target_format,
        );
        Self { pipeline, uniforms, live: LiveUniforms::of(options) }
    }
}

impl Tracer for FragmentTracer {
    fn set_live(&mut self, live: &LiveUniforms) {
        self.live = *live;
    }

    fn encode(
        &mut self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        inputs: &FrameInputs,
        timestamps: Option<PassTimestamps<'_>>,
    ) {
        queue.write_buffer(&self.uniforms.buffer, 0, bytemuck::bytes_of(&inputs.uniforms(&self.live)));
        let writes = timestamps.map(PassTimestamps::render_pass);
        draw_full_screen(encoder, target, &self.pipeline, &self.uniforms.bind_group, writes);
    }
}
