//! `PASS = "compute"`: the frame traced by a compute tracer (the grid's
//! `cs_main` or adaptive antialiasing's three dispatches) into a storage
//! texture of its own, then copied onto the target by one
//! full-screen triangle (`shaders/copy.wgsl`; the window's surface is BGRA
//! and no storage texture, so a texture copy cannot do it).
//!
//! Both passes run the same tracing functions and give the same 8-bit
//! pixels; this one exists because some GPUs run fragment shaders far slower
//! than compute shaders.

use std::cell::RefCell;

use super::compute::COMPUTE_FORMAT;
use super::full_screen::{draw_full_screen, full_screen_pipeline};
use super::shader;
use super::texture::create_frame_view;
use super::tracer::{PassTimestamps, Tracer};
use super::FrameInputs;

/// A compute tracer, its storage texture and the copy onto the target.
pub struct ComputeCopyTracer {
    device: wgpu::Device,
    /// Draws into [`COMPUTE_FORMAT`] storage textures.
    tracer: Box<dyn Tracer>,
    copy_layout: wgpu::BindGroupLayout,
    copy_pipeline: wgpu::RenderPipeline,
    /// Follows the size of the frames asked for.
    traced: RefCell<TracedTexture>,
}

/// The storage texture `cs_main` writes, and the copy pass's view of it.
struct TracedTexture {
    size: (u32, u32),
    view: wgpu::TextureView,
    copy_bind_group: wgpu::BindGroup,
}

impl ComputeCopyTracer {
    /// `tracer` draws into [`COMPUTE_FORMAT`] views of storage textures;
    /// the result lands on targets of `target_format`.
    pub fn new(device: &wgpu::Device, target_format: wgpu::TextureFormat, tracer: Box<dyn Tracer>) -> Self {
        let copy_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("copy of the traced frame"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: false },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                count: None,
            }],
        });
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("shaders/copy.wgsl"),
            source: wgpu::ShaderSource::Wgsl(shader::COPY_WGSL.into()),
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("copy of the traced frame"),
            bind_group_layouts: &[Some(&copy_layout)],
            immediate_size: 0,
        });
        let copy_pipeline = full_screen_pipeline(
            device,
            &pipeline_layout,
            (&module, "vs_main"),
            (&module, "fs_main"),
            &[],
            target_format,
        );
        let traced = create_traced_texture(device, &copy_layout, (1, 1));
        Self { device: device.clone(), tracer, copy_layout, copy_pipeline, traced: RefCell::new(traced) }
    }
}

impl Tracer for ComputeCopyTracer {
    /// The timestamps bracket the tracing and the copy, as a frame of the
    /// window costs them.
    fn encode(
        &self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        inputs: &FrameInputs,
        timestamps: Option<PassTimestamps<'_>>,
    ) {
        let mut traced = self.traced.borrow_mut();
        if traced.size != inputs.size {
            *traced = create_traced_texture(&self.device, &self.copy_layout, inputs.size);
        }
        self.tracer.encode(queue, encoder, &traced.view, inputs, timestamps.map(PassTimestamps::first_half));
        let copy_timestamps = timestamps.map(|t| t.second_half().render_pass());
        draw_full_screen(encoder, target, &self.copy_pipeline, &traced.copy_bind_group, copy_timestamps);
    }
}

fn create_traced_texture(
    device: &wgpu::Device,
    copy_layout: &wgpu::BindGroupLayout,
    (width, height): (u32, u32),
) -> TracedTexture {
    let view = create_frame_view(
        device,
        "traced frame",
        (width, height),
        COMPUTE_FORMAT,
        wgpu::TextureUsages::STORAGE_BINDING | wgpu::TextureUsages::TEXTURE_BINDING,
    );
    let copy_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("copy of the traced frame"),
        layout: copy_layout,
        entries: &[wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::TextureView(&view) }],
    });
    TracedTexture { size: (width, height), view, copy_bind_group }
}
