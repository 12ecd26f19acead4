//! The GPU interface as the page reads it from `site.json`: the uniform
//! block's layout, the bindings' layout entries, the textures between the
//! passes with their usages, and each fragment tracer's passes with their
//! attachments and depth tests, all written out from the values the
//! native renderer builds from (`render::interface`, `render::forms`), so
//! that the page restates none of them.

use crate::render::forms::adaptive::FullPathSharing;
use crate::render::forms::pass::{DrawTarget, MarksUse, Pass, Work, VERTEX_ENTRY};
use crate::render::forms::tracing::Tracing;
use crate::render::interface::bindings::Resource;
use crate::render::interface::formats::{webgpu_name, FRAME_FORMAT, MARK_FORMAT, PROBE_FORMAT};
use crate::render::interface::frame::{FrameUniforms, LiveUniforms};
use crate::render::passes::frame_resources::texture_usage;

/// The page's name of a resource a pass binds or draws onto.
fn resource_name(resource: Resource) -> &'static str {
    match resource {
        Resource::FrameUniforms => "frameUniforms",
        Resource::Output => "frame",
        Resource::Probes => "probes",
        Resource::Marks => "marks",
        other => unreachable!("no fragment pass of the page uses {other:?}"),
    }
}

/// WebGPU's names of texture usages.
fn usage_names(usage: wgpu::TextureUsages) -> Vec<&'static str> {
    [
        (wgpu::TextureUsages::RENDER_ATTACHMENT, "RENDER_ATTACHMENT"),
        (wgpu::TextureUsages::STORAGE_BINDING, "STORAGE_BINDING"),
        (wgpu::TextureUsages::TEXTURE_BINDING, "TEXTURE_BINDING"),
    ]
    .into_iter()
    .filter(|(flag, _)| usage.contains(*flag))
    .map(|(_, name)| name)
    .collect()
}

/// One fragment pass as WebGPU describes it: its entry point, what it draws
/// onto, the slots of its bindings, the colour attachment's load, and the
/// depth test and attachment of the marks.
fn page_pass(pass: &Pass) -> serde_json::Value {
    let Work::Draw { onto, marks } = pass.work else { unreachable!("the page draws fragment passes only") };
    let marks_format = webgpu_name(MARK_FORMAT);
    let (depth_stencil, depth_attachment) = match marks {
        None => (serde_json::Value::Null, serde_json::Value::Null),
        Some(MarksUse::Written) => (
            serde_json::json!({ "format": marks_format, "depthWriteEnabled": true, "depthCompare": "always" }),
            serde_json::json!({
                "texture": "marks",
                "depthLoadOp": "clear",
                "depthClearValue": 1,
                "depthStoreOp": "store",
            }),
        ),
        Some(MarksUse::Kept) => (
            serde_json::json!({ "format": marks_format, "depthWriteEnabled": false, "depthCompare": "less" }),
            serde_json::json!({ "texture": "marks", "depthReadOnly": true }),
        ),
    };
    serde_json::json!({
        "entry": pass.label(),
        "onto": match onto {
            DrawTarget::Output => "frame",
            DrawTarget::Probes => "probes",
            DrawTarget::Target => unreachable!("the page copies nothing"),
        },
        "bindings": pass.bindings.iter().map(|binding| serde_json::json!({
            "slot": binding.slot,
            "resource": resource_name(binding.resource),
        })).collect::<Vec<_>>(),
        "colorLoadOp": if marks == Some(MarksUse::Kept) { "load" } else { "clear" },
        "depthStencil": depth_stencil,
        "depthAttachment": depth_attachment,
    })
}

/// The page's fragment tracers: the grid's one pass (also for one sample
/// and `SAMPLE_GRID`) and adaptive antialiasing's three, its full path
/// shared by quad (the form every adapter runs).
pub const PAGE_TRACERS: [(&str, Tracing); 2] =
    [("grid", Tracing::Fragment), ("adaptive", Tracing::Adaptive(FullPathSharing::Quad))];

/// What the page needs to drive the shader's fragment passes.
pub fn page_interface() -> serde_json::Value {
    let passes: Vec<Pass> = PAGE_TRACERS.iter().flat_map(|(_, tracing)| tracing.passes()).collect();
    // The layout entry of every binding the page's passes use, once.
    let mut bindings: Vec<serde_json::Value> = Vec::new();
    for binding in passes.iter().flat_map(|pass| pass.bindings) {
        if !bindings.iter().any(|entry| entry["binding"] == binding.slot) {
            let mut entry = binding.page_entry();
            entry["resource"] = resource_name(binding.resource).into();
            bindings.push(entry);
        }
    }
    bindings.sort_by_key(|entry| entry["binding"].as_u64());
    let textures: serde_json::Map<String, serde_json::Value> =
        [(Resource::Probes, PROBE_FORMAT), (Resource::Marks, MARK_FORMAT)]
            .into_iter()
            .map(|(resource, format)| {
                let description = serde_json::json!({
                    "format": webgpu_name(format),
                    "usage": usage_names(texture_usage(&passes, resource)),
                });
                (resource_name(resource).to_string(), description)
            })
            .collect();
    let tracers: serde_json::Map<String, serde_json::Value> = PAGE_TRACERS
        .iter()
        .map(|(name, tracing)| (name.to_string(), tracing.passes().iter().map(page_pass).collect()))
        .collect();
    serde_json::json!({
        "vertexEntry": VERTEX_ENTRY,
        "uniforms": {
            "bytes": std::mem::size_of::<FrameUniforms>(),
            "resolution": std::mem::offset_of!(FrameUniforms, resolution),
            "time": std::mem::offset_of!(FrameUniforms, time),
            "aspect": std::mem::offset_of!(FrameUniforms, aspect),
            "mouse": std::mem::offset_of!(FrameUniforms, mouse),
            "jitter": std::mem::offset_of!(FrameUniforms, jitter),
            // The live options: one f32 for each key that `reaches: Uniform`,
            // in the option table's order (tests/suite/shader_validation.rs).
            "options": std::mem::offset_of!(FrameUniforms, options),
            "optionsBytes": std::mem::size_of::<LiveUniforms>(),
        },
        // Still frames are read back into a 2D canvas as RGBA bytes, like
        // the PNGs.
        "frameFormat": webgpu_name(FRAME_FORMAT),
        "bindings": bindings,
        "textures": textures,
        "tracers": tracers,
    })
}
