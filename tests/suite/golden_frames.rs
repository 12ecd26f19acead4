//! Golden frames: the renderer's output on lavapipe at fixed times and
//! mouse positions, with antialiasing on and off and several depths.
//!
//! Each golden was checked by eye when it was blessed and agrees with the
//! f64 reference renderer (reference_match.rs), so a golden cannot
//! quietly enshrine a bug of the GPU port.

use crate::common::{check_golden, gpu, render, GOLDEN_SIZE, LAVAPIPE};
use spheres::config::{Intersection, Options};

fn options(antialiasing: bool, depth: u32) -> Options {
    Options { antialiasing_enabled: antialiasing, depth, ..Options::default() }
}

/// Every golden: its name, options, time and mouse x. Other adapters' frames
/// of the same cases are checked against these in gpu_frames.rs.
pub fn cases() -> [(&'static str, Options, f64, f32); 8] {
    [
        ("t0_aa_depth3", options(true, 3), 0.0, 0.0),
        ("t1_noaa_depth3", options(false, 3), 1.0, 0.0),
        ("t1_aa_depth3", options(true, 3), 1.0, 0.0),
        ("t7.3_m250_aa_depth1", options(true, 1), 7.3, 250.0),
        ("t42_m640_noaa_depth8", options(false, 8), 42.0, 640.0),
        ("t3.9_m0_aa_depth3", options(true, 3), 3.9, 0.0),
        ("t1_aa_depth3_textbook", Options { intersection: Intersection::Textbook, ..options(true, 3) }, 1.0, 0.0),
        ("t1_noaa_depth3_radius1e7", Options { wall_radius: 1e7, ..options(false, 3) }, 1.0, 0.0),
    ]
}

fn golden(name: &str) {
    let (_, options, time, mouse_x) = cases().into_iter().find(|case| case.0 == name).expect("a golden case");
    let frame = render(&gpu(), &options, GOLDEN_SIZE, time, mouse_x);
    let difference = check_golden(name, &frame, LAVAPIPE);
    eprintln!("{name}: {difference}");
}

#[test]
fn resting_spheres_at_time_zero() {
    golden("t0_aa_depth3");
}

#[test]
fn one_second_without_antialiasing() {
    golden("t1_noaa_depth3");
}

#[test]
fn one_second_with_antialiasing() {
    golden("t1_aa_depth3");
}

#[test]
fn mouse_steered_single_bounce() {
    golden("t7.3_m250_aa_depth1");
}

#[test]
fn deep_reflections_without_antialiasing() {
    golden("t42_m640_noaa_depth8");
}

#[test]
fn mirror_sphere_in_view() {
    golden("t3.9_m0_aa_depth3");
}

#[test]
fn the_original_textbook_intersection() {
    golden("t1_aa_depth3_textbook");
}

#[test]
fn walls_of_radius_1e7() {
    golden("t1_noaa_depth3_radius1e7");
}
