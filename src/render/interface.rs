//! The raytracer's GPU interface, named once: the bindings of group 0 (slot
//! and the shader's variable), the formats of the textures between passes,
//! the uniform block's layout, and the passes of the fragment tracers.
//!
//! The Rust tracers build from these; the browser page reads them from its
//! `site.json` ([`page_interface`], written by `spheres export-web`) instead
//! of restating them; `tests/suite/shader_validation.rs` checks them against naga's
//! reflection of the shader.

use super::shader;
use super::{FrameUniforms, LiveUniforms};

/// One resource of bind group 0: its slot and the shader variable there.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Binding {
    pub slot: u32,
    /// The `var` at `@binding(slot)` in the shader.
    pub variable: &'static str,
}

/// The frame's uniforms ([`FrameUniforms`]), read by every pass.
pub const FRAME_UNIFORMS: Binding = Binding { slot: 0, variable: "frame" };
/// What the compute entry points write: the frame, [`COMPUTE_FORMAT`].
pub const COMPUTE_TARGET: Binding = Binding { slot: 1, variable: "compute_target" };
/// Adaptive antialiasing's probes, [`PROBE_FORMAT`], read by the resolve.
pub const PROBES: Binding = Binding { slot: 2, variable: "probes" };
/// The probes as the compute form's probe pass writes them.
pub const PROBE_TARGET: Binding = Binding { slot: 3, variable: "probe_target" };
/// The compute form's list of pixels for the full path, as its listing
/// writes it (and the indirect dispatch's arguments).
pub const FULL_PATH_LIST: Binding = Binding { slot: 4, variable: "full_path" };
/// The same list as the compute form's full path reads it.
pub const LISTED_PIXELS: Binding = Binding { slot: 5, variable: "listed" };
/// The fragment form's marks, [`MARK_FORMAT`], as the full path reads them.
pub const MARKS: Binding = Binding { slot: 6, variable: "marks" };

/// Every binding of the raytracer.
pub const BINDINGS: [Binding; 7] =
    [FRAME_UNIFORMS, COMPUTE_TARGET, PROBES, PROBE_TARGET, FULL_PATH_LIST, LISTED_PIXELS, MARKS];

/// The storage format the compute entry points write (WGSL `rgba8unorm`).
pub const COMPUTE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// What a frame traced at a `RENDER_SCALE` other than 1 is drawn into
/// before it is filtered onto the target: unclamped 32-bit floats, so that
/// the filter averages the shader's values as a pixel's own samples are
/// averaged (a white wall's highlights above 1 included) and the frame is
/// rounded to 8 bits once, on the target. Half floats rounded the colours
/// first, by enough to move a tenth of the pixels by a level
/// (`shaders/copy.wgsl`).
pub const SCALED_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;

/// The WGSL name of a storage format the compute entry points can write:
/// [`COMPUTE_FORMAT`], as the shader declares `compute_target`, or
/// [`SCALED_FORMAT`], which the module is built with instead where a
/// scaled frame is traced by compute.
pub fn compute_storage_name(format: wgpu::TextureFormat) -> Option<&'static str> {
    match format {
        COMPUTE_FORMAT => Some("rgba8unorm"),
        SCALED_FORMAT => Some("rgba32float"),
        _ => None,
    }
}

/// What adaptive antialiasing's probe pass writes and its resolve reads:
/// colour bits and the path word.
pub const PROBE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Uint;

/// The fragment form's marks: 0 for a settled quad of pixels, else which of
/// its pixels need the full path, in fifteenths (`MARK_STEPS` in the
/// shader), exact in 16 bits.
pub const MARK_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth16Unorm;

/// Where a full-screen pass draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PassTarget {
    /// The probe texture ([`PROBE_FORMAT`]).
    Probes,
    /// The frame: the caller's target.
    Frame,
}

/// What a full-screen pass does with the marks' depth buffer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MarksUse {
    /// Clears it to 1 and writes every pixel's mark (depth test always).
    Written,
    /// Tests against it, read-only: the pass runs where its depth 0 is
    /// less than the mark, loading the frame drawn before.
    Kept,
}

/// One full-screen pass of a fragment tracer: `vs_main`, then `entry`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FragmentPass {
    pub entry: &'static str,
    pub target: PassTarget,
    pub marks: Option<MarksUse>,
    /// The bindings it reads besides [`FRAME_UNIFORMS`].
    pub reads: &'static [Binding],
}

/// The grid's (and one sample's) one pass.
pub const GRID_PASSES: [FragmentPass; 1] =
    [FragmentPass { entry: shader::FRAGMENT_ENTRY, target: PassTarget::Frame, marks: None, reads: &[] }];

/// Adaptive antialiasing's three passes: the probes, the cheap half that
/// marks the quads it cannot settle, and the full path where the marks let
/// it through (see `super::adaptive`).
pub const ADAPTIVE_PASSES: [FragmentPass; 3] = [
    FragmentPass { entry: shader::PROBE_ENTRY, target: PassTarget::Probes, marks: None, reads: &[] },
    FragmentPass {
        entry: shader::RESOLVE_EASY_ENTRY,
        target: PassTarget::Frame,
        marks: Some(MarksUse::Written),
        reads: &[PROBES],
    },
    FragmentPass {
        entry: shader::RESOLVE_FULL_ENTRY,
        target: PassTarget::Frame,
        marks: Some(MarksUse::Kept),
        reads: &[PROBES, MARKS],
    },
];

/// WebGPU's name of a format the interface uses.
pub fn webgpu_format_name(format: wgpu::TextureFormat) -> &'static str {
    match format {
        wgpu::TextureFormat::Rgba8Unorm => "rgba8unorm",
        wgpu::TextureFormat::Rgba32Uint => "rgba32uint",
        wgpu::TextureFormat::Depth16Unorm => "depth16unorm",
        other => unreachable!("the interface uses no {other:?}"),
    }
}

/// One list of fragment passes as the browser page reads it: each with its
/// entry, target, use of the marks, and the slots of what it reads with
/// what each slot holds.
fn page_passes(passes: &[FragmentPass]) -> serde_json::Value {
    let resource = |binding: &Binding| match *binding {
        PROBES => "probes",
        MARKS => "marks",
        other => unreachable!("no fragment pass reads {other:?}"),
    };
    passes
        .iter()
        .map(|pass| {
            serde_json::json!({
                "entry": pass.entry,
                "target": match pass.target { PassTarget::Probes => "probes", PassTarget::Frame => "frame" },
                "marks": pass.marks.map(|marks| match marks { MarksUse::Written => "written", MarksUse::Kept => "kept" }),
                "reads": pass.reads.iter().map(|binding| serde_json::json!({
                    "slot": binding.slot,
                    "resource": resource(binding),
                })).collect::<Vec<_>>(),
            })
        })
        .collect()
}

/// What the browser page needs to drive the shader's fragment passes: the
/// vertex entry, the uniform block's size and field offsets in bytes, the
/// formats, and the passes of each tracer (`grid`: the grid's one, also for
/// one sample; `adaptive`: adaptive antialiasing's three).
pub fn page_interface() -> serde_json::Value {
    serde_json::json!({
        "vertexEntry": shader::VERTEX_ENTRY,
        "uniformSlot": FRAME_UNIFORMS.slot,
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
        "formats": {
            // Still frames are read back into a 2D canvas as RGBA bytes,
            // like the PNGs.
            "frame": webgpu_format_name(super::OFFSCREEN_FORMAT),
            "probes": webgpu_format_name(PROBE_FORMAT),
            "marks": webgpu_format_name(MARK_FORMAT),
        },
        "passes": {
            "grid": page_passes(&GRID_PASSES),
            "adaptive": page_passes(&ADAPTIVE_PASSES),
        },
    })
}
