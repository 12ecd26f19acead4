//! Every option, declared once: key, field, type, default, range, help and
//! who reads it. Everything else (the `Options` struct and its defaults,
//! `--help`, the example config, the README's table, the pipeline constants,
//! the provenance of a PNG, the browser page's settings, the window's panel)
//! is made from this table. Adding an option is one entry here, plus the
//! `override` of the same name in the shader when it `reaches: Constant`,
//! or a field of `LiveOptions` in the shader and of
//! [`crate::render::LiveUniforms`] when it `reaches: Uniform`.

use super::table::{choice_enum, option_table};
use super::ValueKind;

choice_enum! {
    /// How the shader intersects rays with spheres.
    pub enum Intersection {
        /// Relative to the surface point facing the room, with the stable root.
        Robust = "robust",
        /// The original's quadratic with the full centre.
        Textbook = "textbook",
    }
}

choice_enum! {
    /// Where antialiasing traces a pixel's samples (the seed's nine, or
    /// `SAMPLE_GRID`'s).
    pub enum AntialiasingMode {
        /// Every sample in every pixel.
        Grid = "grid",
        /// The centre sample first, the others only where they can change
        /// the pixel.
        Adaptive = "adaptive",
    }
}

choice_enum! {
    /// How a new drag in the window relates to the last one.
    pub enum MouseMode {
        /// A new drag continues from where the last one left the camera.
        Continue = "continue",
        /// As on the original page: the camera jumps to the pressed cursor.
        Original = "original",
    }
}

choice_enum! {
    /// Which entry point of the shader traces the frame. Both run the same
    /// functions and draw the same pixels.
    pub enum TracePass {
        /// Whichever of the two this adapter runs faster, measured (see
        /// `render::pass_choice`).
        Auto = "auto",
        /// The full-screen fragment pass the product is defined by.
        Fragment = "fragment",
        /// `cs_main` into a storage texture, then one copy pass to the target.
        Compute = "compute",
    }
}

choice_enum! {
    /// How the window hands its frames to the screen.
    pub enum PresentMode {
        /// Wait for the display's refresh: no tearing, at most its rate.
        Vsync = "vsync",
        /// Show each frame at once: the lowest latency, may tear.
        Immediate = "immediate",
        /// Replace the waiting frame with the newest: no tearing, low latency.
        Mailbox = "mailbox",
    }
}

option_table! {
    keys {
        ANTIALIASING_ENABLED {
            field: antialiasing_enabled: bool = true,
            kind: ValueKind::Boolean,
            reaches: Constant,
            help: "9 samples per pixel on a 3×3 grid 0.3 px apart instead of 1",
        }
        DEPTH {
            field: depth: u32 = 3,
            kind: ValueKind::Integer { min: 1, max: 16 },
            reaches: Constant,
            help: "Rays per sample: the primary ray plus up to DEPTH − 1 reflections",
        }
        START_FOV {
            field: start_fov: f64 = 90.0,
            kind: ValueKind::Number { min: 1.0, max: 179.0 },
            reaches: Uniform,
            help: "Field of view in degrees, centre of its oscillation",
        }
        VARIANCE_FOV {
            field: variance_fov: f64 = 20.0,
            kind: ValueKind::Number { min: 0.0, max: 89.0 },
            reaches: Uniform,
            help: "Amplitude of the field-of-view oscillation in degrees; START_FOV ± VARIANCE_FOV must stay within 1 to 179",
        }
        CAMERA_HEIGHT {
            field: camera_height: f64 = 2.0,
            kind: ValueKind::Number { min: 0.05, max: 4.95 },
            reaches: Uniform,
            help: "Camera height; the floor is at 0 and the ceiling at 5",
        }
        RADIUS_OF_CAMERA_ORBIT {
            field: radius_of_camera_orbit: f64 = 5.0,
            kind: ValueKind::Number { min: 0.0, max: 5.0 },
            reaches: Uniform,
            help: "Radius of the camera's orbit around the room's y axis; the side walls are at x = ±5",
        }
        JUMP_HEIGHT {
            field: jump_height: f64 = 2.0,
            kind: ValueKind::Number { min: 0.0, max: 3.0 },
            reaches: Uniform,
            help: "Bounce amplitude of the four spheres; above 3 the big sphere would rise into the ceiling",
        }
        WALL_RADIUS {
            field: wall_radius: f64 = 9000.0,
            kind: ValueKind::Number { min: 100.0, max: 1e8 },
            reaches: Constant,
            help: "Radius of the six spheres that form the room; their surfaces stay where the seed puts them at any radius",
        }
        SAMPLE_GRID {
            field: sample_grid: u32 = 0,
            kind: ValueKind::Integer { min: 0, max: 16 },
            reaches: Constant,
            help: "Samples per pixel: 0 keeps the seed's (1, or 9 with ANTIALIASING_ENABLED); n from 1 to 16 takes n × n spread evenly over the pixel, in every pixel or, with ANTIALIASING_MODE = \"adaptive\" and n from 2, only where they can change it",
        }
        ANTIALIASING_MODE {
            field: antialiasing_mode: AntialiasingMode = "grid",
            kind: AntialiasingMode::KIND,
            reaches: Constant,
            help: "\"grid\" traces a pixel's samples (the seed's nine with ANTIALIASING_ENABLED, or SAMPLE_GRID's) in every pixel, \"adaptive\" the centre sample first and the others only where they can change the pixel (edges, shadows, highlights, fast change)",
        }
        ANTIALIASING_THRESHOLD {
            field: antialiasing_threshold: f64 = 6.0,
            kind: ValueKind::Number { min: 0.0, max: 255.0 },
            reaches: Uniform,
            help: "Adaptive antialiasing: how many 8-bit levels a pixel's neighbourhood may vary by (or a third of that for how far it bends from a quadratic) for its centre sample to stand for all its samples; 0 traces them all wherever the colour changes, higher is faster and less exact",
        }
        ANTIALIASING_DEBUG {
            field: antialiasing_debug: bool = false,
            kind: ValueKind::Boolean,
            reaches: Constant,
            help: "Adaptive antialiasing: tint the pixels that traced all their samples magenta, to show where the work goes",
        }
        INTERSECTION {
            field: intersection: Intersection = "robust",
            kind: Intersection::KIND,
            reaches: Constant,
            help: "Ray-sphere intersection: \"robust\" stays exact in f32 at any WALL_RADIUS, \"textbook\" is the original's quadratic",
        }
        MOUSE_MODE {
            field: mouse_mode: MouseMode = "continue",
            kind: MouseMode::KIND,
            reaches: Host,
            help: "Window: \"continue\" starts a new drag where the last left the camera, \"original\" jumps to the cursor as the original page does",
        }
        RENDER_SCALE {
            field: render_scale: f64 = 1.0,
            kind: ValueKind::Number { min: 0.25, max: 2.0 },
            reaches: Host,
            help: "Trace at this fraction of the frame's width and height and filter onto the frame (0.5 traces a quarter of the pixels, for slow adapters; above 1 traces more and filters down); the window, render, record and bench keep their size",
        }
        PRESENT_MODE {
            field: present_mode: PresentMode = "vsync",
            kind: PresentMode::KIND,
            reaches: Host,
            help: "Window: \"vsync\" waits for the display, \"immediate\" shows each frame at once (may tear), \"mailbox\" shows the newest without tearing; one the surface lacks falls back to vsync with a note",
        }
        MAX_FPS {
            field: max_fps: f64 = 0.0,
            kind: ValueKind::Number { min: 0.0, max: 1000.0 },
            reaches: Host,
            help: "Window: draw at most this many frames per second; 0 draws as fast as the present mode allows",
        }
        FULLSCREEN {
            field: fullscreen: bool = false,
            kind: ValueKind::Boolean,
            reaches: Host,
            help: "Window: fill the screen (F or F11 toggles it); saving the config with another value switches it live",
        }
        FRAME_BUDGET_MS {
            field: frame_budget_ms: f64 = 0.0,
            kind: ValueKind::Number { min: 0.0, max: 10000.0 },
            reaches: Host,
            help: "Window and bench: keep each frame within this many milliseconds, choosing the samples per pixel, DEPTH and RENDER_SCALE with the lowest measured error that fits (docs/tradeoff.md); 0 draws exactly the configured frame",
        }
        PASS {
            field: pass: TracePass = "auto",
            kind: TracePass::KIND,
            reaches: Host,
            help: "How frames are traced: \"fragment\" is the product's full-screen fragment pass, \"compute\" the same shader functions from a compute entry point, written into the target where it is a storage texture, else copied onto it (32 times faster on an H100, 1.1 to 1.3 times slower on lavapipe); \"auto\" takes the one this adapter runs faster, from a table of measured adapters or a short timing at start (the window's title and `spheres bench` say which)",
        }
    }
    internal {
        /// Not a config key: makes shadow rays test the room spheres too,
        /// which cannot change the frame; the tests use it to prove exactly that.
        shadow_rays_test_walls: bool = false => SHADOW_RAYS_TEST_WALLS,
    }
}

/// The range of a number key of the table (`RENDER_SCALE`, say).
pub fn number_range(key: &str) -> (f64, f64) {
    match OPTION_SPECS.iter().find(|spec| spec.key == key).map(|spec| spec.kind) {
        Some(ValueKind::Number { min, max }) => (min, max),
        _ => unreachable!("{key} is a number of the option table"),
    }
}

/// The range of a whole-number key of the table (`DEPTH`, say).
pub fn integer_range(key: &str) -> (i64, i64) {
    match OPTION_SPECS.iter().find(|spec| spec.key == key).map(|spec| spec.kind) {
        Some(ValueKind::Integer { min, max }) => (min, max),
        _ => unreachable!("{key} is a whole number of the option table"),
    }
}

/// Smallest and largest field of view the oscillation may reach, in
/// degrees: START_FOV's range (at 0° the projection plane moves to
/// infinity, at 180° onto the camera).
pub fn fov_limits() -> (f64, f64) {
    number_range("START_FOV")
}

impl Options {
    /// Every option as `KEY = value` pairs, in [`OPTION_SPECS`] order: for
    /// messages, the window title and PNG metadata.
    pub fn key_values(&self) -> Vec<(&'static str, String)> {
        OPTION_SPECS.iter().map(|spec| (spec.key, self.value_text(spec.key).expect("every spec is a field"))).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_whole_number_range_fits_its_field() {
        for spec in OPTION_SPECS {
            if let ValueKind::Integer { min, max } = spec.kind {
                assert!(min >= 0 && max <= i64::from(u32::MAX), "{}", spec.key);
            }
        }
    }

    #[test]
    fn every_kind_stores_into_its_field_and_reads_back() {
        // Storing the default through the checked path must give the
        // default's text back: each field's type matches its kind.
        let mut options = Options::default();
        for spec in OPTION_SPECS {
            let value: toml::Value =
                toml::from_str::<toml::Table>(&format!("v = {}", spec.default)).unwrap()["v"].clone();
            let checked = super::super::parse::check_value(spec, &value).unwrap();
            options.store(spec.key, checked);
            assert_eq!(options.value_text(spec.key).unwrap(), spec.default, "{}", spec.key);
        }
        assert_eq!(options, Options::default());
    }

    #[test]
    fn a_choice_reaches_the_shader_as_its_index() {
        let textbook = Options { intersection: Intersection::Textbook, ..Options::default() };
        let constant = textbook.pipeline_constants().into_iter().find(|(name, _)| *name == "INTERSECTION");
        assert_eq!(constant, Some(("INTERSECTION", 1.0)));
        assert_eq!(Intersection::from_name("robust"), Some(Intersection::Robust));
        assert_eq!(Intersection::from_name("exact"), None);
    }
}
