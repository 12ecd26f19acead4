//! Helpers shared by the integration tests: GPU devices lent to one test at
//! a time, and golden-image checks with FLIP.

#![allow(dead_code)] // Each test binary uses its own subset of these helpers.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use spheres::config::Options;
use spheres::gpu::Gpu;
use spheres::measure::compare::{self, Difference};
use spheres::render as offscreen;

/// The adaptive antialiasing issue's bounds on a frame against the grid's
/// frame of the same instant: the largest difference in 8-bit levels, the
/// share of pixels off by more than 2 levels, and the mean FLIP error.
pub const ADAPTIVE_MAX_LEVELS: u8 = 4;
pub const ADAPTIVE_DIFFERING_FRACTION: f64 = 0.0001;
pub const ADAPTIVE_FLIP_MEAN: f32 = 0.001;

/// Whether an adaptive frame's `difference` from its grid frame (from
/// `compare(grid, adaptive, 2)`) keeps all three bounds.
pub fn within_adaptive_bounds(difference: &Difference) -> bool {
    difference.max_level_difference <= ADAPTIVE_MAX_LEVELS
        && difference.differing_fraction <= ADAPTIVE_DIFFERING_FRACTION
        && difference.flip_mean <= ADAPTIVE_FLIP_MEAN
}

/// The environment variable that re-blesses golden images.
pub const BLESS_VARIABLE: &str = "SPHERES_BLESS";

/// Devices not lent at the moment, each made by a test that found none.
static IDLE_DEVICES: Mutex<Vec<Gpu>> = Mutex::new(Vec::new());

/// A device lent to one test until it is dropped: no other test uses it
/// meanwhile, so that a validation error is reported by the test that
/// caused it. Tests on two threads each get one and trace side by side
/// (one device behind a lock made every test wait for the one holding it,
/// its CPU work too: the suite took about a third longer).
pub struct LentGpu(Option<Gpu>);

impl std::ops::Deref for LentGpu {
    type Target = Gpu;
    fn deref(&self) -> &Gpu {
        self.0.as_ref().expect("lent until dropped")
    }
}

impl Drop for LentGpu {
    /// Back to the idle ones, unless the test failed while holding it:
    /// then its errors might reach the next test, and it is dropped.
    fn drop(&mut self) {
        if let Some(gpu) = self.0.take().filter(|_| !std::thread::panicking()) {
            IDLE_DEVICES.lock().unwrap_or_else(|poisoned| poisoned.into_inner()).push(gpu);
        }
    }
}

/// A device for the calling test: an idle one, or a new one.
pub fn gpu() -> LentGpu {
    let idle = IDLE_DEVICES.lock().unwrap_or_else(|poisoned| poisoned.into_inner()).pop();
    LentGpu(Some(idle.unwrap_or_else(|| {
        let gpu =
            Gpu::new().unwrap_or_else(|error| panic!("the tests need a Vulkan adapter (lavapipe will do): {error}"));
        eprintln!("testing on {}", gpu.adapter_description());
        gpu
    })))
}

/// Renders one frame and fails the test on any wgpu error.
pub fn render(gpu: &Gpu, options: &Options, size: (u32, u32), time: f64, mouse_x: f32) -> image::RgbaImage {
    let image = offscreen::render_frame(gpu, options, size, time, [mouse_x, 0.0, 0.0, 0.0])
        .unwrap_or_else(|error| panic!("rendering failed: {error}"));
    let errors = gpu.take_errors();
    assert!(errors.is_empty(), "wgpu reported errors: {errors:?}");
    image
}

/// A scratch folder of the test's own, named after `name`, removed when
/// the test ends, whether it passed or failed.
pub fn scratch_dir(name: &str) -> tempfile::TempDir {
    tempfile::Builder::new().prefix(&format!("spheres-{name}-")).tempdir().expect("a scratch folder")
}

pub fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests").join("golden")
}

/// Limits a frame must stay within to count as matching its golden image.
#[derive(Debug, Clone, Copy)]
pub struct Thresholds {
    pub flip_mean: f32,
    /// Largest fraction of pixels that may differ by more than `tolerance` levels.
    pub differing_fraction: f64,
    pub tolerance: u8,
}

/// Measured on lavapipe (Mesa 22.3.6, LLVM 15, Vulkan 1.3, x86-64, 2 cores):
/// a frame matches its golden exactly on the machine that blessed it. The
/// bound allows for llvmpipe's approximate sin/pow/sqrt, which differ by a
/// level or two between CPU models, and for the few edge pixels that such a
/// difference flips from one object to the other.
pub const LAVAPIPE: Thresholds = Thresholds { flip_mean: 0.01, differing_fraction: 0.005, tolerance: 2 };

/// The size of every golden frame.
pub const GOLDEN_SIZE: (u32, u32) = (320, 180);

/// Compares `actual` with `tests/golden/NAME.png`. A missing golden fails.
/// On failure writes NAME.actual.png and NAME.difference.png beside it and
/// says how to re-bless; with SPHERES_BLESS=1 writes the golden instead.
pub fn check_golden(name: &str, actual: &image::RgbaImage, thresholds: Thresholds) -> Difference {
    if std::env::var_os(BLESS_VARIABLE).is_some_and(|value| value == "1") {
        let golden_path = golden_dir().join(format!("{name}.png"));
        actual.save(&golden_path).expect("cannot write the golden image");
        eprintln!("blessed {} — look at it before committing", golden_path.display());
    }
    compare_with_golden(name, name, actual, thresholds)
}

/// Compares `actual`, a frame drawn by something other than the native
/// renderer (the GLSL host, the browser page), with `tests/golden/NAME.png`;
/// never blesses. On failure writes LABEL.actual.png and LABEL.difference.png
/// beside the golden.
pub fn compare_with_golden(name: &str, label: &str, actual: &image::RgbaImage, thresholds: Thresholds) -> Difference {
    let dir = golden_dir();
    let golden_path = dir.join(format!("{name}.png"));
    let actual_path = dir.join(format!("{label}.actual.png"));
    let difference_path = dir.join(format!("{label}.difference.png"));
    let golden = match image::open(&golden_path) {
        Ok(golden) => golden.to_rgba8(),
        Err(error) => {
            actual.save(&actual_path).expect("cannot write the actual image");
            panic!(
                "golden image {} is missing or unreadable ({error}); the frame is in {}. \
                 To bless it: {BLESS_VARIABLE}=1 cargo test --test suite golden_frames, then look at it",
                golden_path.display(),
                actual_path.display()
            );
        }
    };
    assert_eq!(golden.dimensions(), actual.dimensions(), "{name}: size differs from the golden image");
    let difference = compare::compare(&golden, actual, thresholds.tolerance);
    let passed =
        difference.flip_mean <= thresholds.flip_mean && difference.differing_fraction <= thresholds.differing_fraction;
    if passed {
        let _ = std::fs::remove_file(&actual_path);
        let _ = std::fs::remove_file(&difference_path);
    } else {
        actual.save(&actual_path).expect("cannot write the actual image");
        compare::difference_image(&golden, actual).save(&difference_path).expect("cannot write the difference image");
        panic!(
            "{label} against golden {name}: {difference}, allowed FLIP mean {} and {:.3} % of pixels off by more than {} levels.\n\
             Wrote {} and {}.\nIf the change is intended: {BLESS_VARIABLE}=1 cargo test --test suite golden_frames, then look at every image.",
            thresholds.flip_mean,
            thresholds.differing_fraction * 100.0,
            thresholds.tolerance,
            actual_path.display(),
            difference_path.display()
        );
    }
    difference
}
