//! Progressive accumulation: the accuracy end of the trade.
//!
//! Renders the same frame again and again with every sample shifted by a
//! different sub-pixel offset, and averages the linear results in f64. The
//! offsets follow the Halton (2, 3) sequence, so any prefix of it covers the
//! pixel evenly and the result is the same every run; the first offset is
//! (0, 0), so one frame is exactly the ordinary frame. As frames are added the
//! image converges to the pixel-box average the reference's many-sample
//! renders approach.

use super::interface::formats::FLOAT_FORMAT;
use super::offscreen::{OffscreenError, OffscreenRenderer};
use super::pixels::linear_to_rgba8;
use super::shader::source::WgslSource;
use crate::config::Options;
use crate::gpu::Gpu;

/// The `index`-th element of the van der Corput sequence in `base`.
fn radical_inverse(mut index: u32, base: u32) -> f64 {
    let mut inverse = 0.0;
    let mut scale = 1.0 / f64::from(base);
    while index > 0 {
        inverse += f64::from(index % base) * scale;
        index /= base;
        scale /= f64::from(base);
    }
    inverse
}

/// Sub-pixel offset of accumulated frame `index`, in [−0.5, 0.5)²; frame 0
/// is not shifted.
pub fn jitter_offset(index: u32) -> [f32; 2] {
    // Halton points from index 1 on: (1/2, 1/3), (1/4, 2/3), … moved so
    // that the first lands on the centre: x − 1/2, and y − 1/3 wrapped into
    // [−0.5, 0.5) (a constant shift keeps the sequence as even as it was).
    let x = radical_inverse(index + 1, 2) - 0.5;
    let y = radical_inverse(index + 1, 3) - 1.0 / 3.0;
    [x as f32, (y - (y + 0.5).floor()) as f32]
}

/// A running average of jittered frames of one instant.
pub struct Accumulator {
    renderer: OffscreenRenderer,
    sum: Vec<[f64; 3]>,
    frames: u32,
}

impl Accumulator {
    /// Frames of `source` at `size`; none added yet.
    pub fn new(gpu: &Gpu, options: &Options, size: (u32, u32), source: &WgslSource) -> Result<Self, OffscreenError> {
        let renderer = OffscreenRenderer::with_shader(gpu, options, size, FLOAT_FORMAT, source)?;
        Ok(Self { renderer, sum: vec![[0.0; 3]; (size.0 * size.1) as usize], frames: 0 })
    }

    /// Frames averaged so far.
    pub fn frames(&self) -> u32 {
        self.frames
    }

    /// Renders the next jittered frame and adds it to the average.
    pub fn add_frame(&mut self, gpu: &Gpu, time: f64, mouse: [f32; 4]) -> Result<(), OffscreenError> {
        let pixels = self.renderer.render_linear_jittered(gpu, time, mouse, jitter_offset(self.frames))?;
        for (total, pixel) in self.sum.iter_mut().zip(&pixels) {
            for channel in 0..3 {
                total[channel] += f64::from(pixel[channel]);
            }
        }
        self.frames += 1;
        Ok(())
    }

    /// The average so far, as a UNORM target would store it.
    pub fn image(&self) -> image::RgbaImage {
        let count = f64::from(self.frames.max(1));
        linear_to_rgba8(self.renderer.size(), self.sum.iter().map(|total| total.map(|channel| channel / count)))
    }
}

/// Renders `frames` jittered frames of one instant of `source` and averages
/// them; `progress` is called after each frame with the number done.
#[allow(clippy::too_many_arguments)] // One instant, fully described.
pub fn accumulate(
    gpu: &Gpu,
    options: &Options,
    source: &WgslSource,
    size: (u32, u32),
    time: f64,
    mouse: [f32; 4],
    frames: u32,
    mut progress: impl FnMut(u32),
) -> Result<image::RgbaImage, OffscreenError> {
    let mut accumulator = Accumulator::new(gpu, options, size, source)?;
    for _ in 0..frames.max(1) {
        accumulator.add_frame(gpu, time, mouse)?;
        progress(accumulator.frames());
    }
    Ok(accumulator.image())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_offset_is_the_pixel_centre_and_all_stay_inside_the_pixel() {
        assert_eq!(jitter_offset(0), [0.0, 0.0]);
        for index in 0..1000 {
            let [x, y] = jitter_offset(index);
            assert!((-0.5..0.5).contains(&x) && (-0.5..0.5).contains(&y), "{index}: {x}, {y}");
        }
    }

    #[test]
    fn offsets_cover_the_pixel_evenly() {
        // Each quarter of the pixel gets a quarter of the first 256 offsets, give or take.
        let mut quarters = [0; 4];
        for index in 0..256 {
            let [x, y] = jitter_offset(index);
            quarters[usize::from(x >= 0.0) + 2 * usize::from(y >= 0.0)] += 1;
        }
        assert!(quarters.iter().all(|&count| (60..=68).contains(&count)), "{quarters:?}");
    }
}
