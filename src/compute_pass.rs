//! `PASS = "compute"`: the frame traced by the shader's compute entry point
//! into a storage texture, then copied onto the target by one full-screen
//! triangle (`shaders/copy.wgsl`).
//!
//! Both passes run the same tracing functions and give the same 8-bit
//! pixels; this one exists because some GPUs run fragment shaders far slower
//! than compute shaders. The fragment pass stays the default.

use std::cell::RefCell;

use crate::compute::{ComputeTracer, COMPUTE_FORMAT};
use crate::config::Options;
use crate::renderer::{draw_full_screen, full_screen_pipeline, FrameInputs};
use crate::shader::{self, WgslSource};

/// The compute tracer, its storage texture and the copy onto the target.
pub struct ComputePass {
    device: wgpu::Device,
    tracer: RefCell<ComputeTracer>,
    copy_layout: wgpu::BindGroupLayout,
    copy_pipeline: wgpu::RenderPipeline,
    /// Follows the size of the frames asked for.
    traced: RefCell<TracedTexture>,
}

/// The storage texture `cs_main` writes, and the copy pass's view of it.
struct TracedTexture {
    size: (u32, u32),
    /// Holds the texture alive, as the tracer's bind group does too.
    copy_bind_group: wgpu::BindGroup,
}

impl ComputePass {
    /// `source` must have passed [`WgslSource::check`].
    pub fn new(
        device: &wgpu::Device,
        target_format: wgpu::TextureFormat,
        options: &Options,
        source: &WgslSource,
    ) -> Self {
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
        let (traced, view) = create_traced_texture(device, &copy_layout, (1, 1));
        let tracer = ComputeTracer::new(device, options, &view, source);
        Self {
            device: device.clone(),
            tracer: RefCell::new(tracer),
            copy_layout,
            copy_pipeline,
            traced: RefCell::new(traced),
        }
    }

    /// Records one frame into `encoder`, drawing over all of `target`, which
    /// must have `inputs.size`. `timestamp_writes` brackets the tracing pass.
    pub fn render(
        &self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        inputs: &FrameInputs,
        timestamp_writes: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let mut traced = self.traced.borrow_mut();
        if traced.size != inputs.size {
            let (resized, view) = create_traced_texture(&self.device, &self.copy_layout, inputs.size);
            self.tracer.borrow_mut().set_target(&self.device, &view);
            *traced = resized;
        }
        // Both timestamps bracket the tracing; the copy, one texel per pixel,
        // is left out. On lavapipe they read far too little here anyway
        // (0.06 ms for a 130 ms frame: the render pass after the compute pass
        // upsets them), which is why `spheres bench` times the tracer alone.
        let tracing_writes = timestamp_writes.map(|writes| wgpu::ComputePassTimestampWrites {
            query_set: writes.query_set,
            beginning_of_pass_write_index: writes.beginning_of_pass_write_index,
            end_of_pass_write_index: writes.end_of_pass_write_index,
        });
        self.tracer.borrow().render(queue, encoder, inputs, tracing_writes);
        draw_full_screen(encoder, target, &self.copy_pipeline, &traced.copy_bind_group, None);
    }
}

fn create_traced_texture(
    device: &wgpu::Device,
    copy_layout: &wgpu::BindGroupLayout,
    (width, height): (u32, u32),
) -> (TracedTexture, wgpu::TextureView) {
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("traced frame"),
        size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: COMPUTE_FORMAT,
        usage: wgpu::TextureUsages::STORAGE_BINDING | wgpu::TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    });
    let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
    let copy_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("copy of the traced frame"),
        layout: copy_layout,
        entries: &[wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::TextureView(&view) }],
    });
    (TracedTexture { size: (width, height), copy_bind_group }, view)
}
