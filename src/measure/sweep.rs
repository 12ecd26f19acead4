//! `spheres bench --sweep`: the speed/accuracy trade, measured.
//!
//! Sweeps what users trade (samples per pixel, `DEPTH`, adaptive
//! antialiasing's threshold, textbook against robust intersection,
//! resolution), and for each configuration records the median GPU time per
//! frame (see [`super::bench`]) and the error against a
//! converged reference: the f64 renderer with many samples spread over each
//! pixel and a deep bounce limit. The error is FLIP mean and 99th percentile,
//! PSNR, the largest difference in 8-bit levels, and the NaN count of a float
//! render. The results go to a Markdown table, a CSV and a chart of time
//! against error with the Pareto front marked.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::bench::{self, MeasureError, Measurement};
use super::chart::{self, ChartPoint};
use super::compare;
use crate::config::{AntialiasingMode, Intersection, Options};
use crate::gpu::Gpu;
use crate::render::TimingSource;
use crate::render::{linear_to_rgba8, OffscreenRenderer, PassInForce, WgslSource, FLOAT_FORMAT};

/// The instant whose frame the errors are measured on.
pub const ERROR_TIME: f64 = 1.0;

/// The files a sweep writes into its folder: the table, the CSV and the
/// chart (read back by [`super::sweep_results`]).
pub const TABLE_FILE: &str = "results.md";
pub const CSV_FILE: &str = "results.csv";
pub const CHART_FILE: &str = "tradeoff.png";

/// How `results.md` names the device: its first line is this prefix, the
/// device, this end and the rest (read back by [`super::sweep_results`]).
pub const DEVICE_PREFIX: &str = "Device: ";
pub const DEVICE_END: &str = ". Median of ";

/// One configuration of the sweep.
#[derive(Debug, Clone)]
pub struct SweepCase {
    /// What the row shows, for example "9 spp (seed), DEPTH 3".
    pub name: String,
    /// Which trade the row belongs to.
    pub group: &'static str,
    pub options: Options,
    pub size: (u32, u32),
    /// Whether the error is measured (only at the sweep's reference size).
    pub measure_error: bool,
}

impl SweepCase {
    /// Samples per pixel of the grid traced (adaptive antialiasing traces
    /// them only where they can change the pixel).
    pub fn samples_per_pixel(&self) -> u32 {
        match self.options.sample_grid {
            0 if self.options.antialiasing_enabled => 9,
            0 => 1,
            grid => grid * grid,
        }
    }
}

/// Error of one frame against the converged reference.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ErrorStats {
    pub flip_mean: f32,
    pub flip_p99: f32,
    pub psnr_db: f64,
    pub max_levels: u8,
    pub nan_count: usize,
}

/// One measured row.
#[derive(Debug, Clone)]
pub struct SweepRow {
    pub case: SweepCase,
    pub timing: Measurement,
    pub error: Option<ErrorStats>,
    /// On the Pareto front: no faster row has a lower or equal FLIP mean.
    pub pareto: bool,
}

/// The default sweep at `size`: samples per pixel, DEPTH 1 to 8, adaptive
/// antialiasing at three thresholds and at every even grid, the two
/// intersections, and half and double the resolution.
pub fn default_cases(size: (u32, u32)) -> Vec<SweepCase> {
    let seed = Options::default();
    let case = |group, name: String, options: Options, case_size: (u32, u32)| SweepCase {
        name,
        group,
        options,
        size: case_size,
        measure_error: case_size == size,
    };
    let mut cases = Vec::new();
    // The seed's DEPTH 3, then DEPTH 8, where reflections no longer hide
    // what more samples buy.
    for depth in [3, 8] {
        for (grid, label) in [(1, "1 spp"), (0, "9 spp (seed grid)"), (2, "4 spp"), (4, "16 spp"), (8, "64 spp")] {
            if depth == 8 && grid == 0 {
                continue; // The DEPTH rows below include 9 spp at DEPTH 8.
            }
            let options = Options { sample_grid: grid, depth, ..seed };
            cases.push(case("samples per pixel", format!("{label}, DEPTH {depth}"), options, size));
        }
    }
    for depth in [1, 2, 4, 5, 6, 7, 8] {
        cases.push(case("DEPTH", format!("9 spp, DEPTH {depth}"), Options { depth, ..seed }, size));
    }
    // Adaptive antialiasing: the seed's grid where it can change the pixel,
    // at thresholds from strict to loose.
    for depth in [3, 8] {
        for threshold in [2.0, 6.0, 24.0] {
            let options = Options {
                antialiasing_mode: AntialiasingMode::Adaptive,
                antialiasing_threshold: threshold,
                depth,
                ..seed
            };
            cases.push(case("adaptive", format!("9 spp adaptive ≤{threshold} levels, DEPTH {depth}"), options, size));
        }
        // …and every even grid where it can change the pixel, at the
        // default threshold.
        for (grid, label) in [(2, "4 spp"), (4, "16 spp"), (8, "64 spp")] {
            let options = Options { antialiasing_mode: AntialiasingMode::Adaptive, sample_grid: grid, depth, ..seed };
            cases.push(case("adaptive", format!("{label} adaptive, DEPTH {depth}"), options, size));
        }
    }
    cases.push(case(
        "intersection",
        "9 spp, DEPTH 3, textbook".to_string(),
        Options { intersection: Intersection::Textbook, ..seed },
        size,
    ));
    for (factor_name, scaled) in [("half", (size.0 / 2, size.1 / 2)), ("double", (size.0 * 2, size.1 * 2))] {
        let scaled = (scaled.0.max(1), scaled.1.max(1));
        cases.push(case(
            "resolution",
            format!("9 spp, DEPTH 3, {}x{} ({factor_name})", scaled.0, scaled.1),
            seed,
            scaled,
        ));
    }
    cases
}

/// The converged reference at [`ERROR_TIME`] (see
/// [`super::error_table::reference`]).
pub fn converged_reference(size: (u32, u32), grid: u32) -> image::RgbaImage {
    super::error_table::reference(size, grid, ERROR_TIME)
}

/// Error of `case`'s frame at [`ERROR_TIME`] against `reference`, rendered
/// into a float target so that NaNs are counted too.
pub fn measure_error(gpu: &Gpu, case: &SweepCase, reference: &image::RgbaImage) -> Result<ErrorStats, MeasureError> {
    let mut renderer = OffscreenRenderer::with_format(gpu, &case.options, case.size, FLOAT_FORMAT)?;
    let pixels = renderer.render_linear(gpu, ERROR_TIME, [0.0; 4])?;
    let nan_count = pixels.iter().flatten().filter(|value| !value.is_finite()).count();
    let frame = linear_to_rgba8(case.size, pixels.iter().map(|p| [p[0].into(), p[1].into(), p[2].into()]));
    let difference = compare::compare(reference, &frame, 0);
    Ok(ErrorStats {
        flip_mean: difference.flip_mean,
        flip_p99: difference.flip_p99,
        psnr_db: psnr(reference, &frame),
        max_levels: difference.max_level_difference,
        nan_count,
    })
}

/// Peak signal-to-noise ratio over the RGB channels, in dB (∞ when equal).
pub fn psnr(expected: &image::RgbaImage, actual: &image::RgbaImage) -> f64 {
    let mut squared = 0.0f64;
    let mut count = 0usize;
    for (a, b) in expected.pixels().zip(actual.pixels()) {
        for channel in 0..3 {
            let difference = f64::from(a[channel]) - f64::from(b[channel]);
            squared += difference * difference;
            count += 1;
        }
    }
    let mse = squared / count as f64;
    if mse == 0.0 {
        f64::INFINITY
    } else {
        10.0 * (255.0 * 255.0 / mse).log10()
    }
}

/// Measures every case; `progress` is called with a message before each step.
pub fn run(
    gpu: &Gpu,
    cases: &[SweepCase],
    frames: usize,
    reference: &image::RgbaImage,
    mut progress: impl FnMut(&str),
) -> Result<Vec<SweepRow>, MeasureError> {
    let mut rows = Vec::with_capacity(cases.len());
    let source = WgslSource::embedded();
    let mut pass: Option<PassInForce> = None;
    for case in cases {
        progress(&case.name);
        // "auto" chooses once for the sweep, not once per case.
        let drawn = match pass.as_mut() {
            Some(pass) => pass.resolve(gpu, &case.options, &source),
            None => {
                let (chosen, drawn) = PassInForce::new(gpu, &case.options, &source);
                pass = Some(chosen);
                drawn
            }
        };
        let timing = bench::measure(gpu, &drawn, case.size, frames)?;
        let error = if case.measure_error { Some(measure_error(gpu, case, reference)?) } else { None };
        rows.push(SweepRow { case: case.clone(), timing, error, pareto: false });
    }
    mark_pareto_front(&mut rows);
    Ok(rows)
}

/// Marks the rows that no other row beats on both time and FLIP mean.
pub fn mark_pareto_front(rows: &mut [SweepRow]) {
    let measured: Vec<(usize, (f64, f64))> = rows
        .iter()
        .enumerate()
        .filter_map(|(index, row)| row.error.map(|error| (index, (row.timing.median_ms, f64::from(error.flip_mean)))))
        .collect();
    let points: Vec<(f64, f64)> = measured.iter().map(|(_, point)| *point).collect();
    for ((index, _), on_front) in measured.iter().zip(chart::pareto_flags(&points)) {
        rows[*index].pareto = on_front;
    }
}

/// Writes `results.md`, `results.csv` and `tradeoff.png` into `dir`.
pub fn write_outputs(
    dir: &Path,
    rows: &[SweepRow],
    device: &str,
    reference_grid: u32,
) -> Result<Vec<PathBuf>, MeasureError> {
    let failed = |path: &Path| {
        let path = path.display().to_string();
        move |reason| MeasureError::Write { path, reason }
    };
    std::fs::create_dir_all(dir).map_err(failed(dir))?;
    let markdown = dir.join(TABLE_FILE);
    let csv = dir.join(CSV_FILE);
    std::fs::write(&markdown, markdown_table(rows, device, reference_grid)).map_err(failed(&markdown))?;
    std::fs::write(&csv, csv_text(rows)).map_err(failed(&csv))?;
    let chart_path = draw_chart(dir, &chart_points(rows), device)?;
    Ok(vec![markdown, csv, chart_path])
}

/// Draws `points`, measured on `device`, into `dir/tradeoff.png`; returns
/// its path.
pub fn draw_chart(dir: &Path, points: &[ChartPoint], device: &str) -> Result<PathBuf, MeasureError> {
    let path = dir.join(CHART_FILE);
    chart::draw(&path, points, &format!("Speed against accuracy — {device}"))
        .map_err(|error| MeasureError::Chart { path: path.display().to_string(), message: error.to_string() })?;
    Ok(path)
}

/// The rows with a measured error, as the chart draws them.
pub fn chart_points(rows: &[SweepRow]) -> Vec<ChartPoint> {
    rows.iter()
        .filter_map(|row| {
            row.error.map(|error| ChartPoint {
                label: row.case.name.clone(),
                time_ms: row.timing.median_ms,
                error: f64::from(error.flip_mean),
                marker: if row.pareto { chart::Marker::Front } else { chart::Marker::Other },
            })
        })
        .collect()
}

fn timing_note(rows: &[SweepRow]) -> &'static str {
    if rows.iter().all(|row| row.timing.source == TimingSource::GpuTimestamps) {
        TimingSource::GpuTimestamps.describe()
    } else {
        TimingSource::WallClock.describe()
    }
}

/// The results as a Markdown table, with how they were measured.
pub fn markdown_table(rows: &[SweepRow], device: &str, reference_grid: u32) -> String {
    let mut text = String::new();
    let frames = rows.first().map_or(0, |row| row.timing.frames);
    let _ = writeln!(
        text,
        "{DEVICE_PREFIX}{device}{DEVICE_END}{frames} frames after {} warm-up, timed by {}. Error at iTime = {ERROR_TIME} \
         against the f64 reference with {reference_grid}×{reference_grid} samples per pixel and DEPTH 16; \
         ★ marks the Pareto front.\n",
        bench::WARM_UP_FRAMES,
        timing_note(rows)
    );
    text.push_str("| trade | configuration | size | spp | median ms | FLIP mean | FLIP p99 | PSNR dB | max levels | NaN | front |\n");
    text.push_str("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
    for row in rows {
        let (width, height) = row.case.size;
        let error = match row.error {
            Some(e) => format!(
                "{:.4} | {:.3} | {:.1} | {} | {}",
                e.flip_mean, e.flip_p99, e.psnr_db, e.max_levels, e.nan_count
            ),
            None => "— | — | — | — | —".to_string(),
        };
        let _ = writeln!(
            text,
            "| {} | {} | {width}×{height} | {} | {:.2} | {error} | {} |",
            row.case.group,
            row.case.name,
            row.case.samples_per_pixel(),
            row.timing.median_ms,
            if row.pareto { "★" } else { "" }
        );
    }
    text
}

/// The results as CSV, one row per configuration, with every option.
pub fn csv_text(rows: &[SweepRow]) -> String {
    let mut text = String::from(
        "group,name,width,height,samples_per_pixel,depth,intersection,median_ms,min_ms,max_ms,frames,timing,\
         flip_mean,flip_p99,psnr_db,max_levels,nan_count,pareto\n",
    );
    for row in rows {
        let options = &row.case.options;
        let error = match row.error {
            Some(e) => format!("{},{},{},{},{}", e.flip_mean, e.flip_p99, e.psnr_db, e.max_levels, e.nan_count),
            None => ",,,,".to_string(),
        };
        let _ = writeln!(
            text,
            "{},\"{}\",{},{},{},{},{},{:.4},{:.4},{:.4},{},{:?},{error},{}",
            row.case.group,
            row.case.name,
            row.case.size.0,
            row.case.size.1,
            row.case.samples_per_pixel(),
            options.depth,
            options.intersection.name(),
            row.timing.median_ms,
            row.timing.min_ms,
            row.timing.max_ms,
            row.timing.frames,
            row.timing.source,
            row.pareto
        );
    }
    text
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A row of `name` timed at `median_ms`, with `flip_mean` as its error
    /// where one was measured.
    pub(crate) fn row(name: &str, median_ms: f64, flip_mean: Option<f32>) -> SweepRow {
        SweepRow {
            case: SweepCase {
                name: name.to_string(),
                group: "test",
                options: Options::default(),
                size: (1, 1),
                measure_error: flip_mean.is_some(),
            },
            timing: Measurement {
                median_ms,
                min_ms: median_ms,
                max_ms: median_ms,
                frames: 1,
                source: TimingSource::WallClock,
            },
            error: flip_mean.map(|flip_mean| ErrorStats {
                flip_mean,
                flip_p99: 0.0,
                psnr_db: 0.0,
                max_levels: 0,
                nan_count: 0,
            }),
            pareto: false,
        }
    }

    #[test]
    fn the_pareto_front_keeps_only_undominated_rows() {
        let mut rows = vec![
            row("fast, rough", 1.0, Some(0.3)),
            row("slow, rough", 5.0, Some(0.3)),
            row("slow, fine", 5.0, Some(0.01)),
            row("slower, finer", 9.0, Some(0.005)),
            row("slowest, no better", 20.0, Some(0.005)),
            row("untimed error", 0.5, None),
        ];
        mark_pareto_front(&mut rows);
        let front: Vec<&str> = rows.iter().filter(|r| r.pareto).map(|r| r.case.name.as_str()).collect();
        assert_eq!(front, ["fast, rough", "slow, fine", "slower, finer"]);
    }

    #[test]
    fn psnr_of_known_differences() {
        let black = image::RgbaImage::from_pixel(4, 4, image::Rgba([0, 0, 0, 255]));
        assert_eq!(psnr(&black, &black), f64::INFINITY);
        let grey = image::RgbaImage::from_pixel(4, 4, image::Rgba([255, 255, 255, 255]));
        assert!((psnr(&black, &grey) - 0.0).abs() < 1e-12, "the largest error is 0 dB");
        let off_by_one = image::RgbaImage::from_pixel(4, 4, image::Rgba([1, 1, 1, 255]));
        assert!((psnr(&black, &off_by_one) - 48.13).abs() < 0.01);
    }

    #[test]
    fn the_default_sweep_covers_what_users_trade() {
        let cases = default_cases((320, 180));
        let spp: Vec<u32> =
            cases.iter().filter(|c| c.group == "samples per pixel").map(SweepCase::samples_per_pixel).collect();
        for wanted in [1, 4, 9, 16, 64] {
            assert!(spp.contains(&wanted), "{wanted} spp missing: {spp:?}");
        }
        for depth in 1..=8 {
            assert!(cases.iter().any(|c| c.options.depth == depth && c.options.sample_grid == 0), "DEPTH {depth}");
        }
        assert!(cases.iter().any(|c| c.options.intersection == Intersection::Textbook));
        assert!(cases.iter().any(|c| c.options.antialiasing_mode == AntialiasingMode::Adaptive && c.measure_error));
        for grid in [2, 4, 8] {
            let adaptive = |c: &&SweepCase| c.options.antialiasing_mode == AntialiasingMode::Adaptive;
            assert!(cases.iter().filter(adaptive).any(|c| c.options.sample_grid == grid), "{grid}×{grid} adaptive");
        }
        assert!(cases.iter().any(|c| c.size != (320, 180) && !c.measure_error));
    }
}
