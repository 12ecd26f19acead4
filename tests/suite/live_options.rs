//! The renderer follows new options at the cost of what they change: the
//! continuous keys draw the frame a fresh renderer draws for them with no
//! build, a discrete key builds once, and going back to a plan in force
//! before takes the tracer kept for it.

use crate::common::{gpu, render};
use spheres::config::{AntialiasingMode, Options, TracePass};
use spheres::render::{Drawn, OffscreenRenderer, RenderPlan, Route, Target, TracedPass, Tracing, FRAME_FORMAT};

const SIZE: (u32, u32) = (96, 54);

#[test]
fn live_keys_draw_a_fresh_renderers_frame_without_a_build() {
    let gpu = gpu();
    let seed = Options { antialiasing_enabled: false, ..Options::default() };
    let mut renderer = OffscreenRenderer::new(&gpu, &seed, SIZE).unwrap();
    let first = renderer.render(&gpu, 1.0, [0.0; 4]).unwrap();
    let live = Options {
        start_fov: 60.0,
        variance_fov: 10.0,
        camera_height: 3.0,
        radius_of_camera_orbit: 4.0,
        jump_height: 1.0,
        antialiasing_threshold: 12.0,
        ..seed
    };
    renderer.set_options(&gpu, &live);
    let moved = renderer.render(&gpu, 1.0, [0.0; 4]).unwrap();
    assert_eq!(renderer.builds(), 1, "the continuous keys build nothing");
    assert_ne!(moved, first, "they change the frame");
    assert_eq!(moved, render(&gpu, &live, SIZE, 1.0, 0.0), "into the frame a renderer built for them draws");
}

#[test]
fn a_discrete_key_builds_once_and_a_plan_in_force_before_is_taken_again() {
    let gpu = gpu();
    let seed = Options { antialiasing_enabled: false, ..Options::default() };
    let mut renderer = OffscreenRenderer::new(&gpu, &seed, SIZE).unwrap();
    let shallow = renderer.render(&gpu, 1.0, [0.0; 4]).unwrap();
    let deep = Options { depth: 6, ..seed };
    renderer.set_options(&gpu, &deep);
    assert_eq!(renderer.builds(), 2, "DEPTH builds");
    assert_eq!(renderer.render(&gpu, 1.0, [0.0; 4]).unwrap(), render(&gpu, &deep, SIZE, 1.0, 0.0));
    // Back, with a live key changed on the way: the kept tracer, given the
    // new live options.
    let back = Options { start_fov: 70.0, ..seed };
    renderer.set_options(&gpu, &back);
    assert_eq!(renderer.builds(), 2, "the tracer of DEPTH 3 was kept");
    assert_eq!(renderer.render(&gpu, 1.0, [0.0; 4]).unwrap(), render(&gpu, &back, SIZE, 1.0, 0.0));
    renderer.set_options(&gpu, &seed);
    assert_eq!(renderer.render(&gpu, 1.0, [0.0; 4]).unwrap(), shallow);
    // Antialiasing and its mode are plans of their own; WALL_RADIUS stays a
    // constant (docs/speed.md, "Live options").
    renderer.set_options(
        &gpu,
        &Options { antialiasing_enabled: true, antialiasing_mode: AntialiasingMode::Adaptive, ..seed },
    );
    renderer.set_options(&gpu, &Options { wall_radius: 5000.0, ..seed });
    assert_eq!(renderer.builds(), 4);
}

#[test]
fn the_plan_says_why_it_chose_its_tracer() {
    let gpu = gpu();
    let plan_of = |options: Options| {
        let pass = if options.pass == TracePass::Compute { TracedPass::Compute } else { TracedPass::Fragment };
        let drawn = Drawn::new(&options, pass);
        let plan = RenderPlan::new(&gpu.device, Target::attachment(FRAME_FORMAT), &drawn);
        (plan.tracing, plan.reasons(&drawn).join("; "))
    };
    let adaptive = Options { antialiasing_mode: AntialiasingMode::Adaptive, ..Options::default() };
    let (tracer, why) = plan_of(adaptive);
    assert!(matches!(tracer, Tracing::Adaptive(_)));
    assert!(why.contains("ANTIALIASING_MODE = \"adaptive\"") && why.contains("full path shared by"), "{why}");
    // SAMPLE_GRID's own grid adapts from 2 × 2; one sample has nothing to adapt.
    let (tracer, why) = plan_of(Options { sample_grid: 4, ..adaptive });
    assert!(matches!(tracer, Tracing::Adaptive(_)));
    assert!(why.contains("4 × 4 samples where they can change the pixel: SAMPLE_GRID = 4"), "{why}");
    let (tracer, why) = plan_of(Options { sample_grid: 1, ..adaptive });
    assert_eq!(tracer, Tracing::Fragment);
    assert!(why.contains("1 × 1 samples a pixel: SAMPLE_GRID = 1"), "{why}");
    let (tracer, why) =
        plan_of(Options { pass: TracePass::Compute, antialiasing_enabled: false, ..Options::default() });
    assert_eq!(tracer, Tracing::Compute);
    assert!(why.contains("ANTIALIASING_ENABLED = false") && why.contains("PASS = \"compute\""), "{why}");
    assert!(why.contains("copied onto the target"), "a render attachment gets the copy: {why}");
    let compute = Options { pass: TracePass::Compute, ..Options::default() };
    let compute = Drawn::named(&compute).unwrap();
    let plan = RenderPlan::new(&gpu.device, Target::storage(FRAME_FORMAT), &compute);
    assert!(
        plan.route == Route::Direct && plan.reasons(&compute).join("; ").contains("written straight into the target")
    );
    let plan = RenderPlan::new(&gpu.device, Target::storage(wgpu::TextureFormat::Bgra8Unorm), &compute);
    assert!(plan.route != Route::Direct, "a BGRA storage texture is not the compute pass's format");
}
