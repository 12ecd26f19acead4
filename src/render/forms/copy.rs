//! The copy of a traced frame onto the target, as the last pass of a
//! tracer whose output is a texture of its own: pixel for pixel where the
//! sizes match (the compute entry points' frame onto a target they cannot
//! write, such as the window's BGRA surface), filtered where they differ
//! (`RENDER_SCALE`: supersampled above 1, stretched below). A full-screen
//! triangle onto any target, or from compute onto a storage target of a
//! format it writes, for the adapters whose compute passes trace (a GPU's
//! fragment work there is far slower: docs/speed.md).

use super::pass::{DrawTarget, Entry, ModuleKind, Over, Pass, Work};
use crate::render::interface::bindings::{COPY_TARGET, COPY_UNIFORMS, TRACED};

/// The copy by a full-screen triangle.
pub const COPY: Pass = Pass {
    entry: Entry::BySize { same: "fs_copy", larger: "fs_supersampled", other: "fs_stretched" },
    module: ModuleKind::Copy,
    work: Work::Draw { onto: DrawTarget::Target, marks: None },
    bindings: &[TRACED, COPY_UNIFORMS],
};

/// The copy from compute, one invocation per pixel of the target.
pub const COPY_COMPUTE: Pass = Pass {
    entry: Entry::BySize { same: "cs_copy", larger: "cs_supersampled", other: "cs_stretched" },
    module: ModuleKind::Copy,
    work: Work::Dispatch(Over::TargetPixels),
    bindings: &[TRACED, COPY_UNIFORMS, COPY_TARGET],
};
