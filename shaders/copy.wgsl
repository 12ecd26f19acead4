//! Copies a traced frame onto the target, by one full-screen triangle or
//! from compute: pixel for pixel where the two have the same size (the last
//! step of `PASS = "compute"` where the target is no storage texture it can
//! write: the window's BGRA surface, so that a texture copy cannot do it
//! either), filtered where they differ (`RENDER_SCALE`, from 32-bit floats).
//!
//! The filters load the traced pixels and weigh them here, in f32, rather
//! than through a sampler: 32-bit float textures filter only where an
//! adapter offers it (WebGPU's `float32-filterable`), and half floats,
//! which filter everywhere, round a colour by up to a sixteenth of an 8-bit
//! level, enough to move pixels by a level on the target, which FLIP
//! counts (docs/tradeoff.md).

struct CopyUniforms {
    /// The target's size in pixels.
    target_size: vec2<f32>,
    padding: vec2<f32>,
}

@vertex
fn vs_main(@builtin(vertex_index) vertex_index: u32) -> @builtin(position) vec4<f32> {
    let corner = vec2<f32>(f32((vertex_index << 1u) & 2u), f32(vertex_index & 2u));
    return vec4<f32>(corner * 2.0 - 1.0, 0.0, 1.0);
}

// Three filters, one for each relation of the two sizes, each with an
// entry point of its own in both stages, and each its own pipeline (the
// host picks by the sizes): on a CPU adapter the code of a branch not
// taken still costs (docs/speed.md). The fragment entry points draw onto a
// render attachment; the compute ones write a storage target, for adapters
// that run fragment work far slower than compute. Both take the pixel's
// centre in the target's pixels (origin top-left) and give the same bytes.

/// The same size: the traced pixel as it is (both textures have the same
/// top-left origin).
fn copied(centre: vec2<f32>) -> vec4<f32> {
    return textureLoad(traced, vec2<u32>(centre), 0);
}

/// Traced larger (`RENDER_SCALE` above 1): the traced pixels this pixel
/// overlaps, each weighted by the share of this pixel it covers
/// (`overlaps`), so that the mean is centred on the pixel at every scale,
/// not only at whole ones: at 2 exactly the four inside it, which is how
/// the shader averages a pixel's own samples, and between 1 and 2 two or
/// three a side.
fn supersampled(centre: vec2<f32>) -> vec4<f32> {
    let traced_size = vec2<f32>(textureDimensions(traced));
    let ratio = traced_size / copy.target_size;
    // This pixel spans [pixel × ratio, (pixel + 1) × ratio) in traced
    // pixels; traced pixel i spans [i, i + 1).
    let low = floor(centre) * ratio;
    let high = min(low + ratio, traced_size);
    let first = floor(low);
    let sum = weighted_sum(vec2<i32>(first), overlaps(first.x, low.x, high.x), overlaps(first.y, low.y, high.y));
    return sum / ((high.x - low.x) * (high.y - low.y));
}

/// Traced smaller (or smaller along one side): the mean of bilinear samples
/// at the pixel's four quarter points, as a sampler would take them, so
/// that a frame traced at a fraction of the size is stretched smoothly.
/// The mean is separable: along each side, the mean of the two points'
/// bilinear weights (`tents`).
fn stretched(centre: vec2<f32>) -> vec4<f32> {
    let traced_size = vec2<f32>(textureDimensions(traced));
    let ratio = traced_size / copy.target_size;
    // The quarter points in traced pixels (pixel i's centre at i + 0.5):
    // half a pixel of the target apart, so at most one traced pixel along a
    // side traced up to twice as large, and they meet three pixels a side.
    let near = (centre - 0.25) * ratio;
    let far = (centre + 0.25) * ratio;
    let first = floor(near - 0.5);
    let x = 0.5 * (tents(first.x, near.x) + tents(first.x, far.x));
    let y = 0.5 * (tents(first.y, near.y) + tents(first.y, far.y));
    return weighted_sum(vec2<i32>(first), x, y);
}

@fragment
fn fs_copy(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    return copied(position.xy);
}

@fragment
fn fs_supersampled(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    return supersampled(position.xy);
}

@fragment
fn fs_stretched(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    return stretched(position.xy);
}

/// Whether the compute pixel `id` lies on the target.
fn on_target(id: vec3<u32>) -> bool {
    return all(vec2<f32>(id.xy) < copy.target_size);
}

@compute @workgroup_size(8, 8)
fn cs_copy(@builtin(global_invocation_id) id: vec3<u32>) {
    if on_target(id) {
        textureStore(copy_target, id.xy, copied(vec2<f32>(id.xy) + 0.5));
    }
}

@compute @workgroup_size(8, 8)
fn cs_supersampled(@builtin(global_invocation_id) id: vec3<u32>) {
    if on_target(id) {
        textureStore(copy_target, id.xy, supersampled(vec2<f32>(id.xy) + 0.5));
    }
}

@compute @workgroup_size(8, 8)
fn cs_stretched(@builtin(global_invocation_id) id: vec3<u32>) {
    if on_target(id) {
        textureStore(copy_target, id.xy, stretched(vec2<f32>(id.xy) + 0.5));
    }
}

/// The 3 × 3 traced pixels from `first`, the one at (i, j) weighted by
/// x[i] · y[j], summed; a pixel beyond the frame's edge reads the edge's (a
/// sampler's clamp to the edge). Both filters meet at most three traced
/// pixels a side at the scales allowed (0.25 to 2), and load all nine, with
/// weight 0 where they meet fewer: a loop that stopped early would run as
/// long as the longest in a SIMD lane group.
fn weighted_sum(first: vec2<i32>, x: vec3<f32>, y: vec3<f32>) -> vec4<f32> {
    let last = vec2<i32>(textureDimensions(traced)) - 1;
    var sum = vec4<f32>(0.0);
    for (var j = 0; j < 3; j++) {
        for (var i = 0; i < 3; i++) {
            let at = clamp(first + vec2<i32>(i, j), vec2<i32>(0), last);
            let weight = x[i] * y[j];
            // Not multiplied where the weight is 0: 0 · NaN would carry a
            // broken traced pixel (a --shader's) into its neighbours.
            sum += select(vec4<f32>(0.0), textureLoad(traced, at, 0) * weight, weight > 0.0);
        }
    }
    return sum;
}

/// Along one side, how much of the traced pixels `first`, `first` + 1 and
/// `first` + 2 lies in [low, high).
fn overlaps(first: f32, low: f32, high: f32) -> vec3<f32> {
    let starts = vec3<f32>(first, first + 1.0, first + 2.0);
    return max(min(starts + 1.0, vec3<f32>(high)) - max(starts, vec3<f32>(low)), vec3<f32>(0.0));
}

/// Along one side, the bilinear weights of a sample at `at` (in traced
/// pixels) on the traced pixels `first`, `first` + 1 and `first` + 2.
fn tents(first: f32, at: f32) -> vec3<f32> {
    let centres = vec3<f32>(first, first + 1.0, first + 2.0) + 0.5;
    return max(vec3<f32>(1.0) - abs(centres - at), vec3<f32>(0.0));
}
