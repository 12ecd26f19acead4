//! Copies a traced frame onto the target with one full-screen triangle:
//! pixel for pixel where the two have the same size (the last step of
//! `PASS = "compute"` where the target is no storage texture it can write:
//! the window's BGRA surface, so that a texture copy cannot do it either),
//! filtered where they differ (`RENDER_SCALE`, from half floats). One
//! pipeline does both (`src/render/copy_pass.rs`).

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

/// The same size: the traced pixel as it is (both textures have the same
/// top-left origin). Larger (`RENDER_SCALE` above 1): the mean of the traced
/// pixels whose centres lie inside this pixel, one to four of them up to a
/// scale of 2, which is how the shader averages a pixel's own samples, so
/// the scale is a supersampling as fine as it is continuous and blurs
/// nothing. Smaller: bilinear samples at the pixel's four quarter points,
/// averaged, so that a frame traced at a fraction of the size is stretched
/// smoothly.
@fragment
fn fs_copy(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let traced_size = vec2<f32>(textureDimensions(traced));
    if all(traced_size == copy.target_size) {
        return textureLoad(traced, vec2<u32>(position.xy), 0);
    }
    let ratio = traced_size / copy.target_size;
    if all(ratio > vec2<f32>(1.0)) {
        // Traced pixel i has its centre at i + 0.5, inside this pixel when
        // pixel × ratio ≤ i + 0.5 < (pixel + 1) × ratio.
        let pixel = floor(position.xy);
        let first = vec2<i32>(ceil(pixel * ratio - 0.5));
        let end = min(vec2<i32>(ceil((pixel + 1.0) * ratio - 0.5)), vec2<i32>(traced_size));
        var sum = vec4<f32>(0.0);
        for (var y = first.y; y < end.y; y++) {
            for (var x = first.x; x < end.x; x++) {
                sum += textureLoad(traced, vec2<i32>(x, y), 0);
            }
        }
        let count = f32(max((end.x - first.x) * (end.y - first.y), 1));
        return sum / count;
    }
    var sum = vec4<f32>(0.0);
    for (var i = 0u; i < 4u; i++) {
        let quarter = vec2<f32>(f32(i & 1u), f32(i >> 1u)) * 0.5 - 0.25;
        sum += textureSampleLevel(traced, filtered, (position.xy + quarter) / copy.target_size, 0.0);
    }
    return sum / 4.0;
}
