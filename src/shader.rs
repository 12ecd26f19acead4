//! Where the WGSL lives: one file, compiled into the binary.
//!
//! The window, the offscreen path and the tests all take the shader from
//! here, so there is exactly one copy of it.

/// Path of the raytracer relative to the repository root, for messages.
pub const RAYTRACER_PATH: &str = "shaders/raytracer.wgsl";

/// The raytracer's source, embedded at build time.
pub const RAYTRACER_WGSL: &str = include_str!("../shaders/raytracer.wgsl");

/// Vertex and fragment entry points of the full-screen pass.
pub const VERTEX_ENTRY: &str = "vs_main";
pub const FRAGMENT_ENTRY: &str = "fs_main";

/// The compute entry point that traces the same pixels, for benchmarks.
pub const COMPUTE_ENTRY: &str = "cs_main";

/// Side of the compute entry point's square workgroup, as in `@workgroup_size`.
pub const COMPUTE_WORKGROUP_SIDE: u32 = 8;
