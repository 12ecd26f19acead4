//! Every sample of every pixel in one pass: the seed's grid, one sample, or
//! `SAMPLE_GRID`'s n × n, as the pipeline constants say; as the product's
//! full-screen fragment pass, or from a compute entry point for adapters
//! that run compute far faster (both draw the same pixels).

use super::pass::{DrawTarget, Entry, ModuleKind, Over, Pass, Work};
use crate::render::interface::bindings::{COMPUTE_TARGET, FRAME_UNIFORMS};

/// `fs_main` over one full-screen triangle.
pub const FRAGMENT: [Pass; 1] = [Pass {
    entry: Entry::One("fs_main"),
    module: ModuleKind::Raytracer,
    work: Work::Draw { onto: DrawTarget::Output, marks: None },
    bindings: &[FRAME_UNIFORMS],
}];

/// `cs_main`, one invocation per pixel, writing the output as a storage
/// texture.
pub const COMPUTE: [Pass; 1] = [Pass {
    entry: Entry::One("cs_main"),
    module: ModuleKind::Raytracer,
    work: Work::Dispatch(Over::TracedPixels),
    bindings: &[FRAME_UNIFORMS, COMPUTE_TARGET],
}];
