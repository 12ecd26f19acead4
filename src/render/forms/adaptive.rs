//! `ANTIALIASING_MODE = "adaptive"`: the samples only where they can change
//! the pixel, in three passes.
//!
//! Pass 1 traces every pixel's centre sample as the axis of a cone that
//! holds its sample rays, into the probes: the colour's bits, a hash of the
//! path (which sphere each bounce hit, and whether in shadow) and a flag
//! when the cone may meet an edge. Pass 2's cheap half takes the centre
//! with a curvature correction where the pixel and its eight neighbours
//! agree; its full path traces the other samples everywhere else. In
//! fragment form the cheap half marks the 2 × 2 quads of pixels it cannot
//! settle in a depth buffer, whose test lets only those through the full
//! path, which shares each quad's samples among its four pixels (or, on
//! lavapipe, each SIMD vector's among its eight: [`FullPathSharing`]). In
//! compute form the cheap half lists the pixels it cannot settle, and the
//! full path is dispatched over that list alone, so that every invocation
//! of a warp has a full pixel to trace. Both forms draw the same pixels;
//! the shader's parts explain the tests and the sharing.

use super::pass::{DrawTarget, Entry, MarksUse, ModuleKind, Over, Pass, Work};
use crate::render::interface::bindings::{
    COMPUTE_TARGET, FRAME_UNIFORMS, FULL_PATH_LIST, LISTED_PIXELS, MARKS, PROBES, PROBE_TARGET,
};

/// How the pixels of a block that the marks let through share the full
/// path's samples in the fragment form.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FullPathSharing {
    /// Within each 2 × 2 quad, through the fine derivatives
    /// (`fs_resolve_full`): on every adapter.
    Quad,
    /// Within each SIMD vector of eight lanes, through subgroup operations
    /// (`fs_resolve_full_vector` in `shaders/full_path_vector.wgsl`), which
    /// lavapipe runs a little faster (docs/adaptive.md). It counts on every
    /// lane of a vector running, which lavapipe's do.
    Vector,
}

/// The lanes the vector form needs: one for each of a pixel's eight other
/// samples.
const VECTOR_LANES: u32 = 8;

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

/// Pass 1 as a fragment pass: the centre samples into the probes.
const FRAGMENT_PROBE: Pass = Pass {
    entry: Entry::One("fs_probe"),
    module: ModuleKind::Raytracer,
    work: Work::Draw { onto: DrawTarget::Probes, marks: None },
    bindings: &[FRAME_UNIFORMS],
};

/// Pass 2's cheap half: every pixel it can settle, and the marks.
const FRAGMENT_EASY: Pass = Pass {
    entry: Entry::One("fs_resolve_easy"),
    module: ModuleKind::Raytracer,
    work: Work::Draw { onto: DrawTarget::Output, marks: Some(MarksUse::Written) },
    bindings: &[FRAME_UNIFORMS, PROBES],
};

/// The fragment form's passes, the full path shared by `sharing`.
pub const fn fragment(sharing: FullPathSharing) -> [Pass; 3] {
    let full_path = match sharing {
        FullPathSharing::Quad => "fs_resolve_full",
        FullPathSharing::Vector => "fs_resolve_full_vector",
    };
    [
        FRAGMENT_PROBE,
        FRAGMENT_EASY,
        Pass {
            entry: Entry::One(full_path),
            module: match sharing {
                FullPathSharing::Quad => ModuleKind::Raytracer,
                FullPathSharing::Vector => ModuleKind::RaytracerWithVectorFullPath,
            },
            work: Work::Draw { onto: DrawTarget::Output, marks: Some(MarksUse::Kept) },
            bindings: &[FRAME_UNIFORMS, PROBES, MARKS],
        },
    ]
}

/// The compute form's passes: the probes, the cheap half that lists the
/// rest, and the full path over the list.
pub const COMPUTE: [Pass; 3] = [
    Pass {
        entry: Entry::One("cs_probe"),
        module: ModuleKind::Raytracer,
        work: Work::Dispatch(Over::TracedPixels),
        bindings: &[FRAME_UNIFORMS, PROBE_TARGET],
    },
    Pass {
        entry: Entry::One("cs_resolve_easy"),
        module: ModuleKind::Raytracer,
        work: Work::Dispatch(Over::TracedPixels),
        bindings: &[FRAME_UNIFORMS, COMPUTE_TARGET, PROBES, FULL_PATH_LIST],
    },
    Pass {
        entry: Entry::One("cs_resolve_full"),
        module: ModuleKind::Raytracer,
        work: Work::Dispatch(Over::ListedPixels),
        bindings: &[FRAME_UNIFORMS, COMPUTE_TARGET, PROBES, LISTED_PIXELS],
    },
];
