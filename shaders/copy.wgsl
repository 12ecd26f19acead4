//! Copies a traced frame onto the target with one full-screen triangle:
//! pixel for pixel where the two have the same size (the last step of
//! `PASS = "compute"` where the target is no storage texture it can write:
//! the window's BGRA surface, so that a texture copy cannot do it either),
//! filtered where they differ (`RENDER_SCALE`, from half floats).

@group(0) @binding(0) var traced: texture_2d<f32>;
@group(0) @binding(1) var filtered: sampler;

struct CopyUniforms {
    /// The target's size in pixels.
    target_size: vec2<f32>,
    padding: vec2<f32>,
}

@group(0) @binding(2) var<uniform> copy: CopyUniforms;

@vertex
fn vs_main(@builtin(vertex_index) vertex_index: u32) -> @builtin(position) vec4<f32> {
    let corner = vec2<f32>(f32((vertex_index << 1u) & 2u), f32(vertex_index & 2u));
    return vec4<f32>(corner * 2.0 - 1.0, 0.0, 1.0);
}

// Three entry points, one for each relation of the two sizes, each its own
// pipeline (`src/render/copy_pass.rs` picks by the sizes): on a CPU adapter
// the code of a branch not taken still costs (lavapipe ran the stretching
// copy at 17 to 19.5 ms at 1000×563 in one shader with the supersampling
// one beside it, 11 ms without).

/// The same size: the traced pixel as it is (both textures have the same
/// top-left origin).
@fragment
fn fs_copy(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    return textureLoad(traced, vec2<u32>(position.xy), 0);
}

/// Traced larger (`RENDER_SCALE` above 1): the traced pixels this pixel
/// overlaps, each weighted by the share of this pixel it covers
/// (`overlap`), so that the mean is centred on the pixel at every scale, not
/// only at whole ones: at 2 exactly the four inside it, which is how the
/// shader averages a pixel's own samples, and between 1 and 2 two or three a
/// side, read as two bilinear samples a side (`area_taps`).
@fragment
fn fs_supersampled(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let traced_size = vec2<f32>(textureDimensions(traced));
    let ratio = traced_size / copy.target_size;
    // This pixel spans [pixel × ratio, (pixel + 1) × ratio) in traced
    // pixels; traced pixel i spans [i, i + 1).
    let low = floor(position.xy) * ratio;
    let high = min(low + ratio, traced_size);
    let x = area_taps(low.x, high.x);
    let y = area_taps(low.y, high.y);
    var sum = vec4<f32>(0.0);
    for (var i = 0u; i < 4u; i++) {
        let tap_x = select(x.xy, x.zw, (i & 1u) == 1u);
        let tap_y = select(y.xy, y.zw, (i & 2u) == 2u);
        let at = vec2<f32>(tap_x.x, tap_y.x) / traced_size;
        sum += textureSampleLevel(traced, filtered, at, 0.0) * (tap_x.y * tap_y.y);
    }
    return sum / ((high.x - low.x) * (high.y - low.y));
}

/// Traced smaller (or smaller along one side): bilinear samples at the
/// pixel's four quarter points, averaged, so that a frame traced at a
/// fraction of the size is stretched smoothly.
@fragment
fn fs_stretched(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    var sum = vec4<f32>(0.0);
    for (var i = 0u; i < 4u; i++) {
        let quarter = vec2<f32>(f32(i & 1u), f32(i >> 1u)) * 0.5 - 0.25;
        sum += textureSampleLevel(traced, filtered, (position.xy + quarter) / copy.target_size, 0.0);
    }
    return sum / 4.0;
}

/// Along one axis, the span [low, high) of at most two traced pixels
/// (`RENDER_SCALE` up to 2) meets three of them at most, from the one at
/// `floor(low)`, with the weights w0, w1, w2 their overlaps give; w1 is
/// never 0, since the span is longer than a pixel. Two bilinear samples
/// read the same weighted sum, with fixed work where a loop over the
/// pixels met would run as long as the longest in a SIMD lane group: one
/// between the first two centres carrying w0 and half of w1, one between
/// the last two carrying the other half and w2. Returns each one's
/// position (in traced pixels) and weight: (position, weight, position,
/// weight).
fn area_taps(low: f32, high: f32) -> vec4<f32> {
    let first = floor(low);
    let w0 = overlap(first, low, high);
    let w1 = overlap(first + 1.0, low, high);
    let w2 = overlap(first + 2.0, low, high);
    let a = w0 + 0.5 * w1;
    let b = 0.5 * w1 + w2;
    return vec4<f32>(first + 0.5 + 0.5 * w1 / a, a, first + 1.5 + w2 / b, b);
}

/// How much of the traced pixel [i, i + 1) lies in [low, high).
fn overlap(i: f32, low: f32, high: f32) -> f32 {
    return max(min(i + 1.0, high) - max(i, low), 0.0);
}
