//! Copying a traced frame onto a target of another format or size, through
//! a full-screen pipeline over `shaders/copy.wgsl` for each relation of the
//! two sizes: pixel for pixel where they match (the compute pass's frame
//! onto the window or a PNG's target), filtered where they differ (the
//! window's `RENDER_SCALE`: supersampled above 1, stretched below).

use super::full_screen::{draw_full_screen, full_screen_pipeline};
use super::shader::COPY_WGSL;

/// The copy pipelines for targets of one format.
pub struct CopyPass {
    /// `fs_copy`, `fs_supersampled` and `fs_stretched`: one shader with
    /// all three costs a CPU adapter every branch (`shaders/copy.wgsl`).
    same_size: wgpu::RenderPipeline,
    supersampled: wgpu::RenderPipeline,
    stretched: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    /// The target's size, written before each draw.
    uniforms: wgpu::Buffer,
}

/// A traced frame to copy from: the bind group that reads it, and its size,
/// which chooses the pipeline.
pub struct CopySource {
    bind_group: wgpu::BindGroup,
    pub size: (u32, u32),
}

/// Bytes of `CopyUniforms` in the shader: the target's size and padding.
const UNIFORM_BYTES: u64 = 16;

impl CopyPass {
    /// Copies onto targets of `target_format` from float textures, read by
    /// loads (8-bit unorm ones: the compute pass's frame; 32-bit floats:
    /// the frame traced at another scale).
    pub fn new(device: &wgpu::Device, target_format: wgpu::TextureFormat) -> Self {
        let visibility = wgpu::ShaderStages::FRAGMENT;
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("copy of a traced frame"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: false },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: wgpu::BufferSize::new(UNIFORM_BYTES),
                    },
                    count: None,
                },
            ],
        });
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("shaders/copy.wgsl"),
            source: wgpu::ShaderSource::Wgsl(COPY_WGSL.into()),
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("copy of a traced frame"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = |entry: &str| {
            full_screen_pipeline(device, &pipeline_layout, (&module, "vs_main"), (&module, entry), &[], target_format)
        };
        let (same_size, supersampled, stretched) =
            (pipeline("fs_copy"), pipeline("fs_supersampled"), pipeline("fs_stretched"));
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("copy of a traced frame"),
            size: UNIFORM_BYTES,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Self { same_size, supersampled, stretched, layout, uniforms }
    }

    /// The source that copies from `traced`, a view of a texture of `size`
    /// with `TEXTURE_BINDING` usage.
    pub fn bind(&self, device: &wgpu::Device, traced: &wgpu::TextureView, size: (u32, u32)) -> CopySource {
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("copy of a traced frame"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::TextureView(traced) },
                wgpu::BindGroupEntry { binding: 1, resource: self.uniforms.as_entire_binding() },
            ],
        });
        CopySource { bind_group, size }
    }

    /// Copies `source` onto `target`, of `target_size`. The size is written
    /// through `queue`: submit `encoder` before the next draw of this pass
    /// onto a target of another size.
    pub fn draw(
        &self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        source: &CopySource,
        target: &wgpu::TextureView,
        target_size: (u32, u32),
        timestamp_writes: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let size = [target_size.0 as f32, target_size.1 as f32, 0.0, 0.0];
        queue.write_buffer(&self.uniforms, 0, bytemuck::cast_slice(&size));
        let traced_size = source.size;
        let pipeline = if traced_size == target_size {
            &self.same_size
        } else if traced_size.0 > target_size.0 && traced_size.1 > target_size.1 {
            &self.supersampled
        } else {
            &self.stretched
        };
        draw_full_screen(encoder, target, pipeline, &source.bind_group, timestamp_writes);
    }
}
