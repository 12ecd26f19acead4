//! `RENDER_SCALE`: the frame traced at a fraction (or a multiple) of the
//! window's pixels into a texture of its own, then filtered onto the window
//! (`fs_scaled` in `shaders/copy.wgsl`).

use crate::render::{create_frame_view, full_screen_pipeline, shader::COPY_WGSL};

/// The traced size for a window of `size` at `scale`: each side rounded,
/// at least one pixel.
pub fn traced_size(size: (u32, u32), scale: f64) -> (u32, u32) {
    let side = |length: u32| ((f64::from(length) * scale).round() as u32).max(1);
    (side(size.0), side(size.1))
}

pub struct Scaler {
    device: wgpu::Device,
    format: wgpu::TextureFormat,
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    uniforms: wgpu::Buffer,
    traced: Option<Traced>,
}

/// The texture the frame is traced into, and the bind group that reads it.
struct Traced {
    size: (u32, u32),
    view: wgpu::TextureView,
    bind_group: wgpu::BindGroup,
}

impl Scaler {
    /// Traced frames of `format` (the window's view format), filtered onto
    /// targets of the same format.
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> Self {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("render scale"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 2,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: wgpu::BufferSize::new(16),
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
            label: Some("render scale"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline =
            full_screen_pipeline(device, &pipeline_layout, (&module, "vs_main"), (&module, "fs_scaled"), &[], format);
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("render scale"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("render scale"),
            size: 16,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Self { device: device.clone(), format, pipeline, layout, sampler, uniforms, traced: None }
    }

    /// The texture to trace a frame of `size` into (made again when the size
    /// changes).
    pub fn target(&mut self, size: (u32, u32)) -> &wgpu::TextureView {
        if self.traced.as_ref().is_none_or(|traced| traced.size != size) {
            let view = create_frame_view(
                &self.device,
                "traced at render scale",
                size,
                self.format,
                wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            );
            let bind_group = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("render scale"),
                layout: &self.layout,
                entries: &[
                    wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::TextureView(&view) },
                    wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::Sampler(&self.sampler) },
                    wgpu::BindGroupEntry { binding: 2, resource: self.uniforms.as_entire_binding() },
                ],
            });
            self.traced = Some(Traced { size, view, bind_group });
        }
        &self.traced.as_ref().expect("made above").view
    }

    /// Filters the traced frame onto `window`, a target of `window_size`.
    pub fn draw(
        &self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        window: &wgpu::TextureView,
        window_size: (u32, u32),
    ) {
        let Some(traced) = &self.traced else { return };
        let size = [window_size.0 as f32, window_size.1 as f32, 0.0, 0.0];
        queue.write_buffer(&self.uniforms, 0, bytemuck::cast_slice(&size));
        crate::render::draw_full_screen(encoder, window, &self.pipeline, &traced.bind_group, None);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_half_scale_traces_a_quarter_of_the_pixels() {
        assert_eq!(traced_size((1000, 563), 0.5), (500, 282));
        assert_eq!(traced_size((1000, 563), 1.0), (1000, 563));
        assert_eq!(traced_size((3, 1), 0.25), (1, 1), "never less than a pixel");
        assert_eq!(traced_size((640, 360), 2.0), (1280, 720));
    }
}
