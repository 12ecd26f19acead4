//! The copy of a traced frame onto the target, as the last pass of a
//! tracer whose output is a texture of its own: pixel for pixel where the
//! sizes match (the compute entry points' frame onto a target they cannot
//! write, such as the window's BGRA surface), filtered where they differ
//! (`RENDER_SCALE`: supersampled above 1, stretched below).

use super::pass::{DrawTarget, Entry, ModuleKind, Pass, Work};
use crate::render::interface::bindings::COPY_BINDINGS;

pub const COPY: Pass = Pass {
    entry: Entry::BySize { same: "fs_copy", larger: "fs_supersampled", other: "fs_stretched" },
    module: ModuleKind::Copy,
    work: Work::Draw { onto: DrawTarget::Target, marks: None },
    bindings: &COPY_BINDINGS,
};
