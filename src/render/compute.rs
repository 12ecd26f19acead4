//! The raytracer's compute entry point (`cs_main`): the same tracing
//! functions as the fragment pass, one invocation per pixel in tiles of
//! the shader's `@workgroup_size` (8×8 in the built-in one), writing into a
//! storage texture.
//!
//! As a [`Tracer`] it draws into any [`COMPUTE_FORMAT`] view of a texture
//! with `STORAGE_BINDING` usage (the benchmark's target); the window and the
//! PNGs get it through [`super::compute_copy`], which copies its frame onto
//! targets that cannot be storage textures.

use super::shader::{self, WgslSource};
use super::texture::storage_texture_layout_entry;
use super::tracer::{PassTimestamps, Tracer};
use super::uniforms::{create_uniform_buffer, uniform_layout_entry};
use super::{FrameInputs, FrameUniforms, LiveUniforms};
use crate::config::Options;

pub use super::interface::COMPUTE_FORMAT;
use super::interface::{compute_storage_name, COMPUTE_TARGET, FRAME_UNIFORMS};

/// `source`'s module with `compute_target` declared as a storage texture of
/// `format` (one [`compute_storage_name`] names) instead of
/// [`COMPUTE_FORMAT`].
pub(super) fn module_writing(
    device: &wgpu::Device,
    source: &WgslSource,
    format: wgpu::TextureFormat,
) -> wgpu::ShaderModule {
    let declared = |name: &str| format!("texture_storage_2d<{name}, write>");
    let default = compute_storage_name(COMPUTE_FORMAT).expect("the compute format has a name");
    match compute_storage_name(format) {
        Some(name) if name != default => source.create_module_replacing(device, &declared(default), &declared(name)),
        _ => source.create_module(device),
    }
}

/// The compiled compute tracer for one set of options.
pub struct ComputeTracer {
    device: wgpu::Device,
    pipeline: wgpu::ComputePipeline,
    layout: wgpu::BindGroupLayout,
    uniform_buffer: wgpu::Buffer,
    live: LiveUniforms,
    /// The shader's workgroup, x and y.
    workgroup: (u32, u32),
    /// The bind group of the last target drawn into: targets change only
    /// when a window resizes, so it is made again only then.
    bound: Option<(wgpu::TextureView, wgpu::BindGroup)>,
}

impl ComputeTracer {
    /// Writes [`COMPUTE_FORMAT`] targets.
    pub fn new(device: &wgpu::Device, options: &Options, source: &WgslSource) -> Self {
        Self::writing(device, options, source, COMPUTE_FORMAT)
    }

    /// Writes storage textures of `format`: [`COMPUTE_FORMAT`] or
    /// [`super::interface::SCALED_FORMAT`].
    pub fn writing(device: &wgpu::Device, options: &Options, source: &WgslSource, format: wgpu::TextureFormat) -> Self {
        let module = module_writing(device, source, format);
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("compute tracer layout"),
            entries: &[
                uniform_layout_entry(wgpu::ShaderStages::COMPUTE, std::mem::size_of::<FrameUniforms>()),
                storage_texture_layout_entry(
                    COMPUTE_TARGET.slot,
                    wgpu::ShaderStages::COMPUTE,
                    wgpu::StorageTextureAccess::WriteOnly,
                    format,
                ),
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("compute tracer pipeline layout"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let constants = shader::pipeline_constants(options, device);
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("compute tracer"),
            layout: Some(&pipeline_layout),
            module: &module,
            entry_point: Some(shader::COMPUTE_ENTRY),
            compilation_options: wgpu::PipelineCompilationOptions { constants: &constants, ..Default::default() },
            cache: None,
        });
        let uniform_buffer =
            create_uniform_buffer(device, "compute frame uniforms", std::mem::size_of::<FrameUniforms>());
        let live = LiveUniforms::of(options);
        let workgroup = source.compute_workgroup_size();
        Self { device: device.clone(), pipeline, layout, uniform_buffer, live, workgroup, bound: None }
    }

    fn bind_group_for(&mut self, target: &wgpu::TextureView) -> wgpu::BindGroup {
        if let Some((view, bind_group)) = self.bound.as_ref() {
            if view == target {
                return bind_group.clone();
            }
        }
        let bind_group = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("compute tracer"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: FRAME_UNIFORMS.slot,
                    resource: self.uniform_buffer.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: COMPUTE_TARGET.slot,
                    resource: wgpu::BindingResource::TextureView(target),
                },
            ],
        });
        self.bound = Some((target.clone(), bind_group.clone()));
        bind_group
    }
}

impl Tracer for ComputeTracer {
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
        queue.write_buffer(&self.uniform_buffer, 0, bytemuck::bytes_of(&inputs.uniforms(&self.live)));
        let bind_group = self.bind_group_for(target);
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("compute tracer pass"),
            timestamp_writes: timestamps.map(PassTimestamps::compute_pass),
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &bind_group, &[]);
        let (width, height) = self.workgroup;
        pass.dispatch_workgroups(inputs.size.0.div_ceil(width), inputs.size.1.div_ceil(height), 1);
    }
}
