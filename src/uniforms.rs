//! The per-frame uniform block: what the host changes every frame.
//!
//! WGSL lays out a uniform struct by its own rules (a `vec4<f32>` is aligned
//! to 16 bytes, a `vec2<f32>` to 8), and a `#[repr(C)]` Rust struct by C's. The
//! two agree only when the fields are arranged in 16-byte groups with explicit
//! padding, as below; `tests/shader_validation.rs` checks the size and every
//! offset against naga's reflection of the shader so that they cannot drift.

use bytemuck::{Pod, Zeroable};

/// Mirrors `FrameUniforms` in `shaders/raytracer.wgsl`, field for field.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct FrameUniforms {
    /// Shadertoy's `iResolution.xy`: the target's size in pixels.
    pub resolution: [f32; 2],
    /// Shadertoy's `iTime`, in seconds.
    pub time: f32,
    /// Keeps `mouse` on a 16-byte boundary.
    pub padding: f32,
    /// Shadertoy's `iMouse`, in pixels with the origin bottom-left.
    pub mouse: [f32; 4],
    /// Pixel offset of every sample, for accumulating jittered frames.
    pub jitter: [f32; 2],
    /// Rounds the block up to a multiple of 16 bytes.
    pub padding_end: [f32; 2],
}

impl FrameUniforms {
    /// A uniform buffer sized for one block, written each frame.
    pub fn create_buffer(device: &wgpu::Device, label: &str) -> wgpu::Buffer {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size: std::mem::size_of::<Self>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    }
}
