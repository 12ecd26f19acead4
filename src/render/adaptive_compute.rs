//! `ANTIALIASING_MODE = "adaptive"` with `PASS = "compute"`: the adaptive
//! frame in three dispatches, for GPUs that run compute far faster than
//! fragment work.
//!
//! `cs_probe` traces every centre sample into an `Rgba32Uint` storage
//! texture, as `fs_probe` does; `cs_resolve_easy` settles every pixel that
//! the centre stands for and lists the others in a storage buffer, raising
//! the indirect dispatch's rows of workgroups as it goes; `cs_resolve_full`,
//! dispatched over that list alone, traces their other eight samples. The
//! fragment form (`super::adaptive`) traces the full path inside whatever
//! warp the pixel falls in, so a warp with one edge pixel waits for it; here
//! every invocation of a warp has a full pixel to trace. Frames are the
//! fragment form's, pixel for pixel.

use super::interface::{
    COMPUTE_FORMAT, COMPUTE_TARGET, FRAME_UNIFORMS, FULL_PATH_LIST, LISTED_PIXELS, PROBES, PROBE_FORMAT, PROBE_TARGET,
};
use super::shader::{self, WgslSource};
use super::texture::{create_frame_view, storage_texture_layout_entry};
use super::tracer::{PassTimestamps, Tracer};
use super::uniforms::{create_uniform_buffer, uniform_layout_entry};
use super::{FrameInputs, FrameUniforms, LiveUniforms};
use crate::config::Options;

/// The list's header: the indirect dispatch's (x, y, z) and the count, as
/// `FullPathList` in the shader; reset to this before every frame. x is the
/// workgroups of a row (the shader adds rows): 256 of 64 invocations, so a
/// row costs little when few pixels are listed, and 65535 rows hold far
/// more pixels than any frame has.
const LIST_HEADER: [u32; 4] = [256, 0, 1, 0];
const LIST_HEADER_BYTES: u64 = std::mem::size_of::<[u32; 4]>() as u64;

/// The three pipelines and what lives between them.
pub struct AdaptiveComputeTracer {
    device: wgpu::Device,
    probe_pipeline: wgpu::ComputePipeline,
    easy_pipeline: wgpu::ComputePipeline,
    full_pipeline: wgpu::ComputePipeline,
    probe_layout: wgpu::BindGroupLayout,
    resolve_layout: wgpu::BindGroupLayout,
    full_layout: wgpu::BindGroupLayout,
    uniform_buffer: wgpu::Buffer,
    live: LiveUniforms,
    /// Follows the target: made again when its view or size changes.
    bound: Option<Bound>,
}

/// The resources of one target size and the bind groups over them.
struct Bound {
    target: wgpu::TextureView,
    size: (u32, u32),
    list: wgpu::Buffer,
    probe_group: wgpu::BindGroup,
    resolve_group: wgpu::BindGroup,
    full_group: wgpu::BindGroup,
}

fn storage_texture_entry(binding: u32, format: wgpu::TextureFormat) -> wgpu::BindGroupLayoutEntry {
    storage_texture_layout_entry(binding, wgpu::ShaderStages::COMPUTE, wgpu::StorageTextureAccess::WriteOnly, format)
}

/// The probes, read as a read-only storage texture (see `probes` in the
/// shader).
fn probes_entry() -> wgpu::BindGroupLayoutEntry {
    storage_texture_layout_entry(
        PROBES.slot,
        wgpu::ShaderStages::COMPUTE,
        wgpu::StorageTextureAccess::ReadOnly,
        PROBE_FORMAT,
    )
}

fn list_entry(binding: u32, read_only: bool) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only },
            has_dynamic_offset: false,
            min_binding_size: wgpu::BufferSize::new(LIST_HEADER_BYTES + 4),
        },
        count: None,
    }
}

impl AdaptiveComputeTracer {
    /// `options` must ask for adaptive antialiasing (see [`super::adapts`]);
    /// writes [`COMPUTE_FORMAT`] targets.
    pub fn new(device: &wgpu::Device, options: &Options, source: &WgslSource) -> Self {
        Self::writing(device, options, source, COMPUTE_FORMAT)
    }

    /// Writes frames of `format`: [`COMPUTE_FORMAT`] or
    /// [`super::interface::SCALED_FORMAT`].
    pub fn writing(device: &wgpu::Device, options: &Options, source: &WgslSource, format: wgpu::TextureFormat) -> Self {
        let module = super::compute::module_writing(device, source, format);
        let constants = shader::pipeline_constants(options, device);
        let uniform_size = std::mem::size_of::<FrameUniforms>();
        let uniform = uniform_layout_entry(wgpu::ShaderStages::COMPUTE, uniform_size);
        let layout = |label: &str, entries: &[wgpu::BindGroupLayoutEntry]| {
            device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: Some(label), entries })
        };
        let probe_layout =
            layout("adaptive compute probe", &[uniform, storage_texture_entry(PROBE_TARGET.slot, PROBE_FORMAT)]);
        let frame = storage_texture_entry(COMPUTE_TARGET.slot, format);
        let resolve_entries = [uniform, frame, probes_entry(), list_entry(FULL_PATH_LIST.slot, false)];
        let resolve_layout = layout("adaptive compute resolve", &resolve_entries);
        let full_entries = [uniform, frame, probes_entry(), list_entry(LISTED_PIXELS.slot, true)];
        let full_layout = layout("adaptive compute full path", &full_entries);
        let pipeline = |label: &str, bind_layout: &wgpu::BindGroupLayout, entry: &str| {
            let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some(label),
                bind_group_layouts: &[Some(bind_layout)],
                immediate_size: 0,
            });
            device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(label),
                layout: Some(&pipeline_layout),
                module: &module,
                entry_point: Some(entry),
                compilation_options: wgpu::PipelineCompilationOptions { constants: &constants, ..Default::default() },
                cache: None,
            })
        };
        Self {
            device: device.clone(),
            probe_pipeline: pipeline("adaptive compute probe", &probe_layout, shader::COMPUTE_PROBE_ENTRY),
            easy_pipeline: pipeline("adaptive compute resolve", &resolve_layout, shader::COMPUTE_RESOLVE_EASY_ENTRY),
            full_pipeline: pipeline("adaptive compute full path", &full_layout, shader::COMPUTE_RESOLVE_FULL_ENTRY),
            probe_layout,
            resolve_layout,
            full_layout,
            uniform_buffer: create_uniform_buffer(device, "adaptive compute uniforms", uniform_size),
            live: LiveUniforms::of(options),
            bound: None,
        }
    }

    fn bind(&self, target: &wgpu::TextureView, size: (u32, u32)) -> Bound {
        let device = &self.device;
        let probes = create_frame_view(
            device,
            "adaptive compute probes",
            size,
            PROBE_FORMAT,
            wgpu::TextureUsages::STORAGE_BINDING,
        );
        // Room for every pixel where the device allows it; the shader
        // traces any pixel that finds the list full where it stands.
        let limits = device.limits();
        let largest = limits.max_storage_buffer_binding_size.min(limits.max_buffer_size);
        let pixels = u64::from(size.0) * u64::from(size.1);
        let list_bytes = (LIST_HEADER_BYTES + 4 * pixels).min(largest / 4 * 4);
        let list = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("adaptive compute full-path list"),
            size: list_bytes,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::INDIRECT | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let view = wgpu::BindingResource::TextureView;
        let uniform =
            wgpu::BindGroupEntry { binding: FRAME_UNIFORMS.slot, resource: self.uniform_buffer.as_entire_binding() };
        let target_entry = wgpu::BindGroupEntry { binding: COMPUTE_TARGET.slot, resource: view(target) };
        let probes_entry = wgpu::BindGroupEntry { binding: PROBES.slot, resource: view(&probes) };
        let group = |label: &str, layout: &wgpu::BindGroupLayout, entries: &[wgpu::BindGroupEntry]| {
            device.create_bind_group(&wgpu::BindGroupDescriptor { label: Some(label), layout, entries })
        };
        let probe_target = wgpu::BindGroupEntry { binding: PROBE_TARGET.slot, resource: view(&probes) };
        let probe_group = group("adaptive compute probe", &self.probe_layout, &[uniform.clone(), probe_target]);
        let listing = wgpu::BindGroupEntry { binding: FULL_PATH_LIST.slot, resource: list.as_entire_binding() };
        let resolve_group = group(
            "adaptive compute resolve",
            &self.resolve_layout,
            &[uniform.clone(), target_entry.clone(), probes_entry.clone(), listing],
        );
        let listed = wgpu::BindGroupEntry { binding: LISTED_PIXELS.slot, resource: list.as_entire_binding() };
        let full_group =
            group("adaptive compute full path", &self.full_layout, &[uniform, target_entry, probes_entry, listed]);
        Bound { target: target.clone(), size, list, probe_group, resolve_group, full_group }
    }
}

impl Tracer for AdaptiveComputeTracer {
    fn set_live(&mut self, live: &LiveUniforms) {
        self.live = *live;
    }

    /// Draws into a [`COMPUTE_FORMAT`] view with `STORAGE_BINDING` usage;
    /// the timestamps bracket all three dispatches.
    fn encode(
        &mut self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        inputs: &FrameInputs,
        timestamps: Option<PassTimestamps<'_>>,
    ) {
        if !self.bound.as_ref().is_some_and(|b| b.target == *target && b.size == inputs.size) {
            self.bound = Some(self.bind(target, inputs.size));
        }
        let bound = self.bound.as_ref().expect("bound just above");
        queue.write_buffer(&self.uniform_buffer, 0, bytemuck::bytes_of(&inputs.uniforms(&self.live)));
        queue.write_buffer(&bound.list, 0, bytemuck::cast_slice(&LIST_HEADER));
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("adaptive compute"),
            timestamp_writes: timestamps.map(PassTimestamps::compute_pass),
        });
        let side = shader::COMPUTE_WORKGROUP_SIDE;
        let tiles = (inputs.size.0.div_ceil(side), inputs.size.1.div_ceil(side));
        pass.set_pipeline(&self.probe_pipeline);
        pass.set_bind_group(0, &bound.probe_group, &[]);
        pass.dispatch_workgroups(tiles.0, tiles.1, 1);
        pass.set_pipeline(&self.easy_pipeline);
        pass.set_bind_group(0, &bound.resolve_group, &[]);
        pass.dispatch_workgroups(tiles.0, tiles.1, 1);
        pass.set_pipeline(&self.full_pipeline);
        pass.set_bind_group(0, &bound.full_group, &[]);
        pass.dispatch_workgroups_indirect(&bound.list, 0);
    }
}
