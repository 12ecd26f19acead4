//! What a pass is, as data: its entry point, the module it comes from,
//! what it draws onto or dispatches over, and the bindings it uses. A
//! tracer is a list of these (the lists are this folder's other files);
//! one mechanism (`passes::pass_tracer`) makes the textures and buffers
//! they name, binds them and encodes the passes, so a new way of tracing
//! is a new list, not new code.

use crate::render::interface::bindings::{Binding, Resource, Stage};

/// The vertex stage of every full-screen pass, in the raytracer and in the
/// copy: one triangle over the whole target, from the vertex index alone.
pub const VERTEX_ENTRY: &str = "vs_main";

/// The shader module a pass's entry point lives in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ModuleKind {
    /// The raytracer (`shaders/raytracer/`), with its bindings appended.
    Raytracer,
    /// The raytracer with `shaders/full_path_vector.wgsl` appended, whose
    /// subgroup operations a device without them refuses.
    RaytracerWithVectorFullPath,
    /// The copy of a traced frame onto the target (`shaders/copy.wgsl`).
    Copy,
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

/// The entry point of a pass: one, or for a copy one for each relation of
/// the traced frame's size to the target's.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Entry {
    One(&'static str),
    /// Chosen each frame: the same size, larger on both sides (a
    /// supersampling), or anything else (a stretch). On a CPU adapter the
    /// code of a branch not taken still costs, so each is a pipeline.
    BySize {
        same: &'static str,
        larger: &'static str,
        other: &'static str,
    },
}

impl Entry {
    /// Every entry point it may run.
    pub fn names(self) -> Vec<&'static str> {
        match self {
            Entry::One(name) => vec![name],
            Entry::BySize { same, larger, other } => vec![same, larger, other],
        }
    }
}

/// What a pass does on the GPU.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Work {
    /// One full-screen triangle, the module's `vs_main` then the entry
    /// point, drawn onto `onto` (the output, the probes, or the target),
    /// with the marks' depth buffer as `marks` says. A pass that keeps the
    /// marks loads what `onto` holds; every other clears it.
    Draw { onto: DrawTarget, marks: Option<MarksUse> },
    /// Compute invocations over `Over`.
    Dispatch(Over),
}

/// What a dispatch's invocations cover.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Over {
    /// One per traced pixel, in tiles of the entry point's
    /// `@workgroup_size` (read from the shader).
    TracedPixels,
    /// One per pixel of the target, likewise: the copy.
    TargetPixels,
    /// As many workgroups as the full-path list's header says, which the
    /// passes before it write.
    ListedPixels,
}

/// Where a full-screen pass draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DrawTarget {
    /// [`Resource::Output`]: the traced frame.
    Output,
    /// [`Resource::Probes`].
    Probes,
    /// The caller's target, at its own size: only the copy pass.
    Target,
}

/// One pass of a tracer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Pass {
    pub entry: Entry,
    pub module: ModuleKind,
    pub work: Work,
    /// Every binding it uses, in slot order.
    pub bindings: &'static [Binding],
}

impl Pass {
    pub fn stage(&self) -> Stage {
        match self.work {
            Work::Draw { .. } => Stage::Fragment,
            Work::Dispatch(_) => Stage::Compute,
        }
    }

    /// Whether it uses `resource`, as a binding or as what it draws onto.
    pub fn uses(&self, resource: Resource) -> bool {
        let drawn = match self.work {
            Work::Draw { onto: DrawTarget::Output, .. } => Some(Resource::Output),
            Work::Draw { onto: DrawTarget::Probes, .. } => Some(Resource::Probes),
            Work::Draw { marks: Some(_), .. } if resource == Resource::Marks => Some(Resource::Marks),
            _ => None,
        };
        drawn == Some(resource) || self.bindings.iter().any(|binding| binding.resource == resource)
    }

    /// The label of its pipelines and passes: the first entry point's name.
    pub fn label(&self) -> &'static str {
        self.entry.names()[0]
    }
}
