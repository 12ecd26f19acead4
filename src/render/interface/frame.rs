//! What changes from frame to frame, and the uniform block it becomes: the
//! frame's inputs and the continuous options.
//!
//! WGSL lays out a uniform struct by its own rules (a `vec4<f32>` is aligned
//! to 16 bytes, a `vec2<f32>` to 8), and a `#[repr(C)]` Rust struct by C's. The
//! two agree only when the fields are arranged in 16-byte groups with explicit
//! padding, as in [`FrameUniforms`]; the tests check its size and every
//! offset against naga's reflection of the shader so that they cannot drift.

use bytemuck::{Pod, Zeroable};

use crate::config::Options;

/// What changes from frame to frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameInputs {
    /// Shadertoy's `iTime`, in seconds.
    pub time: f64,
    /// Width and height of the frame traced, in pixels.
    pub size: (u32, u32),
    /// The picture's width over its height: `size`'s, except for a frame
    /// traced at a `RENDER_SCALE` ([`FrameInputs::traced_at`]), which keeps
    /// its target's although its rounded sides need not (1000 × 563 at
    /// 1.22 is 1220 × 687, 0.02 % wider), so that it is the target's
    /// picture, not a stretched one.
    pub aspect: f32,
    /// Shadertoy's `iMouse` in pixels, origin bottom-left.
    pub mouse: [f32; 4],
    /// Offset in pixels of every sample; (0, 0) except when accumulating.
    pub jitter: [f32; 2],
}

/// Every frame repeats after this many seconds of `iTime`, exactly.
///
/// Time enters the shader only through sin and cos: the orbit, sway and field
/// of view through sin/cos(iTime − iMouse.x / 100) (period 2π), the camera's
/// bob through cos(iTime) (2π), and the bounces through |sin(k · iTime)| for
/// k = 3, 1, 2 and 1.5, whose periods π/3, π, π/2 and 2π/3 all divide 2π.
pub const ANIMATION_PERIOD: f64 = std::f64::consts::TAU;

impl FrameInputs {
    /// An ordinary frame of the target's size: no jitter.
    pub fn new(time: f64, size: (u32, u32), mouse: [f32; 4]) -> Self {
        Self { time, size, aspect: size.0 as f32 / size.1 as f32, mouse, jitter: [0.0; 2] }
    }

    /// The same frame traced at `size` pixels: the same picture, drawn with
    /// more or fewer of them.
    pub fn traced_at(&self, size: (u32, u32)) -> Self {
        Self { size, ..*self }
    }

    /// The time handed to the shader: `time` reduced into [0, 2π) in f64.
    /// The frame is the same (see [`ANIMATION_PERIOD`]), but an f32 of at
    /// most 2π keeps 7 significant digits after the point where an f32 of
    /// 10⁷ seconds keeps none, and the shader's sin and cos are exact only
    /// for small arguments. So a demo left running for months, or
    /// `--time 10000001`, renders as precisely as second 1.
    pub fn shader_time(&self) -> f32 {
        self.time.rem_euclid(ANIMATION_PERIOD) as f32
    }

    /// The uniform block the shader reads for these inputs under `live`.
    pub fn uniforms(&self, live: &LiveUniforms) -> FrameUniforms {
        FrameUniforms {
            resolution: [self.size.0 as f32, self.size.1 as f32],
            time: self.shader_time(),
            aspect: self.aspect,
            mouse: self.mouse,
            jitter: self.jitter,
            padding_end: [0.0; 2],
            options: *live,
        }
    }
}

/// Mirrors `LiveOptions` in `shaders/raytracer/interface.wgsl`: the options that
/// `reaches: Uniform` in the option table, in its order, as the shader reads
/// them from every frame's uniforms. Changing one costs no pipeline build.
/// The tests check each field against the table and naga's reflection.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct LiveUniforms {
    pub start_fov: f32,
    pub variance_fov: f32,
    pub camera_height: f32,
    pub radius_of_camera_orbit: f32,
    pub jump_height: f32,
    pub antialiasing_threshold: f32,
    /// Rounds the block up to a multiple of 16 bytes.
    pub padding: [f32; 2],
}

impl LiveUniforms {
    /// The continuous options of `options`, rounded to f32 as the
    /// pipeline constants were.
    pub fn of(options: &Options) -> Self {
        Self {
            start_fov: options.start_fov as f32,
            variance_fov: options.variance_fov as f32,
            camera_height: options.camera_height as f32,
            radius_of_camera_orbit: options.radius_of_camera_orbit as f32,
            jump_height: options.jump_height as f32,
            antialiasing_threshold: options.antialiasing_threshold as f32,
            padding: [0.0; 2],
        }
    }
}

/// Mirrors `FrameUniforms` in `shaders/raytracer/interface.wgsl`, field for field.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct FrameUniforms {
    /// Shadertoy's `iResolution.xy`: the traced frame's size in pixels.
    pub resolution: [f32; 2],
    /// Shadertoy's `iTime`, in seconds.
    pub time: f32,
    /// [`FrameInputs::aspect`].
    pub aspect: f32,
    /// Shadertoy's `iMouse`, in pixels with the origin bottom-left.
    pub mouse: [f32; 4],
    /// Pixel offset of every sample, for accumulating jittered frames.
    pub jitter: [f32; 2],
    /// Keeps `options` on a 16-byte boundary.
    pub padding_end: [f32; 2],
    /// The continuous options.
    pub options: LiveUniforms,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_frame_traced_at_a_rounded_size_keeps_its_targets_aspect() {
        let target = FrameInputs::new(1.0, (1000, 563), [0.0; 4]);
        // RENDER_SCALE 1.22: 1220 × 687 pixels, 0.02 % wider than 1000 × 563.
        let traced = target.traced_at((1220, 687)).uniforms(&LiveUniforms::of(&Options::default()));
        assert_eq!(traced.resolution, [1220.0, 687.0]);
        assert_eq!(traced.aspect, 1000.0 / 563.0);
        assert_ne!(traced.aspect, 1220.0 / 687.0);
    }
}
