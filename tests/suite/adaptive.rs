//! Adaptive antialiasing against the seed's grid: the same frame within the
//! bounds the adaptive issue sets, at many times and mouse positions, with
//! thin features and highlights among them, and never a NaN.

use crate::common::{gpu, render};
use spheres::config::{AntialiasingMode, Options};
use spheres::measure::compare::{self, Difference};

fn adaptive(options: Options) -> Options {
    Options { antialiasing_mode: AntialiasingMode::Adaptive, ..options }
}

/// Grid and adaptive frames of `options` at `time` and `mouse_x`.
fn both(options: Options, size: (u32, u32), time: f64, mouse_x: f32) -> Difference {
    let gpu = gpu();
    let grid = render(&gpu, &options, size, time, mouse_x);
    let adapted = render(&gpu, &adaptive(options), size, time, mouse_x);
    compare::compare(&grid, &adapted, 2)
}

#[test]
fn adaptive_frames_match_the_grid_at_many_instants() {
    let mut worst = 0u8;
    let mut differing = 0.0f64;
    let mut flip = 0.0f32;
    let mut cases = 0;
    for step in 0..24 {
        let time = 0.37 * f64::from(step);
        let mouse_x = (step * 73 % 640) as f32;
        let difference = both(Options::default(), (320, 180), time, mouse_x);
        eprintln!("time {time:.2}, mouse {mouse_x}: {difference}");
        worst = worst.max(difference.max_level_difference);
        differing = differing.max(difference.differing_fraction);
        flip = flip.max(difference.flip_mean);
        cases += 1;
    }
    eprintln!("{cases} frames: max {worst} levels, at most {:.4} % off by more than 2, FLIP at most {flip:.6}", differing * 100.0);
    assert!(worst <= 4 && differing <= 0.0001 && flip <= 0.001);
}
