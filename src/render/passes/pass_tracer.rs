//! The one mechanism that runs a list of passes: it builds each pass's
//! pipelines and bind group layout from the pass's data, makes the
//! textures and buffers the list names at the traced size, binds them and
//! encodes the passes in order. Every way of tracing the renderer has is
//! such a list (`forms`), so none of them has code of its own here.

use std::collections::HashMap;

use super::frame_resources::{traced_size, FrameResources};
use super::full_screen::{begin_full_screen, full_screen_pipeline, Depth};
use super::tracer::{PassTimestamps, Recording, Tracer};
use crate::render::forms::pass::{DrawTarget, Entry, MarksUse, ModuleKind, Over, Pass, Work, VERTEX_ENTRY};
use crate::render::interface::bindings::{Resource, COPY_UNIFORMS, FRAME_UNIFORMS, LIST_HEADER};
use crate::render::interface::formats::{COMPUTE_WRITES, FRAME_FORMAT, MARK_FORMAT, PROBE_FORMAT};
use crate::render::interface::frame::LiveUniforms;
use crate::render::shader::source::{copy_workgroup_size, WgslSource};

/// What a pass tracer is built of (a render plan hands it over).
pub struct TracerSpec<'a> {
    pub passes: &'a [Pass],
    /// The raytracer's pipeline constants.
    pub constants: &'a [(&'static str, f64)],
    pub target_format: wgpu::TextureFormat,
    /// Where the tracing passes' output lives: `None` on the target itself,
    /// else in a texture of the tracer's own of this format, which the
    /// list's last pass copies onto the target.
    pub own_output: Option<wgpu::TextureFormat>,
}

/// A pass built: its pipelines (one per entry point it may run) and the
/// layout its bind group follows.
struct BuiltPass {
    pass: Pass,
    pipelines: Pipelines,
    layout: wgpu::BindGroupLayout,
    /// The compute entry point's workgroup, x and y.
    workgroup: (u32, u32),
}

/// One pipeline per entry point the pass may run (see [`Entry`]).
enum Pipelines {
    Render(Vec<wgpu::RenderPipeline>),
    Compute(Vec<wgpu::ComputePipeline>),
}

/// A list of passes, built for one target format and one set of pipeline
/// constants.
pub struct PassTracer {
    device: wgpu::Device,
    passes: Vec<BuiltPass>,
    own_output: Option<wgpu::TextureFormat>,
    /// The traced frame's sides over the target's (1 but at a
    /// `RENDER_SCALE`).
    scale: f64,
    frame_uniforms: wgpu::Buffer,
    /// The copy's block (the target's size), where a pass copies.
    copy_uniforms: Option<wgpu::Buffer>,
    live: LiveUniforms,
    /// Follows the traced size.
    resources: Option<FrameResources>,
    /// Each pass's bind group over `resources` and the target they were
    /// made with, where one binds the target (a compute pass writing it).
    bound: Option<(Option<wgpu::TextureView>, Vec<wgpu::BindGroup>)>,
}

impl PassTracer {
    /// Builds `spec`'s passes from `source`, for frames traced at `scale`
    /// with the continuous options `live` (see [`Self::set_scale`] and
    /// [`Tracer::set_live`] for later ones).
    pub fn new(
        device: &wgpu::Device,
        source: &WgslSource,
        spec: &TracerSpec<'_>,
        live: LiveUniforms,
        scale: f64,
    ) -> Self {
        let output_format = spec.own_output.unwrap_or(spec.target_format);
        // The format each module declares its compute target in: the
        // raytracer its output's, the copy the target's, where compute
        // writes them; else any (no pass writes it).
        let writable =
            |format: wgpu::TextureFormat| if COMPUTE_WRITES.contains(&format) { format } else { FRAME_FORMAT };
        let declared = |kind: ModuleKind| match kind {
            ModuleKind::Copy => writable(spec.target_format),
            ModuleKind::Raytracer | ModuleKind::RaytracerWithVectorFullPath => writable(output_format),
        };
        let mut modules: HashMap<ModuleKind, wgpu::ShaderModule> = HashMap::new();
        let passes = spec
            .passes
            .iter()
            .map(|pass| {
                let module = modules
                    .entry(pass.module)
                    .or_insert_with(|| source.create_module(device, pass.module, declared(pass.module)))
                    .clone();
                build_pass(device, &module, source, pass, spec, output_format)
            })
            .collect();
        let uniform_buffer = |label: &str, size: u64| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        };
        let frame_uniforms = uniform_buffer("frame uniforms", FRAME_UNIFORMS.uniform_bytes());
        let copies = spec.passes.iter().any(|pass| pass.uses(Resource::CopyUniforms));
        Self {
            device: device.clone(),
            passes,
            own_output: spec.own_output,
            scale,
            frame_uniforms,
            copy_uniforms: copies.then(|| uniform_buffer("copy uniforms", COPY_UNIFORMS.uniform_bytes())),
            live,
            resources: None,
            bound: None,
        }
    }

    /// The `RENDER_SCALE` of the frames from now on: a frame traced into a
    /// texture of its own (a plan's copied route) can have any size.
    pub fn set_scale(&mut self, scale: f64) {
        self.scale = scale;
    }

    /// The bind group of every pass for a frame onto `target`, made again
    /// where the resources were, or where one binds the target and it
    /// changed.
    fn bind_groups(&mut self, target: &wgpu::TextureView) -> &[wgpu::BindGroup] {
        let binds_target = self.passes.iter().flat_map(|built| built.pass.bindings).any(|binding| {
            binding.resource == Resource::Target || (binding.resource == Resource::Output && self.own_output.is_none())
        });
        let key = binds_target.then(|| target.clone());
        if self.bound.as_ref().is_none_or(|(bound_to, _)| *bound_to != key) {
            let resources = self.resources.as_ref().expect("made before binding");
            let groups = self.passes.iter().map(|built| self.bind_group(built, resources, target)).collect();
            self.bound = Some((key, groups));
        }
        &self.bound.as_ref().expect("bound above").1
    }

    fn bind_group(&self, built: &BuiltPass, resources: &FrameResources, target: &wgpu::TextureView) -> wgpu::BindGroup {
        let view = wgpu::BindingResource::TextureView;
        let entries: Vec<wgpu::BindGroupEntry<'_>> = built
            .pass
            .bindings
            .iter()
            .map(|binding| {
                let resource = match binding.resource {
                    Resource::FrameUniforms => self.frame_uniforms.as_entire_binding(),
                    Resource::Output => view(resources.output.as_ref().unwrap_or(target)),
                    Resource::Target => view(target),
                    Resource::Probes => view(resources.probes.as_ref().expect("made for the list")),
                    Resource::Marks => view(resources.marks.as_ref().expect("made for the list")),
                    Resource::FullPathList => resources.list.as_ref().expect("made for the list").as_entire_binding(),
                    Resource::CopyUniforms => {
                        self.copy_uniforms.as_ref().expect("made for the copy").as_entire_binding()
                    }
                    Resource::HostUniforms => unreachable!("no pass of a list binds a host's own block"),
                };
                wgpu::BindGroupEntry { binding: binding.slot, resource }
            })
            .collect();
        self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(built.pass.label()),
            layout: &built.layout,
            entries: &entries,
        })
    }
}

fn build_pass(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    source: &WgslSource,
    pass: &Pass,
    spec: &TracerSpec<'_>,
    output_format: wgpu::TextureFormat,
) -> BuiltPass {
    let stage = pass.stage();
    let entries: Vec<wgpu::BindGroupLayoutEntry> = pass
        .bindings
        .iter()
        .map(|binding| binding.for_formats(output_format, spec.target_format).layout_entry(stage))
        .collect();
    let label = Some(pass.label());
    let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label, entries: &entries });
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label,
        bind_group_layouts: &[Some(&layout)],
        immediate_size: 0,
    });
    // The copy's module has no pipeline constants.
    let constants = if pass.module == ModuleKind::Copy { &[][..] } else { spec.constants };
    let (pipelines, workgroup) = match pass.work {
        Work::Draw { onto, marks } => {
            let format = match onto {
                DrawTarget::Output => output_format,
                DrawTarget::Probes => PROBE_FORMAT,
                DrawTarget::Target => spec.target_format,
            };
            // The cheap half writes every pixel's mark; the full path
            // passes where its triangle's depth 0 is less than the mark.
            let depth_stencil = marks.map(|marks| wgpu::DepthStencilState {
                format: MARK_FORMAT,
                depth_write_enabled: Some(marks == MarksUse::Written),
                depth_compare: Some(match marks {
                    MarksUse::Written => wgpu::CompareFunction::Always,
                    MarksUse::Kept => wgpu::CompareFunction::Less,
                }),
                stencil: wgpu::StencilState::default(),
                bias: wgpu::DepthBiasState::default(),
            });
            let pipelines = pass
                .entry
                .names()
                .into_iter()
                .map(|entry| {
                    let stages = ((module, VERTEX_ENTRY), (module, entry));
                    full_screen_pipeline(device, &pipeline_layout, stages, constants, format, depth_stencil.clone())
                })
                .collect();
            (Pipelines::Render(pipelines), (1, 1))
        }
        Work::Dispatch(_) => {
            let pipelines = pass
                .entry
                .names()
                .into_iter()
                .map(|entry| {
                    device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                        label: Some(entry),
                        layout: Some(&pipeline_layout),
                        module,
                        entry_point: Some(entry),
                        compilation_options: wgpu::PipelineCompilationOptions { constants, ..Default::default() },
                        cache: None,
                    })
                })
                .collect();
            // The copy's tiles are the copy shader's, every other pass's the
            // source's (a --shader file may declare others).
            let workgroup = match pass.module {
                ModuleKind::Copy => copy_workgroup_size(pass.label()),
                _ => source.workgroup_size(pass.label()),
            };
            (Pipelines::Compute(pipelines), workgroup)
        }
    };
    BuiltPass { pass: *pass, pipelines, layout, workgroup }
}

/// Which of a [`Entry::BySize`]'s pipelines copies a frame of `traced`
/// pixels onto a target of `target` pixels.
fn by_size(traced: (u32, u32), target: (u32, u32)) -> usize {
    if traced == target {
        0
    } else if traced.0 > target.0 && traced.1 > target.1 {
        1
    } else {
        2
    }
}

impl Tracer for PassTracer {
    fn set_live(&mut self, live: &LiveUniforms) {
        self.live = *live;
    }

    /// The timestamps bracket every pass of the list.
    fn encode(&mut self, frame: Recording<'_, '_>) {
        let Recording { queue, encoder, target, inputs, timestamps } = frame;
        let traced = if self.scale == 1.0 { inputs.size } else { traced_size(inputs.size, self.scale) };
        if self.resources.as_ref().is_none_or(|resources| resources.size != traced) {
            let passes: Vec<Pass> = self.passes.iter().map(|built| built.pass).collect();
            self.resources = Some(FrameResources::new(&self.device, &passes, traced, self.own_output));
            self.bound = None;
        }
        queue.write_buffer(&self.frame_uniforms, 0, bytemuck::bytes_of(&inputs.traced_at(traced).uniforms(&self.live)));
        let resources = self.resources.as_ref().expect("made above");
        if let Some(list) = &resources.list {
            queue.write_buffer(list, 0, bytemuck::cast_slice(&LIST_HEADER));
        }
        if let Some(copy) = &self.copy_uniforms {
            let size = [inputs.size.0 as f32, inputs.size.1 as f32, 0.0, 0.0];
            queue.write_buffer(copy, 0, bytemuck::cast_slice(&size));
        }
        let groups = self.bind_groups(target).to_vec();
        let resources = self.resources.as_ref().expect("made above");
        // Consecutive dispatches share one compute pass; each draw is a
        // render pass of its own. The timestamps go to the first and last.
        let mut runs: Vec<std::ops::Range<usize>> = Vec::new();
        for (index, built) in self.passes.iter().enumerate() {
            let joins = matches!(built.pipelines, Pipelines::Compute(_))
                && runs.last().is_some_and(|run| matches!(self.passes[run.end - 1].pipelines, Pipelines::Compute(_)));
            match runs.last_mut() {
                Some(run) if joins => run.end = index + 1,
                _ => runs.push(index..index + 1),
            }
        }
        let last = runs.len() - 1;
        for (number, run) in runs.into_iter().enumerate() {
            let writes = timestamps.map(|t| match (number == 0, number == last) {
                (true, true) => t,
                (true, false) => t.first_half(),
                (false, true) => t.second_half(),
                (false, false) => PassTimestamps { beginning: None, end: None, ..t },
            });
            let writes = writes.filter(|t| t.beginning.is_some() || t.end.is_some());
            // Which of a pass's pipelines draws this frame.
            let chosen = |built: &BuiltPass| match built.pass.entry {
                Entry::One(_) => 0,
                Entry::BySize { .. } => by_size(traced, inputs.size),
            };
            if let Pipelines::Render(pipelines) = &self.passes[run.start].pipelines {
                let built = &self.passes[run.start];
                let Work::Draw { onto, marks } = built.pass.work else { unreachable!("a render pipeline draws") };
                let view = match onto {
                    DrawTarget::Output => resources.output.as_ref().unwrap_or(target),
                    DrawTarget::Probes => resources.probes.as_ref().expect("made for the list"),
                    DrawTarget::Target => target,
                };
                let marks_view = || resources.marks.as_ref().expect("made for the list");
                let depth = marks.map(|marks| match marks {
                    MarksUse::Written => Depth::Written(marks_view()),
                    MarksUse::Kept => Depth::Kept(marks_view()),
                });
                let mut pass = begin_full_screen(encoder, view, depth, writes.map(PassTimestamps::render_pass));
                pass.set_pipeline(&pipelines[chosen(built)]);
                pass.set_bind_group(0, &groups[run.start], &[]);
                pass.draw(0..3, 0..1);
                continue;
            }
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some(self.passes[run.start].pass.label()),
                timestamp_writes: writes.map(PassTimestamps::compute_pass),
            });
            for index in run {
                let built = &self.passes[index];
                let Pipelines::Compute(pipelines) = &built.pipelines else { unreachable!("a run of dispatches") };
                pass.set_pipeline(&pipelines[chosen(built)]);
                pass.set_bind_group(0, &groups[index], &[]);
                let Work::Dispatch(over) = built.pass.work else { unreachable!("a compute pipeline dispatches") };
                let (width, height) = built.workgroup;
                let tiles = |(x, y): (u32, u32)| (x.div_ceil(width), y.div_ceil(height));
                match over {
                    Over::ListedPixels => {
                        pass.dispatch_workgroups_indirect(resources.list.as_ref().expect("made for the list"), 0)
                    }
                    Over::TracedPixels => {
                        let (x, y) = tiles(traced);
                        pass.dispatch_workgroups(x, y, 1);
                    }
                    Over::TargetPixels => {
                        let (x, y) = tiles(inputs.size);
                        pass.dispatch_workgroups(x, y, 1);
                    }
                }
            }
        }
    }
}
