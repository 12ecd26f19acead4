//! The Shadertoy host and the original's GLSL, the yardstick of
//! `spheres bench --entry glsl`: it must draw the same frames as the port, or
//! the speed comparison would compare different work.

use crate::common::{compare_with_golden, gpu, GOLDEN_SIZE, LAVAPIPE};
use spheres::measure::compare;
use spheres::render::FrameInputs;
use spheres::render::{OffscreenRenderer, FRAME_FORMAT};
use spheres::render::{ShadertoyHost, ORIGINAL_GLSL};

/// Draws one frame of `host` at `time` and `mouse_x` into a golden-sized image.
fn draw(host: &mut ShadertoyHost, time: f64, mouse_x: f32) -> image::RgbaImage {
    let gpu = gpu();
    let target = OffscreenRenderer::new(&gpu, &Default::default(), GOLDEN_SIZE).expect("a target");
    let inputs = FrameInputs::new(time, GOLDEN_SIZE, [mouse_x, 0.0, 0.0, 0.0]);
    let frame = target.render_tracer(&gpu, host, &inputs).expect("the host's frame reads back");
    let errors = gpu.take_errors();
    assert!(errors.is_empty(), "wgpu reported errors: {errors:?}");
    frame
}

fn original(antialiasing: bool, depth: u32) -> ShadertoyHost {
    let options = spheres::config::Options { antialiasing_enabled: antialiasing, depth, ..Default::default() };
    ShadertoyHost::original(&gpu().device, FRAME_FORMAT, &options)
}

/// The original with its one slip mended as the port mends it: a shadowed
/// point keeps only the ambient term (the document's Formel 19).
fn mended(antialiasing: bool, depth: u32) -> ShadertoyHost {
    const SLIP: &str = "specular = 0.0;\n        } else {";
    assert!(ORIGINAL_GLSL.contains(SLIP), "the shadow branch of shaders/original.glsl moved: update this test");
    let source = ORIGINAL_GLSL.replace(SLIP, "specular = 0.0;\n            diffuse = 0.0;\n        } else {");
    let depth = depth.to_string();
    let defines = [("ANTIALIASING_ENABLED", if antialiasing { "1" } else { "0" }), ("DEPTH", depth.as_str())];
    ShadertoyHost::new(&gpu().device, FRAME_FORMAT, &source, &defines).expect("the mended GLSL compiles")
}

#[test]
fn the_glsl_with_its_slip_mended_draws_the_ports_golden_frames() {
    // Same camera, scene, shading and reflections: the two differ only in
    // what the port deliberately changed. The GLSL keeps the textbook
    // intersection, which at the seed's wall radius matches either form.
    for (golden, antialiasing, depth, time, mouse_x) in [
        ("t1_aa_depth3_textbook", true, 3, 1.0, 0.0),
        ("t1_noaa_depth3", false, 3, 1.0, 0.0),
        ("t7.3_m250_aa_depth1", true, 1, 7.3, 250.0),
        ("t0_aa_depth3", true, 3, 0.0, 0.0),
    ] {
        let frame = draw(&mut mended(antialiasing, depth), time, mouse_x);
        let difference = compare_with_golden(golden, &format!("glsl_{golden}"), &frame, LAVAPIPE);
        eprintln!("mended GLSL against {golden}: {difference}");
    }
}

#[test]
fn the_originals_slip_shows_only_in_reflections() {
    // One ray per sample has no earlier bounce whose diffuse term could stay.
    assert_eq!(
        draw(&mut original(true, 1), 7.3, 250.0),
        draw(&mut mended(true, 1), 7.3, 250.0),
        "at DEPTH 1 the slip cannot change a pixel"
    );
    let slipped = draw(&mut original(true, 3), 1.0, 0.0);
    let difference = compare::compare(&draw(&mut mended(true, 3), 1.0, 0.0), &slipped, 2);
    eprintln!("the slip at DEPTH 3: {difference}");
    assert!(difference.differing_fraction > 0.01, "the GLSL keeps the original's slip: {difference}");
}

#[test]
fn options_change_the_glsl_frame() {
    // Guards the defines: if the host dropped them, these would be equal.
    let seed = draw(&mut original(true, 3), 1.0, 0.0);
    assert_ne!(seed, draw(&mut original(false, 3), 1.0, 0.0), "ANTIALIASING_ENABLED reaches the GLSL");
    assert_ne!(seed, draw(&mut original(true, 1), 1.0, 0.0), "DEPTH reaches the GLSL");
}

#[test]
fn a_shader_naga_cannot_take_is_reported_not_panicked() {
    let broken = ORIGINAL_GLSL.replace("float intersectSphere(", "float intersectSphere(undeclaredType x, ");
    let error =
        ShadertoyHost::new(&gpu().device, FRAME_FORMAT, &broken, &[]).err().expect("a broken shader is refused");
    assert!(error.to_string().contains("undeclaredType"), "the diagnostic names the culprit: {error}");
}
