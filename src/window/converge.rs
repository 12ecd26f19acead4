//! C while paused: jittered frames of the paused instant averaged on
//! screen, converging towards the many-sample reference; the same average
//! `spheres render --accumulate 64` writes. Any change (resume, drag,
//! option) ends it.

use crate::config::Options;
use crate::gpu::Gpu;
use crate::render::{Accumulator, FrameInputs, OffscreenError, WgslSource};

/// Jittered frames the C key averages before it holds still.
pub const CONVERGE_FRAMES: u32 = 64;

/// The average being built, with the inputs and options it belongs to.
pub struct Converging {
    accumulator: Accumulator,
    inputs: FrameInputs,
    options: Options,
}

impl Converging {
    /// Starts averaging frames of `inputs` drawn by `shader`.
    pub fn start(
        gpu: &Gpu,
        options: &Options,
        inputs: FrameInputs,
        shader: &WgslSource,
    ) -> Result<Self, OffscreenError> {
        let accumulator = Accumulator::new(gpu, options, inputs.size, shader)?;
        Ok(Self { accumulator, inputs, options: *options })
    }

    /// Frames averaged so far.
    pub fn frames(&self) -> u32 {
        self.accumulator.frames()
    }

    /// Whether the window still shows what is being averaged.
    pub fn belongs_to(&self, inputs: &FrameInputs, options: &Options) -> bool {
        self.inputs == *inputs && self.options == *options
    }

    /// Adds a frame (until there are [`CONVERGE_FRAMES`]) and copies the
    /// average into `frame`, a surface texture of `format` that accepts copies.
    pub fn show(
        &mut self,
        gpu: &Gpu,
        frame: &wgpu::Texture,
        format: wgpu::TextureFormat,
    ) -> Result<(), OffscreenError> {
        if self.accumulator.frames() < CONVERGE_FRAMES {
            self.accumulator.add_frame(gpu, self.inputs.time, self.inputs.mouse)?;
        }
        let mut bytes = self.accumulator.image().into_raw();
        if matches!(format.remove_srgb_suffix(), wgpu::TextureFormat::Bgra8Unorm) {
            for pixel in bytes.chunks_exact_mut(4) {
                pixel.swap(0, 2);
            }
        }
        let (width, height) = self.inputs.size;
        gpu.queue.write_texture(
            frame.as_image_copy(),
            &bytes,
            wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(width * 4), rows_per_image: Some(height) },
            wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
        );
        Ok(())
    }
}
