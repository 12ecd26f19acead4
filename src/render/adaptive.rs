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

use super::full_screen::{draw_full_screen_with_depth, full_screen_pipeline_with_depth, Depth};
use super::interface::{
    FragmentPass, MarksUse, PassTarget, ADAPTIVE_PASSES, FRAME_UNIFORMS, MARKS, MARK_FORMAT, PROBES, PROBE_FORMAT,
};
use super::shader::{self, WgslSource};
use super::texture::{create_frame_view, storage_texture_layout_entry};
use super::tracer::{PassTimestamps, Tracer};
use super::uniforms::{uniform_layout_entry, UniformBinding};
use super::{FrameInputs, FrameUniforms, LiveUniforms};
use crate::config::Options;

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
    /// One for each of [`ADAPTIVE_PASSES`], in order.
    passes: Vec<BuiltPass>,
    uniforms: UniformBinding,
    live: LiveUniforms,
    /// Follows the size of the frames asked for.
    probes: ProbeTexture,
}

/// One of [`ADAPTIVE_PASSES`], built.
struct BuiltPass {
    plan: FragmentPass,
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
}

/// The textures between the passes at one size, and each pass's bind group
/// over them.
struct ProbeTexture {
    size: (u32, u32),
    view: wgpu::TextureView,
    marks: wgpu::TextureView,
    bind_groups: Vec<wgpu::BindGroup>,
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
        let module = match sharing {
            FullPathSharing::Quad => source.create_module(device),
            FullPathSharing::Vector => source.create_module_with_vector_full_path(device),
        };
        let constants = shader::pipeline_constants(options, device);
        let uniform_size = std::mem::size_of::<FrameUniforms>();
        let stages = wgpu::ShaderStages::VERTEX_FRAGMENT;
        let uniforms = UniformBinding::new(device, "adaptive frame uniforms", stages, uniform_size);
        let passes = ADAPTIVE_PASSES
            .iter()
            .map(|plan| {
                // The vector form replaces the full path's entry point.
                let entry = match (plan.entry, sharing) {
                    (shader::RESOLVE_FULL_ENTRY, FullPathSharing::Vector) => shader::RESOLVE_FULL_VECTOR_ENTRY,
                    (entry, _) => entry,
                };
                let mut entries = vec![uniform_layout_entry(stages, uniform_size)];
                entries.extend(plan.reads.iter().map(|binding| read_layout_entry(binding.slot)));
                let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                    label: Some(entry),
                    entries: &entries,
                });
                let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                    label: Some(entry),
                    bind_group_layouts: &[Some(&layout)],
                    immediate_size: 0,
                });
                let format = match plan.target {
                    PassTarget::Probes => PROBE_FORMAT,
                    PassTarget::Frame => target_format,
                };
                // The cheap half writes every pixel's mark; the full path
                // passes where its triangle's depth 0 is less than the mark.
                let depth_stencil = plan.marks.map(|marks| wgpu::DepthStencilState {
                    format: MARK_FORMAT,
                    depth_write_enabled: Some(marks == MarksUse::Written),
                    depth_compare: Some(match marks {
                        MarksUse::Written => wgpu::CompareFunction::Always,
                        MarksUse::Kept => wgpu::CompareFunction::Less,
                    }),
                    stencil: wgpu::StencilState::default(),
                    bias: wgpu::DepthBiasState::default(),
                });
                let pipeline = full_screen_pipeline_with_depth(
                    device,
                    &pipeline_layout,
                    (&module, shader::VERTEX_ENTRY),
                    (&module, entry),
                    &constants,
                    format,
                    depth_stencil,
                );
                BuiltPass { plan: *plan, pipeline, layout }
            })
            .collect::<Vec<_>>();
        let probes = create_probe_texture(device, &passes, &uniforms.buffer, (1, 1));
        Self { device: device.clone(), passes, uniforms, live: LiveUniforms::of(options), probes }
    }
}

/// The layout entry of what a pass reads at `slot`: the probes as a
/// read-only storage texture (see `probes` in the shader), or the marks as
/// a depth texture.
fn read_layout_entry(slot: u32) -> wgpu::BindGroupLayoutEntry {
    let visibility = wgpu::ShaderStages::FRAGMENT;
    match slot {
        _ if slot == PROBES.slot => {
            storage_texture_layout_entry(slot, visibility, wgpu::StorageTextureAccess::ReadOnly, PROBE_FORMAT)
        }
        _ if slot == MARKS.slot => wgpu::BindGroupLayoutEntry {
            binding: slot,
            visibility,
            ty: wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Depth,
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
            count: None,
        },
        _ => unreachable!("no adaptive pass reads binding {slot}"),
    }
}

impl Tracer for AdaptiveTracer {
    fn set_live(&mut self, live: &LiveUniforms) {
        self.live = *live;
    }

    /// The timestamps bracket all three passes.
    fn encode(
        &mut self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        inputs: &FrameInputs,
        timestamps: Option<PassTimestamps<'_>>,
    ) {
        queue.write_buffer(&self.uniforms.buffer, 0, bytemuck::bytes_of(&inputs.uniforms(&self.live)));
        if self.probes.size != inputs.size {
            self.probes = create_probe_texture(&self.device, &self.passes, &self.uniforms.buffer, inputs.size);
        }
        let probes = &self.probes;
        let last = self.passes.len() - 1;
        for (index, (pass, bind_group)) in self.passes.iter().zip(&probes.bind_groups).enumerate() {
            let view = match pass.plan.target {
                PassTarget::Probes => &probes.view,
                PassTarget::Frame => target,
            };
            let depth = pass.plan.marks.map(|marks| match marks {
                MarksUse::Written => Depth::Written(&probes.marks),
                MarksUse::Kept => Depth::Kept(&probes.marks),
            });
            let writes = timestamps.and_then(|t| match index {
                0 => Some(t.first_half().render_pass()),
                _ if index == last => Some(t.second_half().render_pass()),
                _ => None,
            });
            draw_full_screen_with_depth(encoder, view, depth, &pass.pipeline, bind_group, writes);
        }
    }
}

fn create_probe_texture(
    device: &wgpu::Device,
    passes: &[BuiltPass],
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
    let bind_groups = passes
        .iter()
        .map(|pass| {
            let mut entries = vec![wgpu::BindGroupEntry {
                binding: FRAME_UNIFORMS.slot,
                resource: uniform_buffer.as_entire_binding(),
            }];
            entries.extend(pass.plan.reads.iter().map(|binding| {
                let view = if *binding == MARKS { &marks } else { &view };
                wgpu::BindGroupEntry { binding: binding.slot, resource: wgpu::BindingResource::TextureView(view) }
            }));
            device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some(pass.plan.entry),
                layout: &pass.layout,
                entries: &entries,
            })
        })
        .collect();
    ProbeTexture { size: (width, height), view, marks, bind_groups }
}
