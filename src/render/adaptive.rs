//! `ANTIALIASING_MODE = "adaptive"`: the seed's nine samples only where they
//! can change the pixel, in three full-screen passes.
//!
//! Pass 1 (`fs_probe`) traces every pixel's centre sample as the axis of a
//! cone that holds its nine sample rays, into an `Rgba32Uint` texture: the
//! colour's bits, a hash of the path (which sphere each bounce hit, and
//! whether in shadow) and a flag when the cone may meet an edge. Pass 2
//! takes the centre with a curvature correction where the pixel and its
//! eight neighbours agree (`fs_resolve_easy`), and traces the other eight
//! samples everywhere else (`fs_resolve_full`), in a pass of its own: the
//! first marks the 2 × 2 quads of pixels it cannot settle in a depth buffer,
//! and the second's depth test lets only those through, reading the marks
//! as a texture to share each quad's samples among its four pixels (or, on
//! lavapipe, each SIMD vector's among its eight: [`FullPathSharing`]). The
//! shader explains the tests, why two draws, and how a quad's pixels share
//! their work.

use std::cell::RefCell;

use super::full_screen::{
    draw_full_screen, draw_full_screen_with_depth, full_screen_pipeline, full_screen_pipeline_with_depth, Depth,
};
use super::shader::{self, WgslSource};
use super::texture::{create_frame_view, storage_texture_layout_entry};
use super::tracer::{PassTimestamps, Tracer};
use super::uniforms::{uniform_layout_entry, UniformBinding};
use super::{FrameInputs, FrameUniforms};
use crate::config::Options;

/// What pass 1 writes and pass 2 reads: colour bits and the path word (in
/// the compute form too).
pub(super) const PROBE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Uint;

/// Pass 2's marks: 0 for a settled quad of pixels, else which of its pixels
/// need the full path, in fifteenths (`MARK_STEPS` in the shader), exact in
/// 16 bits.
const MARK_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth16Unorm;

/// How the pixels of a block that the marks let through share the full
/// path's samples.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FullPathSharing {
    /// Within each 2 × 2 quad, through the fine derivatives
    /// (`fs_resolve_full`): on every adapter.
    Quad,
    /// Within each SIMD vector of eight lanes, through subgroup operations
    /// (`fs_resolve_full_vector` in `shaders/full_path_vector.wgsl`): 5 %
    /// of the adaptive frame less on lavapipe at 640×360. It counts on every
    /// lane of a vector running, which lavapipe's do.
    Vector,
}

impl FullPathSharing {
    /// [`Vector`](Self::Vector) on a CPU adapter whose subgroups have
    /// exactly eight lanes, on a device with subgroup operations; else
    /// [`Quad`](Self::Quad).
    pub fn for_device(device: &wgpu::Device) -> Self {
        let info = device.adapter_info();
        let vector = device.features().contains(wgpu::Features::SUBGROUP)
            && info.device_type == wgpu::DeviceType::Cpu
            && info.subgroup_min_size == VECTOR_LANES
            && info.subgroup_max_size == VECTOR_LANES;
        if vector {
            Self::Vector
        } else {
            Self::Quad
        }
    }
}

/// The lanes the vector form needs: one for each of a pixel's eight other
/// samples.
const VECTOR_LANES: u32 = 8;

/// The three pipelines and the textures between them.
pub struct AdaptiveTracer {
    device: wgpu::Device,
    probe_pipeline: wgpu::RenderPipeline,
    /// The cheap half, which writes the marks, and the full path, which
    /// runs where they pass its depth test, each in a pass of its own.
    easy_pipeline: wgpu::RenderPipeline,
    full_pipeline: wgpu::RenderPipeline,
    easy_layout: wgpu::BindGroupLayout,
    full_layout: wgpu::BindGroupLayout,
    uniforms: UniformBinding,
    /// Follows the size of the frames asked for.
    probes: RefCell<ProbeTexture>,
}

struct ProbeTexture {
    size: (u32, u32),
    view: wgpu::TextureView,
    marks: wgpu::TextureView,
    easy_bind_group: wgpu::BindGroup,
    full_bind_group: wgpu::BindGroup,
}

impl AdaptiveTracer {
    /// The tracer, sharing the full path as suits `device`.
    pub fn new(
        device: &wgpu::Device,
        target_format: wgpu::TextureFormat,
        options: &Options,
        source: &WgslSource,
    ) -> Self {
        Self::with_sharing(device, target_format, options, source, FullPathSharing::for_device(device))
    }

    /// The tracer with the full path shared by `sharing`, which must be
    /// what [`FullPathSharing::for_device`] allows.
    pub fn with_sharing(
        device: &wgpu::Device,
        target_format: wgpu::TextureFormat,
        options: &Options,
        source: &WgslSource,
        sharing: FullPathSharing,
    ) -> Self {
        let (module, full_entry) = match sharing {
            FullPathSharing::Quad => (source.create_module(device), shader::RESOLVE_FULL_ENTRY),
            FullPathSharing::Vector => {
                (source.create_module_with_vector_full_path(device), shader::RESOLVE_FULL_VECTOR_ENTRY)
            }
        };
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
        let texture_entry = |binding, sample_type| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Texture {
                sample_type,
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
            count: None,
        };
        // The probes are read as a read-only storage texture (see `probes`
        // in the shader).
        let probes_entry = storage_texture_layout_entry(
            2,
            wgpu::ShaderStages::FRAGMENT,
            wgpu::StorageTextureAccess::ReadOnly,
            PROBE_FORMAT,
        );
        let easy_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("adaptive cheap half"),
            entries: &[uniform_layout_entry(stages, uniform_size), probes_entry],
        });
        // The full path reads the marks that its depth test tests.
        let full_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("adaptive full path"),
            entries: &[
                uniform_layout_entry(stages, uniform_size),
                probes_entry,
                texture_entry(6, wgpu::TextureSampleType::Depth),
            ],
        });
        // The cheap half writes every pixel's mark; the full path passes
        // where its triangle's depth 0 is less than the mark.
        let resolve_pipeline = |entry, layout: &wgpu::BindGroupLayout, writes_marks, depth_compare| {
            let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some(entry),
                bind_group_layouts: &[Some(layout)],
                immediate_size: 0,
            });
            let depth_stencil = wgpu::DepthStencilState {
                format: MARK_FORMAT,
                depth_write_enabled: Some(writes_marks),
                depth_compare: Some(depth_compare),
                stencil: wgpu::StencilState::default(),
                bias: wgpu::DepthBiasState::default(),
            };
            full_screen_pipeline_with_depth(
                device,
                &pipeline_layout,
                (&module, shader::VERTEX_ENTRY),
                (&module, entry),
                &constants,
                target_format,
                Some(depth_stencil),
            )
        };
        let easy_pipeline =
            resolve_pipeline(shader::RESOLVE_EASY_ENTRY, &easy_layout, true, wgpu::CompareFunction::Always);
        let full_pipeline = resolve_pipeline(full_entry, &full_layout, false, wgpu::CompareFunction::Less);
        let probes = create_probe_texture(device, (&easy_layout, &full_layout), &uniforms.buffer, (1, 1));
        Self {
            device: device.clone(),
            probe_pipeline,
            easy_pipeline,
            full_pipeline,
            easy_layout,
            full_layout,
            uniforms,
            probes: RefCell::new(probes),
        }
    }
}

impl Tracer for AdaptiveTracer {
    /// The timestamps bracket all three passes.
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
            let layouts = (&self.easy_layout, &self.full_layout);
            *probes = create_probe_texture(&self.device, layouts, &self.uniforms.buffer, inputs.size);
        }
        draw_full_screen(
            encoder,
            &probes.view,
            &self.probe_pipeline,
            &self.uniforms.bind_group,
            timestamps.map(|t| t.first_half().render_pass()),
        );
        draw_full_screen_with_depth(
            encoder,
            target,
            Some(Depth::Written(&probes.marks)),
            &self.easy_pipeline,
            &probes.easy_bind_group,
            None,
        );
        draw_full_screen_with_depth(
            encoder,
            target,
            Some(Depth::Kept(&probes.marks)),
            &self.full_pipeline,
            &probes.full_bind_group,
            timestamps.map(|t| t.second_half().render_pass()),
        );
    }
}

fn create_probe_texture(
    device: &wgpu::Device,
    (easy_layout, full_layout): (&wgpu::BindGroupLayout, &wgpu::BindGroupLayout),
    uniform_buffer: &wgpu::Buffer,
    (width, height): (u32, u32),
) -> ProbeTexture {
    let view = create_frame_view(
        device,
        "adaptive probes",
        (width, height),
        PROBE_FORMAT,
        wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::STORAGE_BINDING,
    );
    let marks = create_frame_view(
        device,
        "adaptive marks",
        (width, height),
        MARK_FORMAT,
        wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
    );
    let uniforms = wgpu::BindGroupEntry { binding: 0, resource: uniform_buffer.as_entire_binding() };
    let probes = wgpu::BindGroupEntry { binding: 2, resource: wgpu::BindingResource::TextureView(&view) };
    let easy_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("adaptive cheap half"),
        layout: easy_layout,
        entries: &[uniforms.clone(), probes.clone()],
    });
    let full_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("adaptive full path"),
        layout: full_layout,
        entries: &[
            uniforms,
            probes,
            wgpu::BindGroupEntry { binding: 6, resource: wgpu::BindingResource::TextureView(&marks) },
        ],
    });
    ProbeTexture { size: (width, height), view, marks, easy_bind_group, full_bind_group }
}
