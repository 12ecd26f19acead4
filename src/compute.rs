//! The raytracer's compute entry point (`cs_main`): the same tracing
//! functions as the fragment pass, one invocation per pixel in 8×8 tiles,
//! writing into a storage texture.
//!
//! The fragment pass is what the product is defined by; this path exists so
//! that `spheres bench --entry compute` can measure whether a GPU runs the
//! same arithmetic faster from compute (it was seen to on some).

use crate::config::Options;
use crate::renderer::FrameInputs;
use crate::shader::{self, WgslSource};
use crate::uniforms::{uniform_layout_entry, FrameUniforms};

/// The storage format `cs_main` writes (WGSL `rgba8unorm`).
pub const COMPUTE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// The compiled compute tracer for one set of options and one target.
pub struct ComputeTracer {
    pipeline: wgpu::ComputePipeline,
    layout: wgpu::BindGroupLayout,
    uniform_buffer: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
}

impl ComputeTracer {
    /// `target` must be an [`COMPUTE_FORMAT`] view of a texture with
    /// `STORAGE_BINDING` usage.
    /// `source` must have passed [`WgslSource::check`].
    pub fn new(device: &wgpu::Device, options: &Options, target: &wgpu::TextureView, source: &WgslSource) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(&source.path),
            source: wgpu::ShaderSource::Wgsl(source.code.as_str().into()),
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("compute tracer layout"),
            entries: &[
                uniform_layout_entry(wgpu::ShaderStages::COMPUTE, std::mem::size_of::<FrameUniforms>()),
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::COMPUTE,
                    ty: wgpu::BindingType::StorageTexture {
                        access: wgpu::StorageTextureAccess::WriteOnly,
                        format: COMPUTE_FORMAT,
                        view_dimension: wgpu::TextureViewDimension::D2,
                    },
                    count: None,
                },
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("compute tracer pipeline layout"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let constants = options.pipeline_constants();
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("compute tracer"),
            layout: Some(&pipeline_layout),
            module: &module,
            entry_point: Some(shader::COMPUTE_ENTRY),
            compilation_options: wgpu::PipelineCompilationOptions { constants: &constants, ..Default::default() },
            cache: None,
        });
        let uniform_buffer = FrameUniforms::create_buffer(device, "compute frame uniforms");
        let bind_group = bind_target(device, &layout, &uniform_buffer, target);
        Self { pipeline, layout, uniform_buffer, bind_group }
    }

    /// Writes later frames into `target` (same requirements as in [`ComputeTracer::new`]).
    pub fn set_target(&mut self, device: &wgpu::Device, target: &wgpu::TextureView) {
        self.bind_group = bind_target(device, &self.layout, &self.uniform_buffer, target);
    }

    /// Records one frame; like [`crate::renderer::Renderer::render`], submit
    /// `encoder` before the next call.
    pub fn render(
        &self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        inputs: &FrameInputs,
        timestamp_writes: Option<wgpu::ComputePassTimestampWrites<'_>>,
    ) {
        queue.write_buffer(&self.uniform_buffer, 0, bytemuck::bytes_of(&inputs.uniforms()));
        let mut pass = encoder
            .begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some("compute tracer pass"), timestamp_writes });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.bind_group, &[]);
        let side = shader::COMPUTE_WORKGROUP_SIDE;
        pass.dispatch_workgroups(inputs.size.0.div_ceil(side), inputs.size.1.div_ceil(side), 1);
    }
}

fn bind_target(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    uniform_buffer: &wgpu::Buffer,
    target: &wgpu::TextureView,
) -> wgpu::BindGroup {
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("compute tracer"),
        layout,
        entries: &[
            wgpu::BindGroupEntry { binding: 0, resource: uniform_buffer.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::TextureView(target) },
        ],
    })
}
