//! Copies a traced frame onto the target with one full-screen triangle:
//! pixel for pixel where the two have the same size (the last step of
//! `PASS = "compute"`, whose storage texture is RGBA while the window's
//! surface is BGRA, so that a texture copy cannot do it), filtered where
//! they differ (`RENDER_SCALE`). One pipeline does both
//! (`src/render/copy_pass.rs`).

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
/// top-left origin). Another size: bilinear samples at each target pixel's
/// four quarter points, averaged, so that a frame traced at twice the size
/// is box-filtered down and a smaller one is stretched smoothly.
@fragment
fn fs_copy(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    if all(vec2<f32>(textureDimensions(traced)) == copy.target_size) {
        return textureLoad(traced, vec2<u32>(position.xy), 0);
    }
    var sum = vec4<f32>(0.0);
    for (var i = 0u; i < 4u; i++) {
        let quarter = vec2<f32>(f32(i & 1u), f32(i >> 1u)) * 0.5 - 0.25;
        sum += textureSampleLevel(traced, filtered, (position.xy + quarter) / copy.target_size, 0.0);
    }
    return sum / 4.0;
}
