//! One triangle over the whole target: the pipeline and the render pass
//! that every full-screen drawing here uses (the raytracer's fragment
//! passes, the copy of a traced frame, the Shadertoy host).

/// A pipeline that draws one full-screen triangle (no vertex buffers, no
/// blending) with `constants` in both stages and, when given, a depth test
/// (its triangle lies at depth 0).
pub fn full_screen_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    ((vertex_module, vertex_entry), (fragment_module, fragment_entry)): (
        (&wgpu::ShaderModule, &str),
        (&wgpu::ShaderModule, &str),
    ),
    constants: &[(&str, f64)],
    target_format: wgpu::TextureFormat,
    depth_stencil: Option<wgpu::DepthStencilState>,
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(fragment_entry),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module: vertex_module,
            entry_point: Some(vertex_entry),
            compilation_options: wgpu::PipelineCompilationOptions { constants, ..Default::default() },
            buffers: &[],
        },
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil,
        multisample: wgpu::MultisampleState::default(),
        fragment: Some(wgpu::FragmentState {
            module: fragment_module,
            entry_point: Some(fragment_entry),
            compilation_options: wgpu::PipelineCompilationOptions { constants, ..Default::default() },
            targets: &[Some(wgpu::ColorTargetState {
                format: target_format,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// What a full-screen pass does with a depth buffer.
#[derive(Clone, Copy)]
pub enum Depth<'a> {
    /// Cleared to 1 for the draws to write and test, and kept for a later
    /// pass.
    Written(&'a wgpu::TextureView),
    /// As an earlier pass left it, tested and never written: read-only, so
    /// the same pass may also read it as a texture.
    Kept(&'a wgpu::TextureView),
}

/// A render pass over all of `target` with `depth`, when given, as the
/// depth buffer of its pipeline's test. A `Depth::Kept` pass draws over
/// what the target holds; any other clears it first.
pub fn begin_full_screen<'encoder>(
    encoder: &'encoder mut wgpu::CommandEncoder,
    target: &wgpu::TextureView,
    depth: Option<Depth<'_>>,
    timestamp_writes: Option<wgpu::RenderPassTimestampWrites<'_>>,
) -> wgpu::RenderPass<'encoder> {
    let (load, depth_stencil_attachment) = match depth {
        // The draw writes every pixel, so the old contents need not be
        // loaded.
        None => (wgpu::LoadOp::Clear(wgpu::Color::BLACK), None),
        Some(Depth::Written(view)) => (
            wgpu::LoadOp::Clear(wgpu::Color::BLACK),
            Some(wgpu::RenderPassDepthStencilAttachment {
                view,
                depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Store }),
                stencil_ops: None,
            }),
        ),
        Some(Depth::Kept(view)) => (
            wgpu::LoadOp::Load,
            Some(wgpu::RenderPassDepthStencilAttachment { view, depth_ops: None, stencil_ops: None }),
        ),
    };
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("full-screen pass"),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view: target,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations { load, store: wgpu::StoreOp::Store },
        })],
        depth_stencil_attachment,
        timestamp_writes,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}
