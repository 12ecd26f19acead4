//! The renderer: draws one frame of the raytracer into any texture view.
//!
//! The window and the offscreen path are thin callers of [`Renderer`]. The
//! options reach the shader as pipeline constants, so changing one rebuilds
//! the pipeline (milliseconds) while each frame only uploads 48 bytes of
//! uniforms and draws one triangle.

use crate::compute_pass::ComputePass;
use crate::config::{Options, TracePass};
use crate::shader::{self, WgslSource};
use crate::uniforms::{FrameUniforms, UniformBinding};

/// What changes from frame to frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameInputs {
    /// Shadertoy's `iTime`, in seconds.
    pub time: f64,
    /// Width and height of the target in pixels.
    pub size: (u32, u32),
    /// Shadertoy's `iMouse` in pixels, origin bottom-left.
    pub mouse: [f32; 4],
    /// Offset in pixels of every sample; (0, 0) except when accumulating.
    pub jitter: [f32; 2],
}

/// Every frame repeats after this many seconds of `iTime`, exactly.
///
/// Time enters the shader only through sin and cos: the orbit, sway and field
/// of view through sin/cos(iTime − iMouse.x / 100) (period 2π), the camera's
/// bob through cos(iTime) (2π), and the bounces through |sin(k · iTime)| for
/// k = 3, 1, 2 and 1.5, whose periods π/3, π, π/2 and 2π/3 all divide 2π.
pub const ANIMATION_PERIOD: f64 = std::f64::consts::TAU;

impl FrameInputs {
    /// The time handed to the shader: `time` reduced into [0, 2π) in f64.
    /// The frame is the same (see [`ANIMATION_PERIOD`]), but an f32 of at
    /// most 2π keeps 7 significant digits after the point where an f32 of
    /// 10⁷ seconds keeps none, and the shader's sin and cos are exact only
    /// for small arguments. So a demo left running for months, or
    /// `--time 10000001`, renders as precisely as second 1.
    pub fn shader_time(&self) -> f32 {
        self.time.rem_euclid(ANIMATION_PERIOD) as f32
    }

    /// The uniform block the shader reads for these inputs.
    pub fn uniforms(&self) -> FrameUniforms {
        FrameUniforms {
            resolution: [self.size.0 as f32, self.size.1 as f32],
            time: self.shader_time(),
            padding: 0.0,
            mouse: self.mouse,
            jitter: self.jitter,
            padding_end: [0.0; 2],
        }
    }
}

/// The compiled raytracer for one target format and one set of options.
pub struct Renderer {
    shader_module: wgpu::ShaderModule,
    pipeline_layout: wgpu::PipelineLayout,
    pipeline: wgpu::RenderPipeline,
    uniform_buffer: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    target_format: wgpu::TextureFormat,
    options: Options,
    /// The shader, for rebuilding `compute` when the options change.
    source: WgslSource,
    /// Present when `options.pass` is [`TracePass::Compute`]: it then draws
    /// the frames instead of `pipeline`.
    compute: Option<ComputePass>,
}

impl Renderer {
    /// Builds the pipeline for `target_format`. The format must not be an
    /// sRGB one: the original writes linear values straight into 8 bits.
    pub fn new(device: &wgpu::Device, target_format: wgpu::TextureFormat, options: &Options) -> Self {
        Self::with_source(device, target_format, options, &WgslSource::embedded())
    }

    /// Like [`Renderer::new`] with another WGSL source, which must have passed
    /// [`WgslSource::check`].
    pub fn with_source(
        device: &wgpu::Device,
        target_format: wgpu::TextureFormat,
        options: &Options,
        source: &WgslSource,
    ) -> Self {
        debug_assert!(!target_format.is_srgb(), "an sRGB target would encode the colours a second time");
        let shader_module = create_module(device, source);
        let uniforms = UniformBinding::new(
            device,
            "frame uniforms",
            // The vertex stage computes the frame's camera and sphere heights.
            wgpu::ShaderStages::VERTEX_FRAGMENT,
            std::mem::size_of::<FrameUniforms>(),
        );
        let pipeline_layout = uniforms.pipeline_layout(device, "raytracer pipeline layout");
        let pipeline = create_pipeline(device, &shader_module, &pipeline_layout, target_format, options);
        let compute = create_compute_pass(device, target_format, options, source);
        Self {
            shader_module,
            pipeline_layout,
            pipeline,
            uniform_buffer: uniforms.buffer,
            bind_group: uniforms.bind_group,
            target_format,
            options: *options,
            source: source.clone(),
            compute,
        }
    }

    /// The options the current pipeline was built with.
    pub fn options(&self) -> &Options {
        &self.options
    }

    /// Replaces the shader. Checked with naga first and built inside an error
    /// scope, so a shader that fails leaves the last good pipeline in place
    /// and returns the diagnostic.
    pub fn set_shader(&mut self, device: &wgpu::Device, source: &WgslSource) -> Result<(), String> {
        source.check()?;
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let module = create_module(device, source);
        let pipeline = create_pipeline(device, &module, &self.pipeline_layout, self.target_format, &self.options);
        let compute = create_compute_pass(device, self.target_format, &self.options, source);
        if let Some(error) = pollster::block_on(scope.pop()) {
            return Err(format!("{}: wgpu refused the shader: {error}", source.path));
        }
        self.shader_module = module;
        self.pipeline = pipeline;
        self.source = source.clone();
        self.compute = compute;
        Ok(())
    }

    /// Rebuilds the pipelines when the options changed.
    pub fn set_options(&mut self, device: &wgpu::Device, options: &Options) {
        if *options != self.options {
            self.pipeline =
                create_pipeline(device, &self.shader_module, &self.pipeline_layout, self.target_format, options);
            self.compute = create_compute_pass(device, self.target_format, options, &self.source);
            self.options = *options;
        }
    }

    /// Records one frame into `encoder`, drawing over all of `target`.
    /// The uniforms are written through `queue`, so submit `encoder` before
    /// the next call.
    pub fn render(
        &self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        inputs: &FrameInputs,
        timestamp_writes: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        if let Some(compute) = &self.compute {
            compute.render(queue, encoder, target, inputs, timestamp_writes);
            return;
        }
        queue.write_buffer(&self.uniform_buffer, 0, bytemuck::bytes_of(&inputs.uniforms()));
        draw_full_screen(encoder, target, &self.pipeline, &self.bind_group, timestamp_writes);
    }
}

fn create_compute_pass(
    device: &wgpu::Device,
    target_format: wgpu::TextureFormat,
    options: &Options,
    source: &WgslSource,
) -> Option<ComputePass> {
    (options.pass == TracePass::Compute).then(|| ComputePass::new(device, target_format, options, source))
}

/// One render pass that draws the full-screen triangle of `pipeline` over
/// all of `target`.
pub(crate) fn draw_full_screen(
    encoder: &mut wgpu::CommandEncoder,
    target: &wgpu::TextureView,
    pipeline: &wgpu::RenderPipeline,
    bind_group: &wgpu::BindGroup,
    timestamp_writes: Option<wgpu::RenderPassTimestampWrites<'_>>,
) {
    let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("full-screen pass"),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view: target,
            depth_slice: None,
            resolve_target: None,
            // Every pixel is written, so the old contents need not be loaded.
            ops: wgpu::Operations { load: wgpu::LoadOp::Clear(wgpu::Color::BLACK), store: wgpu::StoreOp::Store },
        })],
        depth_stencil_attachment: None,
        timestamp_writes,
        occlusion_query_set: None,
        multiview_mask: None,
    });
    pass.set_pipeline(pipeline);
    pass.set_bind_group(0, bind_group, &[]);
    pass.draw(0..3, 0..1);
}

fn create_module(device: &wgpu::Device, source: &WgslSource) -> wgpu::ShaderModule {
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(&source.path),
        source: wgpu::ShaderSource::Wgsl(source.code.as_str().into()),
    })
}

fn create_pipeline(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    layout: &wgpu::PipelineLayout,
    target_format: wgpu::TextureFormat,
    options: &Options,
) -> wgpu::RenderPipeline {
    let constants = options.pipeline_constants();
    full_screen_pipeline(
        device,
        layout,
        (module, shader::VERTEX_ENTRY),
        (module, shader::FRAGMENT_ENTRY),
        &constants,
        target_format,
    )
}

/// A pipeline that draws one full-screen triangle (no vertex buffers, no
/// blending) with the pipeline constants `constants` in both stages.
pub(crate) fn full_screen_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    (vertex_module, vertex_entry): (&wgpu::ShaderModule, &str),
    (fragment_module, fragment_entry): (&wgpu::ShaderModule, &str),
    constants: &[(&str, f64)],
    target_format: wgpu::TextureFormat,
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(fragment_entry),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module: vertex_module,
            entry_point: Some(vertex_entry),
            compilation_options: wgpu::PipelineCompilationOptions { constants, ..Default::default() },
            buffers: &[],
        },
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil: None,
        multisample: wgpu::MultisampleState::default(),
        fragment: Some(wgpu::FragmentState {
            module: fragment_module,
            entry_point: Some(fragment_entry),
            compilation_options: wgpu::PipelineCompilationOptions { constants, ..Default::default() },
            targets: &[Some(wgpu::ColorTargetState {
                format: target_format,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}
