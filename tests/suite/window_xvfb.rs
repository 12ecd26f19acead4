//! The real demo window under a private Xvfb server with lavapipe, driven
//! with real X input through xdotool: it opens and shows the scene, survives
//! a drag, a resize to 1×1, a resize storm and an unmap/map (what a
//! minimize does to a window), still shows the scene afterwards, and quits
//! cleanly on Esc.
//!
//! Needs `Xvfb`, `xdotool` and `xwd` (Debian: xvfb, xdotool, x11-apps);
//! `scripts/test.sh` installs them.

use crate::common::scratch_dir;
use crate::xvfb::*;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

#[test]
fn the_keys_pause_steer_toggle_and_save_a_screenshot_that_reproduces() {
    let xvfb = Xvfb::start();
    let (width, height) = (320, 180);
    let scratch = scratch_dir("window-keys");
    let dir = scratch.path();
    let mut demo =
        Demo::launch(&xvfb, &["--size", &format!("{width}x{height}"), "--set", "ANTIALIASING_ENABLED=false"], dir, &[]);
    let window = demo.window.clone();
    let key = |name: &str| demo.press(&xvfb, name);

    // Space pauses: the frame stands still.
    key("space");
    wait_for_title(&xvfb, &window, "paused");
    std::thread::sleep(Duration::from_millis(500));
    let paused = window_area(&xvfb.screenshot(), width, height);
    std::thread::sleep(Duration::from_millis(700));
    assert_eq!(paused, window_area(&xvfb.screenshot(), width, height), "a paused frame changes");

    // A drag while paused steers the camera: the still frame changes.
    xvfb.xdotool(&[
        "mousemove",
        "60",
        "90",
        "mousedown",
        "1",
        "mousemove",
        "150",
        "90",
        "sleep",
        "0.3",
        "mousemove",
        "260",
        "90",
        "sleep",
        "0.5",
        "mouseup",
        "1",
        "sleep",
        "0.7",
    ]);
    let steered = window_area(&xvfb.screenshot(), width, height);
    assert_ne!(paused, steered, "dragging did not move the camera");

    // A toggles antialiasing, Up and Down change DEPTH; the title says so.
    key("a");
    wait_for_title(&xvfb, &window, "AA on");
    key("Up");
    key("Up");
    wait_for_title(&xvfb, &window, "DEPTH 5");
    key("Down");
    wait_for_title(&xvfb, &window, "DEPTH 4");

    // S saves the frame on screen with its provenance; `spheres render` with
    // the recorded command draws the same pixels.
    key("s");
    wait_for_title(&xvfb, &window, "saved spheres-");
    let screenshot = find_screenshot(dir).expect("a screenshot PNG in the working directory");
    let saved = image::open(&screenshot).unwrap().to_rgb8();
    let on_screen = window_area(&xvfb.screenshot(), width, height);
    assert_eq!(saved.dimensions(), (width, height));
    let chunks = spheres::output::read_png_text(&screenshot).unwrap();
    let command = chunks.iter().find(|(k, _)| k == "spheres.command").map(|(_, v)| v.clone()).unwrap();
    assert!(command.contains("ANTIALIASING_ENABLED=true") && command.contains("DEPTH=4"), "{command}");
    let again = dir.join("again.png");
    let mut args: Vec<String> = command.split_whitespace().skip(1).map(str::to_string).collect();
    args.extend(["--out".to_string(), again.to_str().unwrap().to_string()]);
    let status = Command::new(env!("CARGO_BIN_EXE_spheres")).args(&args).stderr(Stdio::null()).status().unwrap();
    assert!(status.success(), "{command}");
    assert_eq!(image::open(&again).unwrap().to_rgb8(), saved, "the recorded command reproduces the screenshot");
    // And the screenshot is what the window shows (paused, so the same instant).
    let differing = saved.pixels().zip(on_screen.pixels()).filter(|(a, b)| a != b).count();
    assert!(
        differing * 1000 <= (width * height) as usize,
        "{differing} pixels differ between the window and its screenshot"
    );

    // R restarts time at 0 (still paused): a new screenshot says so.
    std::fs::remove_file(&screenshot).unwrap();
    key("r");
    std::thread::sleep(Duration::from_millis(300));
    key("s");
    wait_until(Duration::from_secs(20), "a second screenshot", || find_screenshot(dir).is_some());
    let restarted = find_screenshot(dir).unwrap();
    wait_until(Duration::from_secs(10), "the screenshot to be written", || {
        spheres::output::read_png_text(&restarted).is_ok()
    });
    let chunks = spheres::output::read_png_text(&restarted).unwrap();
    assert!(chunks.iter().any(|(k, v)| k == "spheres.time" && v == "0"), "after R: {chunks:?}");

    // Space resumes: the frame moves again.
    key("space");
    std::thread::sleep(Duration::from_millis(1500));
    assert_ne!(on_screen, window_area(&xvfb.screenshot(), width, height), "resuming did not animate");

    demo.quit(&xvfb);
}

#[test]
fn the_window_shows_the_scene_and_survives_drag_resize_and_minimize() {
    let xvfb = Xvfb::start();
    let (width, height) = (320, 180);
    let mut demo = Demo::launch(&xvfb, &["--size", &format!("{width}x{height}")], &std::env::temp_dir(), &[]);
    let window = demo.window.clone();
    assert_shows_the_scene(&xvfb.screenshot(), width, height, "after-start");

    // A drag with the left button, as a user steers the camera.
    xvfb.xdotool(&[
        "mousemove",
        "100",
        "90",
        "mousedown",
        "1",
        "mousemove",
        "160",
        "95",
        "sleep",
        "0.3",
        "mousemove",
        "220",
        "100",
        "mouseup",
        "1",
    ]);
    // A sliver, then a storm of sizes, then an unmap/map as a minimize does.
    xvfb.xdotool(&["windowsize", &window, "1", "1", "sleep", "0.5"]);
    for (w, h) in [(2, 300), (300, 2), (640, 480), (17, 33), (1, 1), (500, 90)] {
        xvfb.xdotool(&["windowsize", &window, &w.to_string(), &h.to_string()]);
    }
    xvfb.xdotool(&["windowminimize", &window, "sleep", "0.3"]);
    xvfb.xdotool(&["windowunmap", &window, "sleep", "1", "windowmap", &window]);
    xvfb.xdotool(&["windowsize", &window, &width.to_string(), &height.to_string(), "sleep", "2"]);
    assert!(demo.app.try_wait().unwrap().is_none(), "spheres died during resizing and minimizing");
    assert!(
        xvfb.xdotool(&["getwindowname", &window]).contains(&format!("{width}×{height}")),
        "the title reports the restored size"
    );
    assert_shows_the_scene(&xvfb.screenshot(), width, height, "after-resize");

    // Esc quits with success.
    demo.quit(&xvfb);
}

#[test]
fn the_compute_pass_shows_the_scene_through_resizes() {
    let xvfb = Xvfb::start();
    let (width, height) = (320, 180);
    let args = ["--size", &format!("{width}x{height}"), "--set", "PASS=compute", "--set", "ANTIALIASING_ENABLED=false"];
    let mut demo = Demo::launch(&xvfb, &args, &std::env::temp_dir(), &[]);
    let window = demo.window.clone();
    assert_shows_the_scene(&xvfb.screenshot(), width, height, "compute-after-start");
    // Each new size rebuilds the storage texture the compute entry point writes.
    for (w, h) in [(1, 1), (333, 187), (17, 33), (width, height)] {
        xvfb.xdotool(&["windowsize", &window, &w.to_string(), &h.to_string(), "sleep", "0.5"]);
    }
    std::thread::sleep(Duration::from_secs(1));
    assert!(demo.app.try_wait().unwrap().is_none(), "spheres died while resizing the compute pass");
    assert_shows_the_scene(&xvfb.screenshot(), width, height, "compute-after-resize");
    demo.quit(&xvfb);
}

#[test]
fn a_config_edit_applies_live_and_a_broken_one_is_reported_and_survived() {
    let xvfb = Xvfb::start();
    let scratch = scratch_dir("window-config");
    let dir = scratch.path();
    let config = dir.join("live.toml");
    std::fs::write(&config, "ANTIALIASING_ENABLED = false\nDEPTH = 3\n").unwrap();
    let mut demo =
        Demo::launch(&xvfb, &["--size", "160x90", "--config", config.to_str().unwrap()], &std::env::temp_dir(), &[]);
    let window = demo.window.clone();
    wait_for_title(&xvfb, &window, "DEPTH 3");

    std::fs::write(&config, "ANTIALIASING_ENABLED = false\nDEPTH = 0\n").unwrap();
    wait_for_title(&xvfb, &window, "config error");
    let title = xvfb.xdotool(&["getwindowname", &window]);
    let refusal = spheres::config::refusal_of("DEPTH=0").unwrap();
    assert!(title.contains(&refusal) && title.contains("DEPTH 3"), "{title}");
    std::thread::sleep(Duration::from_millis(500));
    assert!(demo.app.try_wait().unwrap().is_none(), "a broken edit stopped spheres");

    std::fs::write(&config, "ANTIALIASING_ENABLED = false\nDEPTH = 6\n").unwrap();
    wait_for_title(&xvfb, &window, "DEPTH 6");
    assert!(!xvfb.xdotool(&["getwindowname", &window]).contains("config error"));

    let stderr = demo.quit(&xvfb);
    assert!(stderr.contains(&format!("live.toml:2:1: {refusal}")), "the error is on stderr too: {stderr}");
}

#[test]
fn continuous_keys_apply_without_a_build_and_a_discrete_one_builds_once() {
    let xvfb = Xvfb::start();
    let scratch = scratch_dir("window-live-keys");
    let dir = scratch.path();
    let config = dir.join("live.toml");
    let contents =
        |fov: f64, depth: u32| format!("ANTIALIASING_ENABLED = false\nSTART_FOV = {fov:.1}\nDEPTH = {depth}\n");
    std::fs::write(&config, contents(90.0, 3)).unwrap();
    let log = [("RUST_LOG", "spheres=info")];
    let mut demo = Demo::launch(&xvfb, &["--size", "160x90", "--config", config.to_str().unwrap()], dir, &log);
    // Paused, the frame changes only where an option changes it.
    demo.press(&xvfb, "space");
    wait_for_title(&xvfb, &demo.window, "paused");
    let before = window_area(&xvfb.screenshot(), 160, 90);
    // Ten edits of START_FOV in six seconds, each seen by the watcher
    // (which reads the file every 250 ms).
    for edit in 0..10 {
        std::fs::write(&config, contents(60.0 + 2.0 * f64::from(edit), 3)).unwrap();
        std::thread::sleep(Duration::from_millis(600));
    }
    let after = window_area(&xvfb.screenshot(), 160, 90);
    assert_ne!(before, after, "START_FOV changed the frame");
    std::fs::write(&config, contents(78.0, 5)).unwrap();
    wait_for_title(&xvfb, &demo.window, "DEPTH 5");
    let stderr = demo.quit(&xvfb);
    let lines = |text: &str| stderr.lines().filter(|line| line.contains(text)).collect::<Vec<_>>();
    assert_eq!(lines("options changed: START_FOV").len(), 10, "every edit applied: {stderr}");
    let builds = lines("built tracer");
    assert_eq!(builds.len(), 2, "one build at start and one for DEPTH, none for START_FOV: {stderr}");
    assert!(builds[0].contains("for the first frame"), "{}", builds[0]);
    assert!(builds[1].contains("DEPTH 3 → 5") && builds[1].contains(" ms"), "{}", builds[1]);
}

#[test]
fn a_shader_file_reloads_on_save_and_a_broken_one_keeps_the_last_good() {
    let xvfb = Xvfb::start();
    let scratch = scratch_dir("window-shader");
    let dir = scratch.path();
    let shader = dir.join("live.wgsl");
    let shipped = &spheres::render::WgslSource::embedded().listing();
    std::fs::write(&shader, shipped).unwrap();
    let mut demo = Demo::launch(
        &xvfb,
        &["--size", "160x90", "--set", "ANTIALIASING_ENABLED=false", "--shader", shader.to_str().unwrap()],
        dir,
        &[],
    );
    let window = demo.window.clone();

    std::fs::write(&shader, shipped.replacen("fn trace(", "fn trace(;", 1)).unwrap();
    wait_for_title(&xvfb, &window, "shader error");
    assert!(demo.app.try_wait().unwrap().is_none(), "a broken shader stopped spheres");
    assert_shows_the_scene(&xvfb.screenshot(), 160, 90, "broken-shader");

    // A shader that draws only the background: the window turns magenta.
    let magenta = shipped
        .replace(
            "const BACKGROUND_COLOUR: vec3<f32> = vec3<f32>(0.2, 0.2, 0.2);",
            "const BACKGROUND_COLOUR: vec3<f32> = vec3<f32>(1.0, 0.0, 1.0);",
        )
        .replace(
            "fn closest_hit(scene: Scene, origin: vec3<f32>, direction: vec3<f32>) -> Hit {",
            "fn closest_hit(scene: Scene, origin: vec3<f32>, direction: vec3<f32>) -> Hit {\n    return Hit(-1, NO_HIT, scene_sphere(scene, 0u));",
        );
    std::fs::write(&shader, magenta).unwrap();
    wait_for_title(&xvfb, &window, "reloaded");
    std::thread::sleep(Duration::from_millis(300));
    let screen = window_area(&xvfb.screenshot(), 160, 90);
    assert!(screen.pixels().all(|pixel| pixel.0 == [255, 0, 255]), "the reloaded shader is not on screen");

    // S saves what is on screen, the reloaded shader's frame, and records the file.
    demo.press(&xvfb, "s");
    wait_for_title(&xvfb, &window, "saved spheres-");
    let saved = find_screenshot(dir).expect("a screenshot");
    assert!(image::open(&saved).unwrap().to_rgb8().pixels().all(|pixel| pixel.0 == [255, 0, 255]));
    let chunks = spheres::output::read_png_text(&saved).unwrap();
    assert!(chunks.iter().any(|(k, v)| k == "spheres.shader" && v.ends_with("live.wgsl")), "{chunks:?}");

    let stderr = demo.quit(&xvfb);
    let line = shipped.lines().position(|line| line.starts_with("fn trace(")).unwrap() + 1;
    assert!(stderr.contains(&format!("live.wgsl:{line}:10")), "naga's diagnostic on stderr: {stderr}");
}

#[test]
fn a_lost_device_is_recovered_and_the_scene_comes_back() {
    let xvfb = Xvfb::start();
    let mut demo = Demo::launch(
        &xvfb,
        &["--size", "160x90", "--set", "ANTIALIASING_ENABLED=false"],
        &std::env::temp_dir(),
        &[("SPHERES_TEST_KEYS", "1")],
    );
    let window = demo.window.clone();
    // L (test builds only, through SPHERES_TEST_KEYS) destroys the device.
    demo.press(&xvfb, "l");
    wait_for_title(&xvfb, &window, "device was lost");
    std::thread::sleep(Duration::from_millis(1000));
    assert!(demo.app.try_wait().unwrap().is_none(), "spheres died with its device");
    assert_shows_the_scene(&xvfb.screenshot(), 160, 90, "after-device-loss");

    demo.quit(&xvfb);
}

#[test]
fn c_while_paused_converges_to_what_render_accumulate_draws() {
    let xvfb = Xvfb::start();
    let (width, height) = (160, 90);
    let scratch = scratch_dir("window-converge");
    let dir = scratch.path();
    let mut demo =
        Demo::launch(&xvfb, &["--size", &format!("{width}x{height}"), "--set", "ANTIALIASING_ENABLED=false"], dir, &[]);
    let window = demo.window.clone();
    let key = |name: &str| demo.press(&xvfb, name);
    // C while running only says to pause first.
    key("c");
    wait_for_title(&xvfb, &window, "pause with Space first");
    key("space");
    wait_for_title(&xvfb, &window, "paused");
    key("s");
    wait_for_title(&xvfb, &window, "saved spheres-");
    let screenshot = find_screenshot(dir).expect("a screenshot");
    let still = image::open(&screenshot).unwrap().to_rgb8();
    key("c");
    wait_for_title(&xvfb, &window, "converging: 64/64");
    std::thread::sleep(Duration::from_millis(300));
    let converged = window_area(&xvfb.screenshot(), width, height);
    assert_ne!(converged, still, "converging did not change the frame");

    // The same instant through `spheres render --accumulate 64`.
    let chunks = spheres::output::read_png_text(&screenshot).unwrap();
    let command = chunks.iter().find(|(k, _)| k == "spheres.command").map(|(_, v)| v.clone()).unwrap();
    let again = dir.join("accumulated.png");
    let mut args: Vec<String> = command.split_whitespace().skip(1).map(str::to_string).collect();
    args.extend(["--accumulate", "64", "--out", again.to_str().unwrap()].map(str::to_string));
    let status = Command::new(env!("CARGO_BIN_EXE_spheres")).args(&args).stderr(Stdio::null()).status().unwrap();
    assert!(status.success(), "{args:?}");
    let accumulated = image::open(&again).unwrap().to_rgb8();
    let worst = accumulated
        .pixels()
        .zip(converged.pixels())
        .map(|(a, b)| (0..3).map(|c| a[c].abs_diff(b[c])).max().unwrap())
        .max()
        .unwrap();
    assert!(worst <= 1, "the window's converged frame and render --accumulate 64 differ by {worst} levels");

    // Space resumes and ends the converging.
    key("space");
    wait_for_title(&xvfb, &window, "drag to steer");
    demo.quit(&xvfb);
}

/// The PNG that S wrote into `dir`, once it is complete, with its chunks.
fn saved_screenshot(dir: &std::path::Path) -> (std::path::PathBuf, Vec<(String, String)>) {
    wait_until(Duration::from_secs(20), "a screenshot", || find_screenshot(dir).is_some());
    let path = find_screenshot(dir).unwrap();
    wait_until(Duration::from_secs(10), "the screenshot to be written", || {
        spheres::output::read_png_text(&path).is_ok()
    });
    let chunks = spheres::output::read_png_text(&path).unwrap();
    (path, chunks)
}

/// Runs the `spheres render` command a screenshot records and asserts that
/// it draws the screenshot's pixels exactly.
fn assert_reproduces(dir: &std::path::Path, screenshot: &std::path::Path, chunks: &[(String, String)]) {
    let command = chunks.iter().find(|(k, _)| k == "spheres.command").map(|(_, v)| v.clone()).unwrap();
    let again = dir.join("again.png");
    let mut args: Vec<String> = command.split_whitespace().skip(1).map(str::to_string).collect();
    args.extend(["--out".to_string(), again.to_str().unwrap().to_string()]);
    let status = Command::new(env!("CARGO_BIN_EXE_spheres")).args(&args).stderr(Stdio::null()).status().unwrap();
    assert!(status.success(), "{command}");
    assert_eq!(
        image::open(&again).unwrap().to_rgb8(),
        image::open(screenshot).unwrap().to_rgb8(),
        "`{command}` draws the screenshot"
    );
}

#[test]
fn seeking_and_stepping_land_on_exact_render_frames() {
    let xvfb = Xvfb::start();
    let scratch = scratch_dir("window-player");
    let dir = scratch.path();
    let mut demo = Demo::launch(&xvfb, &["--size", "320x180", "--set", "ANTIALIASING_ENABLED=false"], dir, &[]);
    let window = demo.window.clone();
    let key = |name: &str| demo.press(&xvfb, name);
    key("space");
    wait_for_title(&xvfb, &window, "paused");
    key("r");
    key("Right");
    key("Right");
    key("shift+Right");
    key("period");
    key("period");
    key("comma");
    // 0 + 1 + 1 + 0.1 + 1/60 + 1/60 − 1/60, added as the clock adds them.
    let expected = ((((0.0 + 1.0) + 1.0) + 0.1) + 1.0 / 60.0 + 1.0 / 60.0) - 1.0 / 60.0;
    wait_for_title(&xvfb, &window, &format!("t {expected:.2} s"));
    key("s");
    let (screenshot, chunks) = saved_screenshot(dir);
    let time = chunks.iter().find(|(k, _)| k == "spheres.time").map(|(_, v)| v.clone()).unwrap();
    assert_eq!(time, expected.to_string(), "the stepped frame's time");
    assert_reproduces(dir, &screenshot, &chunks);
    // Speed: doubling past ×64 is refused with the reason; B reverses.
    for _ in 0..7 {
        key("bracketright");
    }
    wait_for_title(&xvfb, &window, "playback speed stays within");
    key("b");
    wait_for_title(&xvfb, &window, "×-64");
    // Running, a step is refused with the reason.
    key("space");
    key("period");
    wait_for_title(&xvfb, &window, "stepping works on a still frame");
    demo.quit(&xvfb);
}

#[test]
fn a_render_scale_traces_fewer_pixels_and_the_window_still_fills() {
    let xvfb = Xvfb::start();
    let scratch = scratch_dir("window-scale");
    let dir = scratch.path();
    let (width, height) = (320, 180);
    let mut demo = Demo::launch(&xvfb, &["--size", "320x180", "--set", "RENDER_SCALE=0.5"], dir, &[]);
    let window = demo.window.clone();
    wait_for_title(&xvfb, &window, "320×180 at scale 0.5");
    assert_shows_the_scene(&xvfb.screenshot(), width, height, "render-scale");
    // The whole window is drawn, to its last row and column.
    let screen = xvfb.screenshot();
    let corner = window_area(&screen, width, height);
    let bottom_right: Vec<u8> = (0..8).flat_map(|i| corner.get_pixel(width - 1 - i, height - 1).0).collect();
    assert!(bottom_right.iter().any(|&value| value > 20), "the bottom-right corner is black: {bottom_right:?}");
    // S saves the frame as the window shows it, traced at half the size
    // and filtered up, and `render` with the same RENDER_SCALE draws it.
    demo.press(&xvfb, "space");
    wait_for_title(&xvfb, &window, "paused");
    demo.press(&xvfb, "s");
    let (screenshot, chunks) = saved_screenshot(dir);
    assert!(chunks.iter().any(|(k, v)| k == "spheres.RENDER_SCALE" && v == "0.5"), "{chunks:?}");
    assert_eq!(image::open(&screenshot).unwrap().to_rgb8().dimensions(), (width, height));
    assert_reproduces(dir, &screenshot, &chunks);
    demo.quit(&xvfb);
}

#[test]
fn the_panel_changes_an_option_live_and_stays_out_of_screenshots() {
    let xvfb = Xvfb::start();
    let scratch = scratch_dir("window-panel");
    let dir = scratch.path();
    let (width, height) = (400, 300);
    let mut demo = Demo::launch(&xvfb, &["--size", "400x300", "--set", "ANTIALIASING_ENABLED=false"], dir, &[]);
    let window = demo.window.clone();
    demo.press(&xvfb, "space");
    wait_for_title(&xvfb, &window, "paused");
    std::thread::sleep(Duration::from_millis(500));
    let without = window_area(&xvfb.screenshot(), width, height);
    demo.press(&xvfb, "p");
    wait_until(Duration::from_secs(20), "the panel to show", || {
        window_area(&xvfb.screenshot(), width, height) != without
    });
    // Its first key, ANTIALIASING_ENABLED, is a checkbox at this place of a
    // 400×300 window (DejaVu Sans, egui 0.38); a click turns it on.
    xvfb.xdotool(&["mousemove", "204", "223", "click", "1"]);
    wait_for_title(&xvfb, &window, "AA on");
    // S with the panel open: the PNG is the frame, without the panel.
    std::thread::sleep(Duration::from_millis(500));
    let on_screen = window_area(&xvfb.screenshot(), width, height);
    demo.press(&xvfb, "s");
    let (screenshot, chunks) = saved_screenshot(dir);
    assert!(chunks.iter().any(|(k, v)| k == "spheres.ANTIALIASING_ENABLED" && v == "true"), "{chunks:?}");
    assert_reproduces(dir, &screenshot, &chunks);
    let saved = image::open(&screenshot).unwrap().to_rgb8();
    let panel_pixels = saved.pixels().zip(on_screen.pixels()).filter(|(a, b)| a != b).count();
    assert!(panel_pixels > (width * height / 10) as usize, "the panel is on screen but not in the PNG: {panel_pixels}");
    demo.quit(&xvfb);
}

#[test]
#[ignore = "timed: needs the machine to itself; scripts/test.sh runs it alone after the rest"]
fn dragging_a_continuous_slider_in_the_panel_keeps_the_frame_rate() {
    let xvfb = Xvfb::start();
    let scratch = scratch_dir("window-slider");
    let dir = scratch.path();
    let (width, height) = (400, 300);
    let log = [("RUST_LOG", "spheres=info,spheres::window::panel_layer=debug")];
    let mut demo = Demo::launch(&xvfb, &["--size", "400x300", "--set", "ANTIALIASING_ENABLED=false"], dir, &log);
    let window = demo.window.clone();
    let opened = Instant::now();
    let without = window_area(&xvfb.screenshot(), width, height);
    demo.press(&xvfb, "p");
    wait_until(Duration::from_secs(20), "the panel to show", || {
        window_area(&xvfb.screenshot(), width, height) != without
    });
    // START_FOV's slider handle is at this place of a 400×300 window
    // (DejaVu Sans, egui 0.38), under the frame-time graph. The mouse moves
    // over it alike with the button up (hovering, where egui lays the
    // panel out on every move) and down (dragging, where each move sets
    // START_FOV); steady phases, hovering and dragging alternate, so that
    // a busy moment of the machine weighs on all three alike.
    let (handle_x, handle_y) = (246, 271);
    let sweep = |times: &mut Vec<f64>| {
        for step in 0..12 {
            let x = handle_x - 24 + (step * 8) % 48;
            xvfb.xdotool(&["mousemove", &x.to_string(), &handle_y.to_string()]);
            std::thread::sleep(Duration::from_millis(100));
            if step % 3 == 2 {
                times.extend(title_frame_ms(&xvfb, &window));
            }
        }
    };
    let (mut steady, mut hovering, mut dragging) = (Vec::new(), Vec::new(), Vec::new());
    let rounds = 3;
    for _ in 0..rounds {
        for _ in 0..4 {
            std::thread::sleep(Duration::from_millis(300));
            steady.extend(title_frame_ms(&xvfb, &window));
        }
        sweep(&mut hovering);
        xvfb.xdotool(&["mousemove", &handle_x.to_string(), &handle_y.to_string(), "mousedown", "1"]);
        sweep(&mut dragging);
        xvfb.xdotool(&["mouseup", "1"]);
    }
    let stderr = demo.quit(&xvfb);
    let open_for = opened.elapsed();
    let fov_changes = stderr.lines().filter(|line| line.contains("options changed: START_FOV")).count();
    assert!(fov_changes >= 12, "the drags moved START_FOV ({fov_changes} changes): {stderr}");
    // The layer is drawn once a change and once a refresh (the clock and
    // the graph), not again for the passes egui asks for after each; and
    // besides those for the panel opening and, each round, the mouse
    // entering the slider, pressing it and letting it go.
    let drawn = stderr.lines().filter(|line| line.contains("panel layer drawn")).count();
    let refreshes = (open_for.as_secs_f64() / spheres::window::PANEL_REFRESH.as_secs_f64()).ceil() as usize;
    eprintln!("the panel's layer drawn {drawn} times for {fov_changes} changes and {refreshes} refreshes");
    assert!(
        drawn <= fov_changes + refreshes + 1 + 3 * rounds,
        "{drawn} drawings for {fov_changes} changes and {refreshes} refreshes"
    );
    let builds = stderr.lines().filter(|line| line.contains("built tracer")).count();
    assert_eq!(builds, 1, "only the first frame's build, none while dragging: {stderr}");
    let read = [&steady, &hovering, &dragging];
    assert!(read.iter().all(|times| times.len() >= 6), "titles read: {read:?}");
    let (steady, hovering, dragging) = (median_of(steady), median_of(hovering), median_of(dragging));
    eprintln!(
        "median frame time: steady {steady:.1} ms, hovering {hovering:.1} ms, dragging START_FOV {dragging:.1} ms"
    );
    assert!(hovering <= 1.3 * steady, "hovering over the panel {hovering:.1} ms against steady {steady:.1} ms");
    assert!(dragging <= 1.3 * steady, "dragging {dragging:.1} ms against steady {steady:.1} ms");
}

#[test]
fn each_present_mode_shows_frames_or_falls_back_with_a_note() {
    let xvfb = Xvfb::start();
    for mode in ["vsync", "immediate", "mailbox"] {
        let mut demo = Demo::launch(
            &xvfb,
            &["--size", "160x90", "--set", &format!("PRESENT_MODE={mode}")],
            &std::env::temp_dir(),
            &[],
        );
        assert_shows_the_scene(&xvfb.screenshot(), 160, 90, &format!("present-{mode}"));
        let stderr = demo.quit(&xvfb);
        let fell_back = stderr.contains(&format!("PRESENT_MODE \"{mode}\" is not offered"));
        eprintln!("PRESENT_MODE {mode}: {}", if fell_back { "not offered, fell back to vsync" } else { "offered" });
        assert!(mode != "vsync" || !fell_back, "vsync is always there: {stderr}");
    }
}
