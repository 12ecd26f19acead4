//! The accuracy end of the trade: more samples per pixel and accumulated
//! jittered frames converge towards the many-sample f64 reference.

use crate::common::{gpu, render};
use spheres::config::Options;
use spheres::measure::compare;
use spheres::measure::reference::Frame;
use spheres::render::{self, WgslSource};

const SIZE: (u32, u32) = (160, 90);

/// The converged frame: 8 × 8 samples over each pixel, in f64.
fn converged(options: &Options, time: f64) -> image::RgbaImage {
    Frame::new(&Options { sample_grid: 8, depth: 8, ..*options }, time, 0.0, SIZE).render_rgba8()
}

#[test]
fn sample_grids_match_the_reference_with_the_same_grid() {
    for grid in [1, 2, 4] {
        let options = Options { sample_grid: grid, ..Options::default() };
        let frame = render(&gpu(), &options, SIZE, 1.0, 0.0);
        let reference = Frame::new(&options, 1.0, 0.0, SIZE).render_rgba8();
        let difference = compare::compare(&reference, &frame, 2);
        eprintln!("SAMPLE_GRID {grid}: {difference}");
        assert!(difference.differing_fraction < 0.002, "SAMPLE_GRID {grid}: {difference}");
    }
}

#[test]
fn more_samples_come_closer_to_the_converged_frame() {
    let base = Options { antialiasing_enabled: false, depth: 8, ..Options::default() };
    let target = converged(&base, 1.0);
    let mut previous = f32::INFINITY;
    for grid in [1, 2, 4] {
        let frame = render(&gpu(), &Options { sample_grid: grid, ..base }, SIZE, 1.0, 0.0);
        let flip = compare::compare(&target, &frame, 2).flip_mean;
        eprintln!("SAMPLE_GRID {grid}: FLIP mean {flip:.5} against the converged frame");
        assert!(flip < previous, "SAMPLE_GRID {grid} is no closer than the grid before ({flip} ≥ {previous})");
        previous = flip;
    }
}

#[test]
fn accumulated_frames_converge_and_one_frame_is_the_ordinary_frame() {
    let options = Options { antialiasing_enabled: false, depth: 8, ..Options::default() };
    let gpu = gpu();
    let ordinary = render(&gpu, &options, SIZE, 1.0, 0.0);
    let one = render::accumulate(&gpu, &options, &WgslSource::embedded(), SIZE, 1.0, [0.0; 4], 1, |_| {}).unwrap();
    let one_difference = compare::compare(&ordinary, &one, 1);
    assert!(one_difference.max_level_difference <= 1, "one accumulated frame: {one_difference}");

    let target = converged(&options, 1.0);
    let single = compare::compare(&target, &ordinary, 2);
    let many = compare::compare(
        &target,
        &render::accumulate(&gpu, &options, &WgslSource::embedded(), SIZE, 1.0, [0.0; 4], 64, |_| {}).unwrap(),
        2,
    );
    eprintln!("1 frame: {single}\n64 accumulated frames: {many}");
    assert!(many.flip_mean < 0.5 * single.flip_mean, "64 frames: {many}; 1 frame: {single}");
}
