//! Comparing two frames: NVIDIA FLIP plus plain per-pixel counts.
//!
//! FLIP (through `nv-flip`) weighs differences the way a viewer sees them;
//! the pixel counts say how many pixels differ at all and by how much, which
//! FLIP's mean can hide when a few pixels differ a lot. The golden tests and
//! the comparison with the reference renderer use both.

use image::RgbaImage;

/// How far apart two frames of the same size are.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Difference {
    /// Mean FLIP error over all pixels, 0 (identical) to 1.
    pub flip_mean: f32,
    /// 99th percentile of the FLIP error.
    pub flip_p99: f32,
    /// Fraction of pixels where some channel differs by more than `tolerance` levels.
    pub differing_fraction: f64,
    /// The tolerance `differing_fraction` was counted with, in 8-bit levels.
    pub tolerance: u8,
    /// Largest difference of any channel, in 8-bit levels.
    pub max_level_difference: u8,
}

impl std::fmt::Display for Difference {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "FLIP mean {:.5}, FLIP p99 {:.4}, {:.3} % of pixels off by more than {} levels, max {} levels",
            self.flip_mean,
            self.flip_p99,
            self.differing_fraction * 100.0,
            self.tolerance,
            self.max_level_difference
        )
    }
}

/// Compares `actual` with `expected`; both must have the same size.
/// Alpha is ignored: the renderer always writes 1.
pub fn compare(expected: &RgbaImage, actual: &RgbaImage, tolerance: u8) -> Difference {
    assert_eq!(expected.dimensions(), actual.dimensions(), "frames of different sizes cannot be compared");
    let (width, height) = expected.dimensions();
    let mut differing = 0usize;
    let mut max_level_difference = 0u8;
    for (a, b) in expected.pixels().zip(actual.pixels()) {
        let worst = (0..3).map(|channel| a[channel].abs_diff(b[channel])).max().unwrap_or(0);
        max_level_difference = max_level_difference.max(worst);
        if worst > tolerance {
            differing += 1;
        }
    }
    let mut pool = nv_flip::FlipPool::from_image(&flip_error_map(expected, actual));
    Difference {
        flip_mean: pool.mean(),
        flip_p99: pool.get_percentile(0.99, false),
        differing_fraction: differing as f64 / f64::from(width * height),
        tolerance,
        max_level_difference,
    }
}

/// An image showing where two frames differ: FLIP's error map in the magma palette.
pub fn difference_image(expected: &RgbaImage, actual: &RgbaImage) -> image::RgbImage {
    let (width, height) = expected.dimensions();
    let coloured = flip_error_map(expected, actual).apply_color_lut(&nv_flip::magma_lut());
    image::RgbImage::from_raw(width, height, coloured.to_vec()).expect("FLIP returns one RGB pixel per input pixel")
}

/// FLIP's per-pixel error, 0 to 1, at the default viewing distance.
fn flip_error_map(expected: &RgbaImage, actual: &RgbaImage) -> nv_flip::FlipImageFloat {
    let (width, height) = expected.dimensions();
    nv_flip::flip(
        nv_flip::FlipImageRgb8::with_data(width, height, &rgb_bytes(expected)),
        nv_flip::FlipImageRgb8::with_data(width, height, &rgb_bytes(actual)),
        nv_flip::DEFAULT_PIXELS_PER_DEGREE,
    )
}

fn rgb_bytes(image: &RgbaImage) -> Vec<u8> {
    image.pixels().flat_map(|pixel| [pixel[0], pixel[1], pixel[2]]).collect()
}
