//! `ANTIALIASING_MODE = "adaptive"`: the seed's nine samples only where they
//! can change the pixel, in two full-screen passes.
//!
//! Pass 1 (`fs_probe`) traces every pixel's centre sample as the axis of a
//! cone that holds its nine sample rays, into an `Rgba32Uint` texture: the
//! colour's bits, a hash of the path (which sphere each bounce hit, and
//! whether in shadow) and a flag when the cone may meet an edge. Pass 2
//! takes the centre with a curvature correction where the pixel and its
//! eight neighbours agree (`fs_resolve_easy`), and traces the other eight
//! samples everywhere else (`fs_resolve_full`), in two draws: the first
//! marks the pixels it cannot settle in a depth buffer, and the second's
//! depth test lets only those through. The shader explains the tests, and
//! why two draws.

use std::cell::RefCell;

use super::full_screen::{
    draw_full_screen, draw_full_screen_in_turn, full_screen_pipeline, full_screen_pipeline_with_depth,
};
use super::shader::{self, WgslSource};
use super::texture::create_frame_view;
use super::tracer::{PassTimestamps, Tracer};
use super::uniforms::{uniform_layout_entry, UniformBinding};
use super::{FrameInputs, FrameUniforms};
use crate::config::Options;

/// What pass 1 writes and pass 2 reads: colour bits and the path word.
const PROBE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Uint;

/// Pass 2's marks: 0 for a settled pixel, 1 where the full path must run;
/// both exact in 16 bits.
const MARK_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth16Unorm;

/// The two pipelines and the texture between them.
pub struct AdaptiveTracer {
    device: wgpu::Device,
    probe_pipeline: wgpu::RenderPipeline,
    /// Pass 2's two draws: the cheap half, which writes the marks, and the
    /// full path, which runs where they pass its depth test.
    easy_pipeline: wgpu::RenderPipeline,
    full_pipeline: wgpu::RenderPipeline,
    resolve_layout: wgpu::BindGroupLayout,
    uniforms: UniformBinding,
    /// Follows the size of the frames asked for.
    probes: RefCell<ProbeTexture>,
}

struct ProbeTexture {
    size: (u32, u32),
    view: wgpu::TextureView,
    marks: wgpu::TextureView,
    resolve_bind_group: wgpu::BindGroup,
}

impl AdaptiveTracer {
    pub fn new(
        device: &wgpu::Device,
        target_format: wgpu::TextureFormat,
        options: &Options,
        source: &WgslSource,
    ) -> Self {
        let module = source.create_module(device);
        let constants = shader::pipeline_constants(options, device);
        let uniform_size = std::mem::size_of::<FrameUniforms>();
        let stages = wgpu::ShaderStages::VERTEX_FRAGMENT;
        let uniforms = UniformBinding::new(device, "adaptive frame uniforms", stages, uniform_size);
        let probe_layout = uniforms.pipeline_layout(device, "adaptive probe pipeline layout");
        let probe_pipeline = full_screen_pipeline(
            device,
            &probe_layout,
            (&module, shader::VERTEX_ENTRY),
            (&module, shader::PROBE_ENTRY),
            &constants,
            PROBE_FORMAT,
        );
        let resolve_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("adaptive resolve"),
            entries: &[
                uniform_layout_entry(stages, uniform_size),
                wgpu::BindGroupLayoutEntry {
                    binding: 2,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Uint,
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
            ],
        });
        let resolve_pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("adaptive resolve pipeline layout"),
            bind_group_layouts: &[Some(&resolve_layout)],
            immediate_size: 0,
        });
        // The cheap half writes every pixel's mark; the full path passes
        // where its triangle's depth 0 is less than the mark.
        let resolve_pipeline = |entry, writes_marks, depth_compare| {
            let depth_stencil = wgpu::DepthStencilState {
                format: MARK_FORMAT,
                depth_write_enabled: Some(writes_marks),
                depth_compare: Some(depth_compare),
                stencil: wgpu::StencilState::default(),
                bias: wgpu::DepthBiasState::default(),
            };
            full_screen_pipeline_with_depth(
                device,
                &resolve_pipeline_layout,
                (&module, shader::VERTEX_ENTRY),
                (&module, entry),
                &constants,
                target_format,
                Some(depth_stencil),
            )
        };
        let easy_pipeline = resolve_pipeline(shader::RESOLVE_EASY_ENTRY, true, wgpu::CompareFunction::Always);
        let full_pipeline = resolve_pipeline(shader::RESOLVE_FULL_ENTRY, false, wgpu::CompareFunction::Less);
        let probes = create_probe_texture(device, &resolve_layout, &uniforms.buffer, (1, 1));
        Self {
            device: device.clone(),
            probe_pipeline,
            easy_pipeline,
            full_pipeline,
            resolve_layout,
            uniforms,
            probes: RefCell::new(probes),
        }
    }
}

impl Tracer for AdaptiveTracer {
    /// The timestamps bracket both passes.
    fn encode(
        &self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        inputs: &FrameInputs,
        timestamps: Option<PassTimestamps<'_>>,
    ) {
        queue.write_buffer(&self.uniforms.buffer, 0, bytemuck::bytes_of(&inputs.uniforms()));
        let mut probes = self.probes.borrow_mut();
        if probes.size != inputs.size {
            *probes = create_probe_texture(&self.device, &self.resolve_layout, &self.uniforms.buffer, inputs.size);
        }
        draw_full_screen(
            encoder,
            &probes.view,
            &self.probe_pipeline,
            &self.uniforms.bind_group,
            timestamps.map(|t| t.first_half().render_pass()),
        );
        draw_full_screen_in_turn(
            encoder,
            target,
            Some(&probes.marks),
            &[&self.easy_pipeline, &self.full_pipeline],
            &probes.resolve_bind_group,
            timestamps.map(|t| t.second_half().render_pass()),
        );
    }
}

fn create_probe_texture(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    uniform_buffer: &wgpu::Buffer,
    (width, height): (u32, u32),
) -> ProbeTexture {
    let view = create_frame_view(
        device,
        "adaptive probes",
        (width, height),
        PROBE_FORMAT,
        wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
    );
    let marks = create_frame_view(
        device,
        "adaptive marks",
        (width, height),
        MARK_FORMAT,
        wgpu::TextureUsages::RENDER_ATTACHMENT,
    );
    let resolve_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("adaptive resolve"),
        layout,
        entries: &[
            wgpu::BindGroupEntry { binding: 0, resource: uniform_buffer.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 2, resource: wgpu::BindingResource::TextureView(&view) },
        ],
    });
    ProbeTexture { size: (width, height), view, marks, resolve_bind_group }
}
