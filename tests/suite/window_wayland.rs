//! The demo window on Wayland, where most Linux desktops are: under
//! weston's headless backend (its CPU renderer, its desktop shell) it
//! starts, presents the scene, survives the compositor resizing it to the
//! whole output and back (`FULLSCREEN` switched live by saving its config)
//! and quits with no error on stderr (the decorations' note that no
//! desktop settings portal answered included).
//!
//! Needs weston and weston-screenshooter (Debian: weston); `scripts/test.sh`
//! installs them.

use std::io::Read as _;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use crate::common::scratch_dir;

/// The output's size.
const OUTPUT: (u32, u32) = (640, 360);

/// A private weston, headless, stopped when dropped: its sockets live in a
/// runtime folder of its own.
struct Weston {
    child: Child,
    runtime: tempfile::TempDir,
}

const SOCKET: &str = "wayland-spheres-test";

impl Weston {
    fn start() -> Self {
        let runtime = scratch_dir("wayland-runtime");
        // Wayland wants its runtime folder private.
        std::fs::set_permissions(runtime.path(), std::os::unix::fs::PermissionsExt::from_mode(0o700)).unwrap();
        let child = Command::new("weston")
            .args([
                "--backend=headless-backend.so",
                "--use-pixman",
                &format!("--width={}", OUTPUT.0),
                &format!("--height={}", OUTPUT.1),
                &format!("--socket={SOCKET}"),
                "--no-config",
                // The screenshot protocol is behind --debug.
                "--debug",
            ])
            .env("XDG_RUNTIME_DIR", runtime.path())
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap_or_else(|error| panic!("cannot start weston ({error}): install it with scripts/test.sh"));
        let weston = Self { child, runtime };
        let socket = weston.runtime.path().join(SOCKET);
        wait_until(Duration::from_secs(20), "weston's socket", || socket.exists());
        weston
    }

    /// `program` as a client of this weston, with no X display to fall
    /// back to.
    fn command(&self, program: &str) -> Command {
        let mut command = Command::new(program);
        command.env_remove("DISPLAY").env("WAYLAND_DISPLAY", SOCKET).env("XDG_RUNTIME_DIR", self.runtime.path());
        command
    }

    /// The output's pixels, through weston-screenshooter (into `dir`).
    fn screenshot(&self, dir: &Path) -> image::RgbImage {
        let before: Vec<_> = pngs(dir);
        let status = self.command("weston-screenshooter").current_dir(dir).stderr(Stdio::null()).status();
        assert!(status.is_ok_and(|status| status.success()), "weston-screenshooter failed");
        let shot = pngs(dir).into_iter().find(|path| !before.contains(path)).expect("a new screenshot");
        let image = image::open(&shot).expect("a PNG").to_rgb8();
        std::fs::remove_file(shot).unwrap();
        image
    }
}

impl Drop for Weston {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn pngs(dir: &Path) -> Vec<std::path::PathBuf> {
    std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|entry| entry.ok().map(|entry| entry.path()))
        .filter(|path| path.extension().is_some_and(|extension| extension == "png"))
        .collect()
}

fn wait_until(limit: Duration, what: &str, mut done: impl FnMut() -> bool) {
    let start = Instant::now();
    while !done() {
        assert!(start.elapsed() < limit, "timed out after {limit:?} waiting for {what}");
        std::thread::sleep(Duration::from_millis(100));
    }
}

/// How many pixels of `shot` differ from the empty desktop `desktop`, and
/// how many of them differ between `shot` and `later` (the animation).
fn window_pixels(desktop: &image::RgbImage, shot: &image::RgbImage, later: &image::RgbImage) -> (usize, usize) {
    let covered = desktop.pixels().zip(shot.pixels()).filter(|(a, b)| a != b).count();
    let moving = shot.pixels().zip(later.pixels()).filter(|(a, b)| a != b).count();
    (covered, moving)
}

/// The area of the box around the pixels that changed between two
/// screenshots: the animating frame's size, whatever else of the desktop
/// changed since it was captured (a busy machine can capture it before the
/// shell has drawn all of it).
fn moving_box(shot: &image::RgbImage, later: &image::RgbImage) -> usize {
    let (mut low, mut high) = ((u32::MAX, u32::MAX), (0, 0));
    for ((x, y, a), b) in shot.enumerate_pixels().zip(later.pixels()) {
        if a != b {
            low = (low.0.min(x), low.1.min(y));
            high = (high.0.max(x), high.1.max(y));
        }
    }
    if low.0 > high.0 {
        0
    } else {
        ((high.0 - low.0 + 1) * (high.1 - low.1 + 1)) as usize
    }
}

#[test]
fn on_wayland_the_window_presents_and_survives_the_compositor_resizing_it() {
    let weston = Weston::start();
    let scratch = scratch_dir("wayland");
    let dir = scratch.path();
    let config = dir.join("window.toml");
    std::fs::write(&config, "ANTIALIASING_ENABLED = false\n").unwrap();
    // The empty desktop, once the shell has drawn it: two screenshots alike,
    // and not of one colour (before the shell draws, the output is blank).
    let mut desktop = weston.screenshot(dir);
    wait_until(Duration::from_secs(20), "the desktop to be drawn", || {
        let again = weston.screenshot(dir);
        let drawn = again.pixels().any(|pixel| pixel != again.get_pixel(0, 0));
        std::mem::replace(&mut desktop, again) == desktop && drawn
    });
    let mut app = weston
        .command(env!("CARGO_BIN_EXE_spheres"))
        .args(["--size", "160x90", "--config", config.to_str().unwrap()])
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the spheres binary starts");
    let alive = |app: &mut Child| app.try_wait().unwrap().is_none();
    // Windowed: a 160×90 window and its decorations, animating.
    let mut shots = (desktop.clone(), desktop.clone());
    wait_until(Duration::from_secs(60), "the window to show frames", || {
        assert!(alive(&mut app), "spheres exited before it showed a frame");
        shots = (weston.screenshot(dir), weston.screenshot(dir));
        let (covered, moving) = window_pixels(&desktop, &shots.0, &shots.1);
        covered > 160 * 90 && moving > 100
    });
    let windowed = moving_box(&shots.0, &shots.1);
    let output = (OUTPUT.0 * OUTPUT.1) as usize;
    assert!(windowed < output / 4, "a 160×90 window's frame animates over {windowed} pixels");

    // FULLSCREEN saved: the compositor resizes the window to the output.
    std::fs::write(&config, "ANTIALIASING_ENABLED = false\nFULLSCREEN = true\n").unwrap();
    wait_until(Duration::from_secs(30), "the window to fill the output", || {
        assert!(alive(&mut app), "spheres exited when the compositor resized it");
        shots = (weston.screenshot(dir), weston.screenshot(dir));
        let (covered, moving) = window_pixels(&desktop, &shots.0, &shots.1);
        covered > output * 9 / 10 && moving > 1000
    });
    // And back into a window.
    std::fs::write(&config, "ANTIALIASING_ENABLED = false\nFULLSCREEN = false\n").unwrap();
    wait_until(Duration::from_secs(30), "the window to shrink back", || {
        assert!(alive(&mut app), "spheres exited when it left fullscreen");
        shots = (weston.screenshot(dir), weston.screenshot(dir));
        let (_, moving) = window_pixels(&desktop, &shots.0, &shots.1);
        moving_box(&shots.0, &shots.1) < output / 4 && moving > 100
    });

    let _ = app.kill();
    let _ = app.wait();
    let mut stderr = String::new();
    app.stderr.take().unwrap().read_to_string(&mut stderr).unwrap();
    assert!(!stderr.contains("ERROR") && !stderr.contains("panicked"), "spheres on Wayland said: {stderr}");
    assert!(!stderr.contains("Settings Portal"), "{stderr}");
}
