//! `PASS = "compute"`: the compute entry point, written into the target
//! directly or copied onto it, draws the fragment pass's pixels, at sizes
//! that are not whole 8 × 8 tiles, after the frame size changes, and
//! against the golden frames.

use crate::common::{check_golden, gpu, render, GOLDEN_SIZE, LAVAPIPE};
use spheres::config::{Options, TracePass};
use spheres::render::{Drawn, FrameInputs, PassInForce, Renderer, Target, TracedPass, WgslSource};
use spheres::render::{OffscreenRenderer, FRAME_FORMAT};

fn through(pass: TracePass, antialiasing_enabled: bool, depth: u32) -> Options {
    Options { pass, antialiasing_enabled, depth, ..Options::default() }
}

/// A renderer of `options` (their pass named) onto a render attachment,
/// which the compute pass reaches through the copy.
fn attached(gpu: &spheres::gpu::Gpu, options: &Options, source: &WgslSource) -> Renderer {
    let drawn = Drawn::named(options).expect("a named pass");
    Renderer::new(&gpu.device, Target::attachment(FRAME_FORMAT), &drawn, source)
}

/// The largest difference of any channel of any pixel.
fn largest_difference(a: &image::RgbaImage, b: &image::RgbaImage) -> u8 {
    assert_eq!(a.dimensions(), b.dimensions());
    a.as_raw().iter().zip(b.as_raw()).map(|(x, y)| x.abs_diff(*y)).max().unwrap_or(0)
}

#[test]
fn the_compute_pass_draws_the_fragment_pass_pixels() {
    let gpu = gpu();
    for (antialiasing, depth, time, size) in
        [(true, 3, 1.0, (333, 187)), (false, 8, 42.0, (64, 4)), (true, 2, 7.3, (1, 1)), (false, 3, 0.5, (9, 300))]
    {
        let fragment = render(&gpu, &through(TracePass::Fragment, antialiasing, depth), size, time, 0.0);
        let compute = render(&gpu, &through(TracePass::Compute, antialiasing, depth), size, time, 0.0);
        let difference = largest_difference(&fragment, &compute);
        eprintln!("{size:?} AA {antialiasing} DEPTH {depth} time {time}: largest difference {difference}");
        assert!(difference <= 1, "{size:?}: the compute pass differs by {difference} levels");
    }
}

#[test]
fn one_compute_renderer_follows_the_frame_size() {
    let gpu = gpu();
    let mut compute = attached(&gpu, &through(TracePass::Compute, true, 3), &WgslSource::embedded());
    // Larger, smaller, then the first size again: each resize rebuilds the
    // storage texture and the tracer's bind group.
    for size in [(120, 70), (37, 91), (120, 70)] {
        let mut target = OffscreenRenderer::new(&gpu, &Options::default(), size).expect("an offscreen target");
        let inputs = FrameInputs::new(1.0, size, [0.0; 4]);
        let drawn = target.render_tracer(&gpu, &mut compute, &inputs).expect("a frame");
        let fragment = target.render(&gpu, 1.0, [0.0; 4]).expect("a frame");
        let errors = gpu.take_errors();
        assert!(errors.is_empty(), "wgpu reported errors: {errors:?}");
        let difference = largest_difference(&fragment, &drawn);
        assert!(difference <= 1, "{size:?}: the compute pass differs by {difference} levels");
    }
}

/// The offscreen target takes storage writes, so `render` gets the frame
/// without the copy; through the copy onto a render attachment it is the
/// same to the bit, and the fragment pass's within a level, at a render
/// scale too (where compute writes the 32-bit float scaled frame and the
/// compute form of the filter writes the target: the same bytes as the
/// full-screen filter onto the attachment).
#[test]
fn the_direct_write_and_the_copy_draw_the_same_bytes() {
    let gpu = gpu();
    for (options, size) in [
        (through(TracePass::Compute, true, 3), (99, 61)),
        (Options { render_scale: 0.5, ..through(TracePass::Compute, false, 4) }, (120, 70)),
        (Options { render_scale: 1.5, ..through(TracePass::Compute, false, 3) }, (90, 50)),
        (
            Options {
                antialiasing_mode: spheres::config::AntialiasingMode::Adaptive,
                ..through(TracePass::Compute, true, 3)
            },
            (64, 40),
        ),
    ] {
        let mut direct = OffscreenRenderer::new(&gpu, &options, size).expect("an offscreen target");
        let written = direct.render(&gpu, 1.0, [0.0; 4]).expect("a frame");
        let mut copied = attached(&gpu, &options, &WgslSource::embedded());
        let inputs = FrameInputs::new(1.0, size, [0.0; 4]);
        let through_copy = direct.render_tracer(&gpu, &mut copied, &inputs).expect("a frame");
        assert!(gpu.take_errors().is_empty());
        assert_eq!(largest_difference(&written, &through_copy), 0, "{size:?}");
        // The scaled frame, written by compute in 32-bit floats, is the
        // fragment pass's.
        let fragment = render(&gpu, &Options { pass: TracePass::Fragment, ..options }, size, 1.0, 0.0);
        assert!(largest_difference(&written, &fragment) <= 1, "{size:?} against the fragment pass");
    }
}

#[test]
fn the_compute_pass_draws_the_golden_frames() {
    let gpu = gpu();
    for (name, options, time) in [
        ("t1_aa_depth3", through(TracePass::Compute, true, 3), 1.0),
        ("t1_noaa_depth3", through(TracePass::Compute, false, 3), 1.0),
    ] {
        let frame = render(&gpu, &options, GOLDEN_SIZE, time, 0.0);
        eprintln!("{name} through the compute pass: {}", check_golden(name, &frame, LAVAPIPE));
    }
}

#[test]
fn auto_keeps_its_choice_while_pass_stays_auto_and_chooses_again_after() {
    let gpu = gpu();
    let source = WgslSource::embedded();
    let auto = Options::default();
    assert_eq!(auto.pass, TracePass::Auto);
    let (mut pass, resolved) = PassInForce::new(&gpu, &auto, &source);
    assert_ne!(resolved.options().pass, TracePass::Auto, "resolved to a pass");
    assert!(pass.choice.reason.starts_with("PASS = \"auto\""), "{}", pass.choice.reason);
    let chosen = resolved.pass();
    // Another option changes nothing about the pass.
    let deeper = pass.resolve(&gpu, &Options { depth: 7, ..auto }, &source);
    assert_eq!((deeper.pass(), deeper.options().depth), (chosen, 7));
    // A pass named is that pass; "auto" again chooses anew, as before.
    let named = if chosen == TracedPass::Fragment { TracedPass::Compute } else { TracedPass::Fragment };
    assert_eq!(pass.resolve(&gpu, &Options { pass: named.option(), ..auto }, &source).pass(), named);
    assert_eq!(pass.choice.reason, format!("PASS = \"{}\"", named.option().name()));
    assert_eq!(pass.resolve(&gpu, &auto, &source).pass(), chosen);
}

/// A scale a hair from 1 rounds to the target's own size; its tracer was
/// built for the 32-bit float scaled frame and still draws into that, then
/// copies it pixel for pixel: the scale-1 frame within a level, through
/// either pass, and no wgpu error.
#[test]
fn a_scale_that_rounds_to_the_targets_size_draws_the_unscaled_frame() {
    let gpu = gpu();
    for pass in [TracePass::Fragment, TracePass::Compute] {
        let options = through(pass, true, 3);
        let exact = render(&gpu, &options, (100, 50), 1.0, 0.0);
        let nearly = render(&gpu, &Options { render_scale: 1.004, ..options }, (100, 50), 1.0, 0.0);
        assert!(gpu.take_errors().is_empty(), "{pass:?}");
        assert!(largest_difference(&exact, &nearly) <= 1, "{pass:?}");
    }
}

#[test]
fn a_shader_with_other_compute_tiles_is_dispatched_by_its_own_workgroup_size() {
    let gpu = gpu();
    let built_in = WgslSource::embedded();
    let declared = "@compute @workgroup_size(8, 8)\nfn cs_main";
    assert!(built_in.code().contains(declared), "the built-in cs_main's tiles are 8 × 8");
    assert_eq!(built_in.workgroup_size("cs_main"), (8, 8));
    let options = through(TracePass::Compute, true, 3);
    // 70 × 37: no whole number of either tile across or down.
    let size = (70, 37);
    let expected = render(&gpu, &options, size, 1.0, 0.0);
    for (x, y) in [(16, 4), (32, 1), (4, 16)] {
        let code = built_in.code().replacen(declared, &format!("@compute @workgroup_size({x}, {y})\nfn cs_main"), 1);
        let variant = WgslSource::from_code("tiles.wgsl", code).expect("a valid shader");
        assert_eq!(variant.workgroup_size("cs_main"), (x, y));
        let mut renderer = attached(&gpu, &options, &variant);
        let target = OffscreenRenderer::new(&gpu, &options, size).expect("an offscreen target");
        let frame = target.render_tracer(&gpu, &mut renderer, &FrameInputs::new(1.0, size, [0.0; 4])).expect("a frame");
        assert!(gpu.take_errors().is_empty());
        assert_eq!(largest_difference(&expected, &frame), 0, "{x} × {y} tiles draw every pixel once");
    }
}
