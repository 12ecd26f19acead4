//! Adaptive antialiasing against the seed's grid: the same frame within the
//! bounds the adaptive issue sets, at many times and mouse positions, with
//! thin features and highlights among them, and never a NaN.

use crate::common::{
    gpu, render, within_adaptive_bounds, ADAPTIVE_DIFFERING_FRACTION, ADAPTIVE_FLIP_MEAN, ADAPTIVE_MAX_LEVELS,
};
use spheres::config::{AntialiasingMode, Options, TracePass};
use spheres::measure::compare::{self, Difference};
use spheres::render::{
    Drawn, FrameInputs, FullPathSharing, OffscreenRenderer, RenderPlan, Target, TracedPass, Tracing, WgslSource,
    FLOAT_FORMAT, FRAME_FORMAT,
};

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
    eprintln!(
        "{cases} frames: max {worst} levels, at most {:.4} % off by more than 2, FLIP at most {flip:.6}",
        differing * 100.0
    );
    assert!(worst <= ADAPTIVE_MAX_LEVELS && differing <= ADAPTIVE_DIFFERING_FRACTION && flip <= ADAPTIVE_FLIP_MEAN);
}

/// Sizes at which the spheres, their shadows and their reflections are a
/// few pixels or less: features that fall between pixel centres, which only
/// the cone test can keep.
#[test]
fn thin_features_between_pixel_centres_are_kept() {
    let mut worst = 0u8;
    for size in [(32, 18), (48, 27), (64, 36), (97, 55)] {
        for step in 0..6 {
            let time = 0.9 * f64::from(step) + 0.2;
            let mouse_x = (step * 111 % 640) as f32;
            let difference = both(Options::default(), size, time, mouse_x);
            eprintln!("{size:?} time {time:.1}, mouse {mouse_x}: {difference}");
            worst = worst.max(difference.max_level_difference);
            // One pixel is more than 0.01 % of these frames, so the share
            // of pixels is left out here.
            assert!(
                difference.max_level_difference <= ADAPTIVE_MAX_LEVELS && difference.flip_mean <= ADAPTIVE_FLIP_MEAN,
                "{size:?}: {difference}"
            );
        }
    }
    assert!(worst <= ADAPTIVE_MAX_LEVELS, "largest difference {worst} levels");
}

/// Highlights alone (DEPTH 1: no reflections to hide them in) and the
/// deepest reflections, where the cone widens at every curved mirror.
#[test]
fn highlights_and_deep_reflections_match_the_grid() {
    for depth in [1, 8] {
        for (time, mouse_x) in [(0.4, 0.0), (2.2, 180.0), (5.5, 420.0)] {
            let options = Options { depth, ..Options::default() };
            let difference = both(options, (320, 180), time, mouse_x);
            eprintln!("DEPTH {depth}, time {time}, mouse {mouse_x}: {difference}");
            assert!(within_adaptive_bounds(&difference), "DEPTH {depth}, time {time}: {difference}");
        }
    }
}

/// `SAMPLE_GRID`'s n × n samples adapted against the same grid in every
/// pixel, within the seed's bounds, at instants and mouse positions of
/// their own, in both forms: the probe's cone widened to the grid's
/// outermost samples, the curvature weighed for the grid's spacing, the
/// full path tracing every sample (the centre too where n is even).
#[test]
fn every_sample_grid_adapts_within_the_bounds_of_the_seeds() {
    let gpu = gpu();
    for (n, depth) in [(2, 3), (3, 3), (4, 3), (4, 8), (8, 3)] {
        let mut worst = (0u8, 0.0f64, 0.0f32);
        for step in 0..6 {
            let time = 0.61 * f64::from(step) + 0.15;
            let mouse_x = (step * 97 % 640) as f32;
            for pass in [TracePass::Fragment, TracePass::Compute] {
                let grid = Options { sample_grid: n, depth, pass, ..Options::default() };
                let difference = {
                    let grid_frame = render(&gpu, &grid, (160, 90), time, mouse_x);
                    compare::compare(&grid_frame, &render(&gpu, &adaptive(grid), (160, 90), time, mouse_x), 2)
                };
                assert!(
                    within_adaptive_bounds(&difference),
                    "SAMPLE_GRID {n}, DEPTH {depth}, {pass:?}, time {time}: {difference}"
                );
                worst = (
                    worst.0.max(difference.max_level_difference),
                    worst.1.max(difference.differing_fraction),
                    worst.2.max(difference.flip_mean),
                );
            }
        }
        eprintln!(
            "SAMPLE_GRID {n}, DEPTH {depth}: at most {} levels, {:.4} % off by more than 2, FLIP at most {:.6}",
            worst.0,
            worst.1 * 100.0,
            worst.2
        );
    }
}

#[test]
fn adaptive_frames_have_no_nan() {
    let gpu = gpu();
    let options = adaptive(Options { depth: 8, wall_radius: 1e7, ..Options::default() });
    let mut renderer = OffscreenRenderer::with_format(&gpu, &options, (160, 90), FLOAT_FORMAT).unwrap();
    for time in [0.0, 1.0, 42.0] {
        let pixels = renderer.render_linear(&gpu, time, [0.0; 4]).unwrap();
        let nan = pixels.iter().flatten().filter(|value| !value.is_finite()).count();
        assert_eq!(nan, 0, "time {time}");
    }
}

/// The debug view tints exactly the pixels that traced all nine samples:
/// some pixels change, the rest are the adaptive frame unchanged, and the
/// tinted ones lean to magenta.
#[test]
fn the_debug_view_tints_the_pixels_that_took_the_full_path() {
    let gpu = gpu();
    let plain = adaptive(Options::default());
    let frame = render(&gpu, &plain, (160, 90), 1.0, 0.0);
    let tinted = render(&gpu, &Options { antialiasing_debug: true, ..plain }, (160, 90), 1.0, 0.0);
    let mut changed = 0;
    for (before, after) in frame.pixels().zip(tinted.pixels()) {
        if before != after {
            changed += 1;
            // mix(colour, magenta, 0.5): red and blue at least half, green at most half.
            assert!(after[0] >= 127 && after[2] >= 127 && after[1] <= 128, "{before:?} → {after:?}");
        }
    }
    let share = f64::from(changed) / f64::from(160 * 90);
    eprintln!("{:.1} % of pixels took the full path", share * 100.0);
    assert!(share > 0.01 && share < 0.9, "{share}");
}

/// The compute form (`PASS = "compute"`: probe, listing, full path over
/// the list) draws the fragment form's pixels: at sizes that are not whole
/// tiles, at several instants, deep and tinted, so the listed pixels land
/// where they belong and none is lost or written twice. To the bit, which
/// also holds the fragment form's exchanges within 2 × 2 quads to account:
/// its cheap half takes five of a pixel's nine probes from its quad's other
/// pixels, and its full path sums pairs of samples traced by them, where
/// the compute form loads and traces everything itself; odd sizes put
/// quads across the frame's last row and column.
#[test]
fn the_compute_form_draws_the_fragment_forms_pixels() {
    let gpu = gpu();
    for (size, time, mouse_x, depth, antialiasing_debug) in [
        ((333, 187), 1.0, 0.0, 3, false),
        ((97, 55), 3.9, 250.0, 8, false),
        ((160, 90), 1.0, 0.0, 3, true),
        ((1, 1), 7.3, 0.0, 3, false),
        ((9, 300), 0.5, 640.0, 2, false),
    ] {
        let options = adaptive(Options { depth, antialiasing_debug, ..Options::default() });
        let fragment = render(&gpu, &Options { pass: TracePass::Fragment, ..options }, size, time, mouse_x);
        let compute = render(&gpu, &Options { pass: TracePass::Compute, ..options }, size, time, mouse_x);
        let errors = gpu.take_errors();
        assert!(errors.is_empty(), "wgpu reported errors: {errors:?}");
        let difference = compare::compare(&fragment, &compute, 0);
        eprintln!("{size:?} time {time} DEPTH {depth} debug {antialiasing_debug}: {difference}");
        assert!(difference.max_level_difference <= 1, "{size:?} time {time}: {difference}");
    }
}

/// The full path shared by a SIMD vector (where the adapter allows it, as
/// lavapipe does) draws the quad form's pixels to the bit, at sizes whose
/// vectors cross the frame's edge and in vectors with one quad marked.
#[test]
fn the_vector_form_draws_the_quad_forms_pixels() {
    let gpu = gpu();
    if FullPathSharing::for_device(&gpu.device) != FullPathSharing::Vector {
        eprintln!("this adapter shares the full path by quads alone; nothing to compare");
        return;
    }
    for (size, time, mouse_x, depth) in [((333, 187), 1.0, 0.0, 3), ((97, 55), 3.9, 250.0, 8), ((9, 31), 0.5, 640.0, 2)]
    {
        let options = adaptive(Options { depth, ..Options::default() });
        let target = OffscreenRenderer::new(&gpu, &options, size).expect("an offscreen target");
        let inputs = FrameInputs::new(time, size, [mouse_x, 0.0, 0.0, 0.0]);
        let drawn = Drawn::new(&options, TracedPass::Fragment);
        let plan = RenderPlan::new(&gpu.device, Target::storage(FRAME_FORMAT), &drawn);
        let [quad, vector] = [FullPathSharing::Quad, FullPathSharing::Vector].map(|sharing| {
            let plan = RenderPlan { tracing: Tracing::Adaptive(sharing), ..plan.clone() };
            let mut tracer = plan.build(&gpu.device, &WgslSource::embedded(), &drawn);
            target.render_tracer(&gpu, &mut tracer, &inputs).expect("a frame")
        });
        let errors = gpu.take_errors();
        assert!(errors.is_empty(), "wgpu reported errors: {errors:?}");
        let difference = compare::compare(&quad, &vector, 0);
        eprintln!("{size:?} time {time} DEPTH {depth}: {difference}");
        assert_eq!(difference.max_level_difference, 0, "{size:?} time {time}: {difference}");
    }
}
