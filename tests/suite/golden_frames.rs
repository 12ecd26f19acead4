//! Golden frames: the renderer's output on lavapipe at fixed times and
//! mouse positions, with antialiasing on and off and several depths.
//!
//! Each golden was checked by eye when it was blessed and agrees with the
//! f64 reference renderer (reference_match.rs), so a golden cannot
//! quietly enshrine a bug of the GPU port.

use crate::common::{check_golden, gpu, render, GOLDEN_SIZE, LAVAPIPE};
use spheres::config::{ConfigBuilder, Options};

/// One golden case of `tests/golden/cases.txt`.
#[derive(Debug, Clone)]
pub struct Case {
    pub name: String,
    pub options: Options,
    pub time: f64,
    pub mouse_x: f32,
    /// Also drawn in adaptive mode on other adapters (gpu_frames.rs).
    pub adaptive_too: bool,
}

/// Every golden case, as `tests/golden/cases.txt` lists them (the file
/// `scripts/gpu-bench.sh` renders them on a GPU from). Other adapters'
/// frames of the same cases are checked against these in gpu_frames.rs.
pub fn cases() -> Vec<Case> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/cases.txt");
    let text = std::fs::read_to_string(&path).expect("tests/golden/cases.txt");
    text.lines()
        .filter(|line| !line.starts_with('#') && !line.trim().is_empty())
        .map(|line| {
            let words: Vec<&str> = line.split_whitespace().collect();
            let [name, time, mouse_x, rest @ ..] = &words[..] else {
                panic!("a case is a name, time and mouse: {line}")
            };
            let mut builder = ConfigBuilder::new();
            for setting in rest.iter().filter(|word| **word != "+adaptive") {
                builder.apply_override(setting).unwrap_or_else(|error| panic!("{line}: {error}"));
            }
            Case {
                name: name.to_string(),
                options: builder.finish().expect("valid options"),
                time: time.parse().expect("a time"),
                mouse_x: mouse_x.parse().expect("a mouse x"),
                adaptive_too: rest.contains(&"+adaptive"),
            }
        })
        .collect()
}

fn golden(name: &str) {
    let Case { options, time, mouse_x, .. } =
        cases().into_iter().find(|case| case.name == name).expect("a golden case");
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

/// The 4 × 4 grid, whose golden is also held to the f64 reference's frame
/// of the same grid (the other goldens' are in reference_match.rs).
#[test]
fn a_four_by_four_grid() {
    golden("t1_grid4_depth3");
    let case = cases().into_iter().find(|case| case.name == "t1_grid4_depth3").expect("a golden case");
    let frame = render(&gpu(), &case.options, GOLDEN_SIZE, case.time, case.mouse_x);
    crate::reference_match::check_against_reference(&frame, &case.options, case.time, case.mouse_x, "the 4 × 4 grid");
}
