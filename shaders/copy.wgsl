//! Copies a frame that `cs_main` traced into a storage texture onto the
//! target, pixel for pixel, with one full-screen triangle: the last step of
//! `PASS = "compute"`. A texture-to-texture copy cannot do it, since the
//! window's surface is BGRA and the storage texture RGBA.

@group(0) @binding(0) var traced: texture_2d<f32>;

@vertex
fn vs_main(@builtin(vertex_index) vertex_index: u32) -> @builtin(position) vec4<f32> {
    let corner = vec2<f32>(f32((vertex_index << 1u) & 2u), f32(vertex_index & 2u));
    return vec4<f32>(corner * 2.0 - 1.0, 0.0, 1.0);
}

@fragment
fn fs_main(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    // Both textures have the same size and the same top-left origin.
    return textureLoad(traced, vec2<u32>(position.xy), 0);
}

/// `RENDER_SCALE`: the traced frame, smaller or larger than the window,
/// filtered onto it: bilinear samples at each window pixel's four quarter
/// points, averaged, so that a frame traced at twice the size is box-filtered
/// down and a smaller one is stretched smoothly.
@group(0) @binding(1) var filtered: sampler;

struct ScaleUniforms {
    /// The window's size in pixels.
    window_size: vec2<f32>,
    padding: vec2<f32>,
}

@group(0) @binding(2) var<uniform> scale: ScaleUniforms;

@fragment
fn fs_scaled(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    var sum = vec4<f32>(0.0);
    for (var i = 0u; i < 4u; i++) {
        let quarter = vec2<f32>(f32(i & 1u), f32(i >> 1u)) * 0.5 - 0.25;
        sum += textureSampleLevel(traced, filtered, (position.xy + quarter) / scale.window_size, 0.0);
    }
    return sum / 4.0;
}
