//! `FRAME_BUDGET_MS`: the shipped error table still holds for this build,
//! `bench` under a budget prints a point that `render` draws, a large
//! budget buys a frame closer to the converged one than the seed's, and a
//! budget of 0 leaves the frame as configured. (The controller itself is
//! tested on a synthetic machine in `src/budget/controller.rs`; the window
//! holding a budget in `window_xvfb.rs`.)

use std::process::Command;
use std::sync::LazyLock;

use crate::common::{gpu, scratch_dir};
use spheres::budget::INSTANTS;
use spheres::budget::{Config, ErrorTable, Point, Samples};
use spheres::config::{Options, TracePass};
use spheres::measure::compare::compare;
use spheres::measure::error_table::{error_at, reference};
use spheres::render::OffscreenRenderer;

/// The reference grid the shipped table was measured with (its header).
const TABLE_REFERENCE_GRID: u32 = 12;

/// The converged frame at the table's size and first instant, as the table
/// was measured against (f64, seconds on a CPU): shared by the tests here.
static FIRST_REFERENCE: LazyLock<image::RgbaImage> =
    LazyLock::new(|| reference(ErrorTable::shipped().size, TABLE_REFERENCE_GRID, INSTANTS[0]));

/// Rows of the shipped table measured again at its first instant (one f64
/// reference, the table keeps each instant's error): a sharp one, a
/// stretched one, a supersampled one and adaptive antialiasing. A change of
/// the shader, the filter or the comparison that moves them makes this
/// fail: then measure the table again with the command in its header.
#[test]
fn the_shipped_error_table_holds_for_this_build() {
    let table = ErrorTable::shipped();
    assert!(
        table.provenance.iter().any(|line| line.contains(&format!("--reference-grid {TABLE_REFERENCE_GRID}"))),
        "{:?}",
        table.provenance
    );
    let gpu = gpu();
    let reference = &*FIRST_REFERENCE;
    for point in [
        Point { config: Config { samples: Samples::One, depth: 3 }, scale: 1.0 },
        Point { config: Config { samples: Samples::Grid, depth: 6 }, scale: 0.5 },
        Point { config: Config { samples: Samples::Even(2), depth: 4 }, scale: 1.5 },
        Point { config: Config { samples: Samples::Adaptive, depth: 8 }, scale: 1.0 },
    ] {
        let mut renderer = OffscreenRenderer::new(&gpu, &point.apply(&Options::default()), table.size).unwrap();
        let measured = error_at(&gpu, &mut renderer, INSTANTS[0], reference).unwrap();
        let shipped = table.row(point.config, point.scale).unwrap().flip_at_instants[0];
        eprintln!("{}: shipped FLIP {shipped:.5}, measured {measured:.5}", point.describe());
        assert!(
            (measured - shipped).abs() <= 0.02 * shipped + 0.0002,
            "{}: the table says {shipped:.5}, this build measures {measured:.5}",
            point.describe()
        );
    }
}

/// `RENDER_SCALE` above 1 is a supersampling at every scale, not only at 2:
/// one sample a pixel at `DEPTH` 16 comes closer to the converged frame at
/// each scale from 1.15 to 2, and each is closer than at 1. Two bugs made
/// this fail: a filter that averaged the traced pixels whose centres fall
/// inside a pixel, off its centre between whole scales (1.15 and 1.5 drew
/// FLIP 0.0256 and 0.0253 against 0.0150 at 1), and a traced frame that
/// took its rounded sides' aspect (at 1.22, 390 × 220 for 320 × 180: a
/// picture 0.3 % wider, FLIP 0.0197, where the table's scales round
/// exactly). This is what lets the budget spend a time between one sample
/// and four on a scale.
#[test]
fn one_sample_a_pixel_comes_closer_to_converged_with_every_scale_above_one() {
    let gpu = gpu();
    let config = Config { samples: Samples::One, depth: 16 };
    let mut renderer = OffscreenRenderer::new(
        &gpu,
        &Point { config, scale: 1.0 }.apply(&Options::default()),
        ErrorTable::shipped().size,
    )
    .unwrap();
    let mut error_at_scale = |scale: f64| {
        renderer.set_options(&gpu, &Point { config, scale }.apply(&Options::default()));
        error_at(&gpu, &mut renderer, INSTANTS[0], &FIRST_REFERENCE).unwrap()
    };
    let unscaled = error_at_scale(1.0);
    let mut previous = unscaled;
    for scale in [1.15, 1.22, 1.3, 1.5, 1.75, 2.0] {
        let error = error_at_scale(scale);
        eprintln!("1 spp, DEPTH 16 at scale {scale}: FLIP {error:.5} (at 1: {unscaled:.5})");
        assert!(error < previous, "scale {scale}: FLIP {error:.5}, not below {previous:.5} of the scale before");
        previous = error;
    }
}

/// One sample a pixel at scale 2 traces the 2 × 2 grid of `SAMPLE_GRID` 2
/// (the traced pixels' centres are its samples) and the filter averages
/// the four as the shader averages a pixel's samples: the same bytes,
/// through either pass. With the traced frame in half floats a tenth of the
/// pixels came out a level apart, and the table's error of the scaled
/// frame was 0.0096 where the grid's is 0.0076.
#[test]
fn one_sample_at_scale_two_draws_the_bytes_of_a_two_by_two_grid() {
    let gpu = gpu();
    for pass in [TracePass::Fragment, TracePass::Compute] {
        let frame = |options: Options| {
            let mut renderer = OffscreenRenderer::new(&gpu, &options, (320, 180)).unwrap();
            renderer.render(&gpu, INSTANTS[0], [0.0; 4]).unwrap()
        };
        let base = Options { depth: 16, pass, ..Options::default() };
        let scaled = frame(Options { antialiasing_enabled: false, render_scale: 2.0, ..base });
        let grid = frame(Options { sample_grid: 2, ..base });
        let differing = scaled.pixels().zip(grid.pixels()).filter(|(a, b)| a != b).count();
        assert_eq!(differing, 0, "{pass:?}: {differing} pixels differ: {}", compare(&grid, &scaled, 2));
    }
}

fn spheres(args: &[&str]) -> String {
    let output = Command::new(env!("CARGO_BIN_EXE_spheres")).args(args).output().expect("spheres runs");
    let stdout = String::from_utf8_lossy(&output.stdout).to_string();
    assert!(output.status.success(), "spheres {args:?}: {stdout}{}", String::from_utf8_lossy(&output.stderr));
    stdout
}

/// The bar: at 320×180 a budget far above the exact frame's cost
/// (2000 ms) prints a point that `spheres render` draws at least as close
/// to a converged frame (SAMPLE_GRID 8, DEPTH 16) as the seed's own frame.
#[test]
fn a_large_budget_prints_a_point_render_draws_closer_to_converged_than_the_seed() {
    let report = spheres(&["bench", "--size", "320x180", "--frames", "12", "--set", "FRAME_BUDGET_MS=2000"]);
    let line = |key: &str| {
        report.lines().find_map(|line| line.strip_prefix(key)).unwrap_or_else(|| panic!("no {key} in {report}"))
    };
    let median: f64 = line("median_ms_per_frame: ").trim().parse().unwrap();
    assert!(median <= 2000.0 * 1.15, "{median} ms against a 2000 ms budget");
    assert!(line("error: FLIP mean ").contains("error table"), "{report}");
    assert_eq!(line("next: "), "none (the chosen point is the error table's most exact)", "{report}");
    let scratch = scratch_dir("budget");
    let dir = scratch.path();
    let draw = |name: &str, sets: &[&str]| {
        let path = dir.join(name);
        let mut args = vec!["render", "--size", "320x180", "--time", "1", "--out", path.to_str().unwrap()];
        args.extend(sets.iter().flat_map(|set| ["--set", set.trim_start_matches("--set ")]));
        spheres(&args);
        image::open(&path).unwrap().to_rgba8()
    };
    let chosen_sets: Vec<&str> = line("chosen_set: ").split(" --set ").collect();
    let chosen = draw("chosen.png", &chosen_sets);
    let converged = draw("converged.png", &["SAMPLE_GRID=8", "DEPTH=16"]);
    let seed = draw("seed.png", &[]);
    let (chosen_flip, seed_flip) = (compare(&converged, &chosen, 0).flip_mean, compare(&converged, &seed, 0).flip_mean);
    eprintln!("against SAMPLE_GRID 8, DEPTH 16: the chosen point {chosen_flip:.5}, the seed {seed_flip:.5}");
    assert!(chosen_flip <= seed_flip, "{chosen_sets:?}: {chosen_flip} against the seed's {seed_flip}");
}

/// Budget 0, the default, is today's benchmark of the configured frame:
/// no controller runs (the golden frames hold the frame itself).
#[test]
fn budget_zero_times_the_configured_frame() {
    assert_eq!(Options::default().frame_budget_ms, 0.0, "off by default");
    let report = spheres(&["bench", "--size", "64x36", "--frames", "2", "--set", "FRAME_BUDGET_MS=0"]);
    assert!(!report.contains("chosen") && report.contains("entry: Fragment"), "no controller at budget 0: {report}");
}

/// A budget with `--entry` is refused with what to do.
#[test]
fn a_budget_with_entries_is_refused_with_the_reason() {
    let output = Command::new(env!("CARGO_BIN_EXE_spheres"))
        .args(["bench", "--size", "64x36", "--frames", "2", "--entry", "fragment", "--set", "FRAME_BUDGET_MS=10"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success() && stderr.contains("leave out --entry"), "{stderr}");
}
