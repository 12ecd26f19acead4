//! The real demo window under a private Xvfb server with lavapipe, driven
//! with real X input through xdotool: it opens and shows the scene, survives
//! a drag, a resize to 1×1, a resize storm and an unmap/map (what a
//! minimize does to a window), still shows the scene afterwards, and quits
//! cleanly on Esc.
//!
//! Needs `Xvfb`, `xdotool` and `xwd` (Debian: xvfb, xdotool, x11-apps);
//! `scripts/test.sh` installs them.

use std::io::Read as _;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// A private X server, stopped when dropped.
struct Xvfb {
    child: Child,
    display: String,
}

impl Xvfb {
    fn start() -> Self {
        // A display number unlikely to clash with a developer's own servers.
        let number = 100 + std::process::id() % 800;
        let display = format!(":{number}");
        let child = Command::new("Xvfb")
            .args([display.as_str(), "-screen", "0", "640x480x24", "-nolisten", "tcp"])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap_or_else(|error| panic!("cannot start Xvfb ({error}): install it with scripts/test.sh or apt-get install xvfb"));
        let socket = format!("/tmp/.X11-unix/X{number}");
        wait_until(Duration::from_secs(10), "Xvfb to listen", || Path::new(&socket).exists());
        Self { child, display }
    }

    fn command(&self, program: &str) -> Command {
        let mut command = Command::new(program);
        command.env("DISPLAY", &self.display);
        command
    }

    fn xdotool(&self, args: &[&str]) -> String {
        let output = self
            .command("xdotool")
            .args(args)
            .output()
            .unwrap_or_else(|error| panic!("cannot run xdotool ({error}): apt-get install xdotool"));
        String::from_utf8_lossy(&output.stdout).trim().to_string()
    }

    /// The root window's pixels as RGB, read through xwd.
    fn screenshot(&self) -> image::RgbImage {
        let output = self
            .command("xwd")
            .args(["-root", "-silent"])
            .output()
            .unwrap_or_else(|error| panic!("cannot run xwd ({error}): apt-get install x11-apps"));
        parse_xwd(&output.stdout)
    }
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn wait_until(timeout: Duration, what: &str, mut condition: impl FnMut() -> bool) {
    let start = Instant::now();
    while !condition() {
        assert!(start.elapsed() < timeout, "timed out after {timeout:?} waiting for {what}");
        std::thread::sleep(Duration::from_millis(100));
    }
}

/// Decodes a 24-bit-depth, 32-bits-per-pixel ZPixmap XWD dump (what xwd
/// writes for Xvfb's default visual).
fn parse_xwd(bytes: &[u8]) -> image::RgbImage {
    let field = |index: usize| u32::from_be_bytes(bytes[index * 4..index * 4 + 4].try_into().unwrap()) as usize;
    let (header_size, width, height) = (field(0), field(4) as u32, field(5) as u32);
    let (byte_order, bits_per_pixel, bytes_per_line, colour_count) = (field(7), field(11), field(12), field(19));
    assert_eq!(bits_per_pixel, 32, "unexpected XWD pixel size");
    let data = &bytes[header_size + colour_count * 12..];
    image::RgbImage::from_fn(width, height, |x, y| {
        let at = y as usize * bytes_per_line + x as usize * 4;
        let pixel = &data[at..at + 4];
        // LSB first: B, G, R, unused.
        if byte_order == 0 { image::Rgb([pixel[2], pixel[1], pixel[0]]) } else { image::Rgb([pixel[1], pixel[2], pixel[3]]) }
    })
}

/// Checks that the window's area shows a rendered room, not a blank or
/// black surface: many distinct colours and a mid-range mean brightness.
fn assert_shows_the_scene(screen: &image::RgbImage, width: u32, height: u32, when: &str) {
    let window = image::imageops::crop_imm(screen, 0, 0, width, height).to_image();
    let mut colours: Vec<[u8; 3]> = window.pixels().map(|pixel| pixel.0).collect();
    let mean = colours.iter().map(|c| u64::from(c[0]) + u64::from(c[1]) + u64::from(c[2])).sum::<u64>() as f64
        / (3.0 * colours.len() as f64);
    colours.sort_unstable();
    colours.dedup();
    if colours.len() < 200 || !(15.0..240.0).contains(&mean) {
        let path = std::env::temp_dir().join(format!("spheres-window-{when}.png"));
        screen.save(&path).ok();
        panic!("{when}: the window does not show the scene ({} colours, mean {mean:.0}); screen in {}", colours.len(), path.display());
    }
}

#[test]
fn the_window_shows_the_scene_and_survives_drag_resize_and_minimize() {
    let xvfb = Xvfb::start();
    let (width, height) = (320, 180);
    let mut app = xvfb
        .command(env!("CARGO_BIN_EXE_spheres"))
        .args(["--size", &format!("{width}x{height}")])
        .env("XDG_RUNTIME_DIR", std::env::var("XDG_RUNTIME_DIR").unwrap_or_else(|_| "/tmp".into()))
        .current_dir(std::env::temp_dir())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the spheres binary starts");

    let mut window = String::new();
    wait_until(Duration::from_secs(60), "the window to appear", || {
        assert!(app.try_wait().unwrap().is_none(), "spheres exited before its window appeared");
        window = xvfb.xdotool(&["search", "--name", "Bouncing spheres"]).lines().next().unwrap_or("").to_string();
        !window.is_empty()
    });
    // The title shows a frame time once frames have been presented.
    wait_until(Duration::from_secs(60), "the first frames", || xvfb.xdotool(&["getwindowname", &window]).contains(" ms "));
    assert_shows_the_scene(&xvfb.screenshot(), width, height, "after-start");

    // A drag with the left button, as a user steers the camera.
    xvfb.xdotool(&["mousemove", "100", "90", "mousedown", "1", "mousemove", "160", "95", "sleep", "0.3", "mousemove", "220", "100", "mouseup", "1"]);
    // A sliver, then a storm of sizes, then an unmap/map as a minimize does.
    xvfb.xdotool(&["windowsize", &window, "1", "1", "sleep", "0.5"]);
    for (w, h) in [(2, 300), (300, 2), (640, 480), (17, 33), (1, 1), (500, 90)] {
        xvfb.xdotool(&["windowsize", &window, &w.to_string(), &h.to_string()]);
    }
    xvfb.xdotool(&["windowminimize", &window, "sleep", "0.3"]);
    xvfb.xdotool(&["windowunmap", &window, "sleep", "1", "windowmap", &window]);
    xvfb.xdotool(&["windowsize", &window, &width.to_string(), &height.to_string(), "sleep", "2"]);
    assert!(app.try_wait().unwrap().is_none(), "spheres died during resizing and minimizing");
    assert!(
        xvfb.xdotool(&["getwindowname", &window]).contains(&format!("{width}×{height}")),
        "the title reports the restored size"
    );
    assert_shows_the_scene(&xvfb.screenshot(), width, height, "after-resize");

    // Esc quits with success.
    xvfb.xdotool(&["windowfocus", "--sync", &window, "key", "Escape"]);
    let mut status = None;
    wait_until(Duration::from_secs(20), "spheres to quit on Esc", || {
        status = app.try_wait().unwrap();
        status.is_some()
    });
    let mut stderr = String::new();
    app.stderr.take().unwrap().read_to_string(&mut stderr).unwrap();
    assert!(status.unwrap().success(), "spheres failed: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}
