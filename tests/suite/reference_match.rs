//! The GPU port against the independent f64 reference renderer: apart from
//! pixels on object edges, where f32 rounding picks one object or the
//! other, the two agree.

use crate::common::{gpu, render};
use spheres::config::Options;
use spheres::measure::compare;
use spheres::measure::reference::Frame;

/// Measured on lavapipe (Mesa 22.3.6) at 320×180 over the cases below:
/// with the default robust intersection 0.002 % to 0.06 % of pixels off by
/// more than 2 levels, FLIP mean 0.00002 to 0.00024; with the original's
/// textbook intersection 0.05 % to 0.30 %, FLIP mean 0.0013 to 0.0029 (the
/// most at time 0, where every sphere touches the floor and the shadow
/// boundary runs through the contact points). The bounds hold both, and
/// leave room for llvmpipe's maths on other CPUs.
const MAX_DIFFERING_FRACTION: f64 = 0.005;
const MAX_FLIP_MEAN: f32 = 0.006;
const TOLERANCE: u8 = 2;

fn check(options: Options, time: f64, mouse_x: f32) {
    let frame = render(&gpu(), &options, (320, 180), time, mouse_x);
    check_against_reference(&frame, &options, time, mouse_x, "GPU frame");
}

/// Fails unless `frame`, drawn by `label`, agrees with the f64 reference's
/// frame of the same options, time and mouse within the bounds above.
pub fn check_against_reference(frame: &image::RgbaImage, options: &Options, time: f64, mouse_x: f32, label: &str) {
    let reference = Frame::new(options, time, f64::from(mouse_x), frame.dimensions()).render_rgba8();
    let difference = compare::compare(&reference, frame, TOLERANCE);
    eprintln!("{label}, time {time}, mouse {mouse_x}, {options:?}: {difference}");
    assert!(
        difference.differing_fraction <= MAX_DIFFERING_FRACTION && difference.flip_mean <= MAX_FLIP_MEAN,
        "{label} and f64 reference differ: {difference}"
    );
}

#[test]
fn matches_reference_without_antialiasing() {
    let options = Options { antialiasing_enabled: false, ..Options::default() };
    check(options, 1.0, 0.0);
    check(options, 7.3, 250.0);
}

#[test]
fn matches_reference_with_antialiasing() {
    check(Options::default(), 42.0, 640.0);
    check(Options::default(), 0.0, 0.0);
}

#[test]
fn matches_reference_at_other_depths_and_options() {
    check(Options { depth: 1, ..Options::default() }, 3.9, 0.0);
    check(Options { antialiasing_enabled: false, depth: 8, ..Options::default() }, 3.9, 100.0);
    let unusual = Options {
        antialiasing_enabled: false,
        start_fov: 60.0,
        variance_fov: 5.0,
        camera_height: 3.5,
        radius_of_camera_orbit: 2.5,
        jump_height: 1.0,
        ..Options::default()
    };
    check(unusual, 12.0, 30.0);
}
