//! Numerically sound at the extremes: huge walls, large times, tiny and
//! lopsided resolutions, the field of view at its limits and every DEPTH,
//! each held to the f64 reference renderer, with NaNs counted in a float
//! target.

use crate::common::{gpu, render};
use spheres::config::{Intersection, Options};
use spheres::measure::compare::{self, Difference};
use spheres::measure::reference::Frame;
use spheres::render::linear_to_rgba8;
use spheres::render::{OffscreenRenderer, FLOAT_FORMAT};

/// Measured on lavapipe (Mesa 22.3.6) at 320×180 with the robust
/// intersection: 0.00 % to 0.06 % of pixels off by more than 2 levels at every
/// radius and time below. The same bound holds everywhere, which is the point.
const MAX_DIFFERING_FRACTION: f64 = 0.002;
const TOLERANCE: u8 = 2;

/// Renders into a float target, so that one pipeline (each costs a couple
/// of seconds to compile on lavapipe) yields both the NaN count and the
/// 8-bit frame, the latter converted as a UNORM target stores it.
fn render_counting_nans(options: &Options, size: (u32, u32), time: f64, mouse_x: f32) -> (image::RgbaImage, usize) {
    let gpu = gpu();
    let mut renderer = OffscreenRenderer::with_format(&gpu, options, size, FLOAT_FORMAT).unwrap();
    let pixels = renderer.render_linear(&gpu, time, [mouse_x, 0.0, 0.0, 0.0]).unwrap();
    assert!(gpu.take_errors().is_empty(), "wgpu reported errors");
    let nans = pixels.iter().flatten().filter(|value| !value.is_finite()).count();
    (linear_to_rgba8(size, pixels.iter().map(|p| [p[0].into(), p[1].into(), p[2].into()])), nans)
}

/// The frame against the f64 reference; fails on any NaN or infinity.
fn difference_from_reference(options: &Options, size: (u32, u32), time: f64, mouse_x: f32) -> Difference {
    let (frame, nans) = render_counting_nans(options, size, time, mouse_x);
    assert_eq!(nans, 0, "{nans} NaN or infinite values at {options:?}, {size:?}, time {time}");
    let reference = Frame::new(options, time, f64::from(mouse_x), size).render_rgba8();
    compare::compare(&reference, &frame, TOLERANCE)
}

fn assert_matches_reference(options: &Options, size: (u32, u32), time: f64, mouse_x: f32, what: &str) {
    let difference = difference_from_reference(options, size, time, mouse_x);
    eprintln!("{what}: {difference}");
    assert!(difference.differing_fraction <= MAX_DIFFERING_FRACTION, "{what}: {difference}");
}

#[test]
fn robust_intersection_holds_from_1e3_to_1e7() {
    for radius in [1e3, 9e3, 1e5, 1e6, 1e7] {
        let options = Options { antialiasing_enabled: false, wall_radius: radius, ..Options::default() };
        for time in [1.0, 7.3] {
            assert_matches_reference(&options, (320, 180), time, 0.0, &format!("WALL_RADIUS {radius:e}, time {time}"));
        }
    }
}

#[test]
fn the_textbook_quadratic_breaks_down_at_huge_radii() {
    // Not a bound on the product: a record of why the robust form exists.
    // Textbook and robust at 1e7, side by side in one run.
    let textbook = Options {
        antialiasing_enabled: false,
        wall_radius: 1e7,
        intersection: Intersection::Textbook,
        ..Options::default()
    };
    let robust = Options { intersection: Intersection::Robust, ..textbook };
    let broken = difference_from_reference(&textbook, (320, 180), 1.0, 0.0);
    let sound = difference_from_reference(&robust, (320, 180), 1.0, 0.0);
    eprintln!("radius 1e7, textbook: {broken}\nradius 1e7, robust:   {sound}");
    assert!(broken.differing_fraction > 10.0 * sound.differing_fraction.max(1e-4), "{broken} vs {sound}");
}

#[test]
fn large_times_are_as_exact_as_second_one() {
    let options = Options { antialiasing_enabled: false, ..Options::default() };
    for time in [1.0, 100000.5, 10000001.0, 1e9 + 0.25] {
        assert_matches_reference(&options, (320, 180), time, 0.0, &format!("time {time}"));
    }
}

#[test]
fn reducing_time_by_the_period_leaves_the_frame_unchanged() {
    let options = Options { antialiasing_enabled: false, ..Options::default() };
    let period = spheres::render::ANIMATION_PERIOD;
    // The reference, in f64 and without any reduction, draws the same frame
    // one period later: the period is right.
    let now = Frame::new(&options, 2.0, 0.0, (160, 90)).render_rgba8();
    let later = Frame::new(&options, 2.0 + 1000.0 * period, 0.0, (160, 90)).render_rgba8();
    let reference_drift = compare::compare(&now, &later, TOLERANCE);
    assert!(reference_drift.differing_fraction < 0.001, "{reference_drift}");
    // And the GPU frames at both times are identical, because the host
    // reduces both to the same shader time.
    let gpu = gpu();
    assert_eq!(
        render(&gpu, &options, (160, 90), 2.0, 0.0),
        render(&gpu, &options, (160, 90), 2.0 + 1000.0 * period, 0.0)
    );
}

#[test]
fn tiny_and_lopsided_resolutions() {
    for (size, what) in [((1, 1), "1×1"), ((1, 4096), "1×4096"), ((4096, 1), "4096×1"), ((3, 2), "3×2")] {
        let options = Options { antialiasing_enabled: false, ..Options::default() };
        let difference = difference_from_reference(&options, size, 1.0, 0.0);
        eprintln!("{what}: {difference}");
        // One pixel that flips is 100 % of a 1×1 frame; allow a few pixels.
        let allowed = (3.0 / f64::from(size.0 * size.1)).max(MAX_DIFFERING_FRACTION);
        assert!(difference.differing_fraction <= allowed, "{what}: {difference}");
    }
}

#[test]
fn field_of_view_at_its_limits() {
    for (start, variance) in [(1.0, 0.0), (179.0, 0.0), (90.0, 89.0), (10.0, 9.0)] {
        let options =
            Options { antialiasing_enabled: false, start_fov: start, variance_fov: variance, ..Options::default() };
        for time in [0.5, 2.0, 4.7] {
            assert_matches_reference(
                &options,
                (320, 180),
                time,
                0.0,
                &format!("fov {start} ± {variance}, time {time}"),
            );
        }
    }
}

#[test]
fn every_depth_from_1_to_16() {
    let (shallowest, deepest) = spheres::config::integer_range("DEPTH");
    for depth in shallowest as u32..=deepest as u32 {
        let options = Options { antialiasing_enabled: false, depth, ..Options::default() };
        assert_matches_reference(&options, (160, 90), 3.9, 0.0, &format!("DEPTH {depth}"));
    }
}

#[test]
fn grazing_rays_and_rays_from_huge_walls() {
    // The camera at the orbit's edge stands on the side walls (x = ±5): its
    // rays start on a huge sphere and graze the walls along the whole frame;
    // every reflected ray from a wall starts on one too.
    for radius in [9e3, 1e7] {
        let options = Options { antialiasing_enabled: false, wall_radius: radius, ..Options::default() };
        let quarter_orbit = std::f64::consts::FRAC_PI_2;
        assert_matches_reference(
            &options,
            (320, 180),
            quarter_orbit,
            0.0,
            &format!("camera on the right wall, radius {radius:e}"),
        );
    }
}

#[test]
fn skipping_the_walls_in_shadow_rays_leaves_the_frame_unchanged() {
    // The shader tests only the bouncing spheres for shadows; testing all ten
    // must give the same frame, at most one level apart, at every radius.
    let gpu = gpu();
    for radius in [1e3, 9e3, 1e7] {
        for (time, antialiasing) in [(0.0, true), (1.0, false), (3.9, false)] {
            let fast = Options { antialiasing_enabled: antialiasing, wall_radius: radius, ..Options::default() };
            let full = Options { shadow_rays_test_walls: true, ..fast };
            let difference = compare::compare(
                &render(&gpu, &full, (320, 180), time, 0.0),
                &render(&gpu, &fast, (320, 180), time, 0.0),
                1,
            );
            assert!(difference.max_level_difference <= 1, "radius {radius:e}, time {time}: {difference}");
        }
    }
}
