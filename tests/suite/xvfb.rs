//! The harness of the window tests: a private Xvfb server with lavapipe,
//! the demo started in it and driven with real X input through xdotool,
//! its title and screen read back.
//!
//! Needs `Xvfb`, `xdotool` and `xwd` (Debian: xvfb, xdotool, x11-apps);
//! `scripts/test.sh` installs them.

use std::io::Read as _;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// A private X server, stopped when dropped. One at a time: two servers
/// started at the same instant were seen to race for one display.
pub struct Xvfb {
    child: Child,
    display: String,
    _one_at_a_time: std::sync::MutexGuard<'static, ()>,
}

static ONE_SERVER: std::sync::Mutex<()> = std::sync::Mutex::new(());

impl Xvfb {
    pub fn start() -> Self {
        // -displayfd: Xvfb picks a free display itself and writes its number
        // to stdout once it accepts connections, so stale sockets of killed
        // servers and parallel tests cannot collide.
        let guard = ONE_SERVER.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        let mut child = Command::new("Xvfb")
            // -noreset: by default the server resets whenever its last client
            // leaves, and a connection made during the reset fails.
            .args(["-displayfd", "1", "-noreset", "-screen", "0", "640x480x24", "-nolisten", "tcp"])
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .unwrap_or_else(|error| {
                panic!("cannot start Xvfb ({error}): install it with scripts/test.sh or apt-get install xvfb")
            });
        let mut stdout = child.stdout.take().unwrap();
        let mut number = String::new();
        let mut byte = [0u8; 1];
        while stdout.read(&mut byte).unwrap_or(0) == 1 && byte[0] != b'\n' {
            number.push(byte[0] as char);
        }
        assert!(!number.trim().is_empty(), "Xvfb did not report its display");
        Self { child, display: format!(":{}", number.trim()), _one_at_a_time: guard }
    }

    pub fn command(&self, program: &str) -> Command {
        let mut command = Command::new(program);
        command.env("DISPLAY", &self.display);
        command
    }

    pub fn xdotool(&self, args: &[&str]) -> String {
        let output = self
            .command("xdotool")
            .args(args)
            .output()
            .unwrap_or_else(|error| panic!("cannot run xdotool ({error}): apt-get install xdotool"));
        String::from_utf8_lossy(&output.stdout).trim().to_string()
    }

    /// The root window's pixels as RGB, read through xwd.
    pub fn screenshot(&self) -> image::RgbImage {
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
        // SIGTERM lets Xvfb remove its socket and lock file; SIGKILL would not.
        let _ = Command::new("kill").arg(self.child.id().to_string()).status();
        let _ = self.child.wait();
    }
}

pub fn wait_until(timeout: Duration, what: &str, mut condition: impl FnMut() -> bool) {
    let start = Instant::now();
    while !condition() {
        assert!(start.elapsed() < timeout, "timed out after {timeout:?} waiting for {what}");
        std::thread::sleep(Duration::from_millis(100));
    }
}

/// Decodes a 24-bit-depth, 32-bits-per-pixel ZPixmap XWD dump (what xwd
/// writes for Xvfb's default visual).
pub fn parse_xwd(bytes: &[u8]) -> image::RgbImage {
    let field = |index: usize| u32::from_be_bytes(bytes[index * 4..index * 4 + 4].try_into().unwrap()) as usize;
    let (header_size, width, height) = (field(0), field(4) as u32, field(5) as u32);
    let (byte_order, bits_per_pixel, bytes_per_line, colour_count) = (field(7), field(11), field(12), field(19));
    assert_eq!(bits_per_pixel, 32, "unexpected XWD pixel size");
    let data = &bytes[header_size + colour_count * 12..];
    image::RgbImage::from_fn(width, height, |x, y| {
        let at = y as usize * bytes_per_line + x as usize * 4;
        let pixel = &data[at..at + 4];
        // LSB first: B, G, R, unused.
        if byte_order == 0 {
            image::Rgb([pixel[2], pixel[1], pixel[0]])
        } else {
            image::Rgb([pixel[1], pixel[2], pixel[3]])
        }
    })
}

/// Checks that the window's area shows a rendered room, not a blank or
/// black surface: many distinct colours and a mid-range mean brightness.
pub fn assert_shows_the_scene(screen: &image::RgbImage, width: u32, height: u32, when: &str) {
    let window = image::imageops::crop_imm(screen, 0, 0, width, height).to_image();
    let mut colours: Vec<[u8; 3]> = window.pixels().map(|pixel| pixel.0).collect();
    let mean = colours.iter().map(|c| u64::from(c[0]) + u64::from(c[1]) + u64::from(c[2])).sum::<u64>() as f64
        / (3.0 * colours.len() as f64);
    colours.sort_unstable();
    colours.dedup();
    if colours.len() < 200 || !(15.0..240.0).contains(&mean) {
        let path = std::env::temp_dir().join(format!("spheres-window-{when}.png"));
        screen.save(&path).ok();
        panic!(
            "{when}: the window does not show the scene ({} colours, mean {mean:.0}); screen in {}",
            colours.len(),
            path.display()
        );
    }
}

pub fn window_area(screen: &image::RgbImage, width: u32, height: u32) -> image::RgbImage {
    image::imageops::crop_imm(screen, 0, 0, width, height).to_image()
}

/// Waits until the title contains `text` (the title follows the frames).
pub fn wait_for_title(xvfb: &Xvfb, window: &str, text: &str) {
    wait_until(Duration::from_secs(30), &format!("the title to show {text:?}"), || {
        xvfb.xdotool(&["getwindowname", window]).contains(text)
    });
}

/// The screenshot S wrote into `dir` (`spheres-<milliseconds>.png`), if any.
pub fn find_screenshot(dir: &std::path::Path) -> Option<std::path::PathBuf> {
    std::fs::read_dir(dir).unwrap().filter_map(|entry| entry.ok().map(|entry| entry.path())).find(|path| {
        path.extension().is_some_and(|extension| extension == "png")
            && path.file_name().is_some_and(|name| name.to_string_lossy().starts_with("spheres-"))
    })
}

/// The demo running under an Xvfb, with its window found.
pub struct Demo {
    pub app: Child,
    pub window: String,
}

impl Demo {
    /// Starts `spheres ARGS` in `dir` and waits until its window shows
    /// frames. The frame budget keeps its measured costs in `dir` too.
    pub fn launch(xvfb: &Xvfb, args: &[&str], dir: &std::path::Path, env: &[(&str, &str)]) -> Self {
        let mut app = xvfb
            .command(env!("CARGO_BIN_EXE_spheres"))
            .args(args)
            .envs(env.iter().copied())
            .env("XDG_RUNTIME_DIR", std::env::var("XDG_RUNTIME_DIR").unwrap_or_else(|_| "/tmp".into()))
            .env("SPHERES_CACHE_DIR", dir)
            .current_dir(dir)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("the spheres binary starts");
        let mut window = String::new();
        wait_until(Duration::from_secs(60), "the window to appear", || {
            if app.try_wait().unwrap().is_some() {
                let mut stderr = String::new();
                app.stderr.take().unwrap().read_to_string(&mut stderr).unwrap();
                panic!("spheres exited before its window appeared: {stderr}");
            }
            window = xvfb.xdotool(&["search", "--name", "Bouncing spheres"]).lines().next().unwrap_or("").to_string();
            !window.is_empty()
        });
        // The title shows a frame time once frames have been presented.
        wait_for_title(xvfb, &window, " ms ");
        Self { app, window }
    }

    /// Focuses the window and presses `key` (an xdotool key name).
    pub fn press(&self, xvfb: &Xvfb, key: &str) {
        xvfb.xdotool(&["windowfocus", "--sync", &self.window, "key", key]);
    }

    /// Presses Esc and returns stderr once the demo has exited with success.
    pub fn quit(&mut self, xvfb: &Xvfb) -> String {
        self.press(xvfb, "Escape");
        let mut status = None;
        wait_until(Duration::from_secs(20), "spheres to quit on Esc", || {
            status = self.app.try_wait().unwrap();
            status.is_some()
        });
        let mut stderr = String::new();
        self.app.stderr.take().unwrap().read_to_string(&mut stderr).unwrap();
        assert!(status.unwrap().success(), "spheres failed: {stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
        stderr
    }
}

/// The median frame time the title shows (`Bouncing spheres · 31.1 ms (32
/// fps) · …`).
pub fn title_frame_ms(xvfb: &Xvfb, window: &str) -> Option<f64> {
    let title = xvfb.xdotool(&["getwindowname", window]);
    let (ms, unit) = title.split(" · ").nth(1)?.split_once(' ')?;
    unit.starts_with("ms").then(|| ms.parse().ok())?
}

/// The median of `values`, by the project's one rule.
pub fn median_of(values: Vec<f64>) -> f64 {
    spheres::statistics::median_of(&values)
}
