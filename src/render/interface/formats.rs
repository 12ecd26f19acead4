//! The texture formats of the GPU interface, and what a tracer draws onto.

/// Linear 8-bit RGBA, like the original's WebGL framebuffer, so the
/// shader's values land in a PNG unchanged: the offscreen frames, the
/// benchmark's target, and what the compute entry points write into an
/// 8-bit target (WGSL `rgba8unorm`).
pub const FRAME_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// Unclamped 32-bit floats, NaN included: the offscreen target that keeps
/// the shader's values as they are, and the frame traced at a
/// `RENDER_SCALE` other than 1 before it is filtered onto the target, so
/// that the filter averages the shader's values as a pixel's own samples
/// are averaged and the frame is rounded to 8 bits once, on the target
/// (half floats rounded a tenth of the pixels by a level first;
/// docs/tradeoff.md).
pub const FLOAT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;

/// What adaptive antialiasing's probe pass writes and its resolve reads:
/// colour bits and the path word.
pub const PROBE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Uint;

/// The fragment form's marks: 0 for a settled quad of pixels, else which of
/// its pixels need the full path, in fifteenths (`MARK_STEPS` in the
/// shader), exact in 16 bits.
pub const MARK_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth16Unorm;

/// The formats the compute entry points can write as storage textures.
pub const COMPUTE_WRITES: [wgpu::TextureFormat; 2] = [FRAME_FORMAT, FLOAT_FORMAT];

/// WebGPU's name of a format the interface uses, which is also WGSL's name
/// of it as a storage texture's texel format.
pub fn webgpu_name(format: wgpu::TextureFormat) -> &'static str {
    match format {
        wgpu::TextureFormat::Rgba8Unorm => "rgba8unorm",
        wgpu::TextureFormat::Rgba32Float => "rgba32float",
        wgpu::TextureFormat::Rgba32Uint => "rgba32uint",
        wgpu::TextureFormat::Depth16Unorm => "depth16unorm",
        other => unreachable!("the interface uses no {other:?}"),
    }
}

/// What a renderer draws onto: the format, and whether the target may be
/// bound as a storage texture. The compute entry points write such a
/// target of a format they write directly; any other target gets its frame
/// through the copy pass.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Target {
    pub format: wgpu::TextureFormat,
    pub storage: bool,
}

impl Target {
    /// A target drawn into as a render attachment only (a window's surface).
    pub fn attachment(format: wgpu::TextureFormat) -> Self {
        Self { format, storage: false }
    }

    /// A target with `STORAGE_BINDING` usage as well.
    pub fn storage(format: wgpu::TextureFormat) -> Self {
        Self { format, storage: true }
    }

    /// `base` with `STORAGE_BINDING` added for a storage target: the usage
    /// its texture must be made with.
    pub fn usage(self, base: wgpu::TextureUsages) -> wgpu::TextureUsages {
        if self.storage {
            base | wgpu::TextureUsages::STORAGE_BINDING
        } else {
            base
        }
    }

    /// Whether the compute entry points can write it as it is: a storage
    /// texture of a format they write.
    pub fn takes_compute_writes(self) -> bool {
        self.storage && COMPUTE_WRITES.contains(&self.format)
    }

    /// Whether it holds 32-bit floats: the shader's values unrounded.
    pub fn holds_floats(self) -> bool {
        self.format.block_copy_size(None).is_some_and(|bytes| bytes > 8)
    }
}
