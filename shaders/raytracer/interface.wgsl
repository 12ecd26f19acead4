//! The bouncing-spheres raytracer: its interface with the host (the options
//! and the uniform block).
//!
//! A port of the Shadertoy shader documented in the seed document
//! ("Springende Sphären"); the chapter and formula numbers are the
//! document's. The raytracer is this folder's parts in the order that
//! `RAYTRACER_PARTS` in src/render/shader.rs lists them, concatenated into
//! one module (`spheres shader` prints it), to which the host appends the
//! bindings' declarations (src/render/interface/bindings.rs); naga's
//! diagnostics name the part and its line. Everything the host changes per
//! frame arrives in `frame`
//! (resolution, time, mouse), and so do the continuous options (field of
//! view, camera, bounce, threshold), so that dragging one rebuilds
//! nothing; the discrete options (depth, sampling, modes) are pipeline
//! constants (`override`), so the compiled shader holds only the branches
//! and loops that the configuration needs. The expressions follow the
//! original shader's order of operations where that order changes f32
//! rounding, so that frames match the original pixel for pixel away from
//! object edges.

// ---------------------------------------------------------------------------
// Options: the original's top block, set by the host as pipeline constants.
// ---------------------------------------------------------------------------

/// 9 samples per pixel on a 3×3 grid instead of 1 (chapter 9).
override ANTIALIASING_ENABLED: bool = true;
/// 0: the seed's sampling, as ANTIALIASING_ENABLED says. n ≥ 1: n × n samples
/// spread evenly over the whole pixel instead (the port's own, for trading
/// speed against accuracy beyond the seed's two settings).
override SAMPLE_GRID: u32 = 0u;
/// While ANTIALIASING_ENABLED: 0 "grid", the seed's nine samples everywhere;
/// 1 "adaptive", the centre sample first (`fs_probe`) and the other eight only
/// where they can change the pixel (`fs_resolve_easy`, `fs_resolve_full`).
override ANTIALIASING_MODE: u32 = 0u;
const ANTIALIASING_ADAPTIVE: u32 = 1u;
/// Adaptive: tint the pixels that traced all nine samples magenta.
override ANTIALIASING_DEBUG: bool = false;
/// Rays per sample: the primary ray plus up to DEPTH − 1 reflections (chapter 8).
override DEPTH: u32 = 3u;
/// The config's INTERSECTION as its index in the list of choices:
/// 0 "robust", the cancellation-free intersection (`sphere_intersect_robust`);
/// 1 "textbook", the original's quadratic (`sphere_intersect_textbook`).
override INTERSECTION: u32 = 0u;
const INTERSECTION_ROBUST: u32 = 0u;
/// Set by the host for a CPU adapter (lavapipe, SwiftShader), whose SIMD
/// runs every case of a switch whose index varies across its lanes and
/// evaluates `pow` with polynomials: there the hit sphere is carried
/// through `closest_hit` and the specular power taken by squaring, which
/// lavapipe runs faster; a GPU looks the sphere up and calls `pow`, which
/// its hardware does faster (both sides measured: docs/speed.md).
override CPU_ADAPTER: bool = false;
/// Radius of the six spheres that form the room. Their surfaces stay where the
/// seed puts them (y = 0 and 5, x = ±5, z = −5 and 15) at any radius: each
/// centre lies WALL_RADIUS behind its surface. The one continuous option
/// that stays a pipeline constant: every ray's wall tests fold it in, and as
/// a uniform it cost lavapipe measurably (docs/speed.md, "Live options").
override WALL_RADIUS: f32 = 9000.0;
/// Whether shadow rays also test the six room spheres. They cannot occlude
/// the light (see `occluder_count`) once the walls are flat enough, so the
/// host leaves this off; the tests turn it on to prove the frame unchanged.
override SHADOW_RAYS_TEST_WALLS: bool = false;

// ---------------------------------------------------------------------------
// Per-frame input, laid out in 16-byte groups (see src/render/frame.rs).
// ---------------------------------------------------------------------------

/// The original's continuous options, which the host writes into the uniform
/// block with every frame, so that changing one rebuilds nothing (the keys
/// that `reaches: Uniform` in src/config/options.rs, in the table's order).
struct LiveOptions {
    /// START_FOV: field of view in degrees, centre of its oscillation
    /// (chapter 3.3).
    start_fov: f32,
    /// VARIANCE_FOV: amplitude of the field-of-view oscillation, degrees.
    variance_fov: f32,
    /// CAMERA_HEIGHT: camera y.
    camera_height: f32,
    /// RADIUS_OF_CAMERA_ORBIT: radius of the camera's orbit around the y
    /// axis (chapter 3.5).
    radius_of_camera_orbit: f32,
    /// JUMP_HEIGHT: bounce amplitude of the four spheres (chapter 10).
    jump_height: f32,
    /// ANTIALIASING_THRESHOLD, adaptive: how many 8-bit levels the centre
    /// samples of a pixel's 3×3 neighbourhood may differ by, per channel, for
    /// it to take the centre sample with a curvature correction instead of
    /// all nine (or a third of it for what that correction leaves out; see
    /// `resolve_easy`).
    antialiasing_threshold: f32,
    /// Rounds the block up to a multiple of 16 bytes.
    padding: vec2<f32>,
}

struct FrameUniforms {
    /// iResolution.xy: the traced frame's size in pixels (the target's, or
    /// the target's at RENDER_SCALE, each side rounded).
    resolution: vec2<f32>,
    /// iTime in seconds.
    time: f32,
    /// The picture's width over its height: the target's, which a frame
    /// traced at RENDER_SCALE keeps although its rounded sides need not
    /// (iResolution.x / iResolution.y in the original).
    aspect: f32,
    /// iMouse: xy the drag position, zw where it began (Shadertoy's semantics).
    mouse: vec4<f32>,
    /// Offset in pixels added to every sample of the frame: (0, 0) except
    /// when frames are accumulated, which jitter it over the pixel.
    jitter: vec2<f32>,
    /// Keeps `options` on a 16-byte boundary.
    padding_end: vec2<f32>,
    /// The continuous options.
    options: LiveOptions,
}
