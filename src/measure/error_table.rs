//! `spheres bench --error-table FILE`: measures the frame budget's error
//! table (`src/budget/error_table.csv`, format in `budget::errors`): every
//! configuration the budget chooses from at every render scale, its 8-bit
//! frame (as the window shows it, `RENDER_SCALE`'s filter included) against
//! the converged f64 reference at the table's instants (`budget::INSTANTS`),
//! and its median time through the same renderer.

use super::bench::{measure_side_by_side, Entry, MeasureError, NamedTracer};
use super::compare;
use super::reference::Frame;
use crate::budget::{csv_row, Config, Point, TableRow, HEADER, INSTANTS};
use crate::config::Options;
use crate::gpu::Gpu;
use crate::render::{resolve_pass, OffscreenRenderer, WgslSource};

/// The render scales measured; between two of them the table interpolates
/// (`ErrorTable::error` says how), so they bracket where the error turns:
/// 1 is sharp and both 0.95 and 1.05 are blurred (one sample a pixel at
/// `DEPTH` 16 has FLIP 0.0150 at 1, 0.0160 at 1.05 and 0.0145 at 1.15 at
/// iTime 1), and from 1.05 up and 1 down the error changes monotonically.
pub const SCALES: [f64; 13] = [0.25, 0.35, 0.5, 0.7, 0.85, 0.95, 1.0, 1.05, 1.15, 1.3, 1.5, 1.75, 2.0];

/// The converged reference at `time`: `grid` × `grid` samples per pixel,
/// `DEPTH` 16, in f64.
pub fn reference(size: (u32, u32), grid: u32, time: f64) -> image::RgbaImage {
    let options = Options { sample_grid: grid, depth: 16, antialiasing_enabled: false, ..Options::default() };
    Frame::new(&options, time, 0.0, size).render_rgba8()
}

/// The converged references at [`INSTANTS`]; `progress` hears each one.
pub fn references(size: (u32, u32), grid: u32, mut progress: impl FnMut(&str)) -> Vec<image::RgbaImage> {
    INSTANTS
        .iter()
        .map(|&time| {
            progress(&format!("converged reference at iTime {time} ({grid}² samples per pixel, f64)"));
            reference(size, grid, time)
        })
        .collect()
}

/// The FLIP mean of the frame `renderer` draws at `time` against `reference`.
pub fn error_at(
    gpu: &Gpu,
    renderer: &mut OffscreenRenderer,
    time: f64,
    reference: &image::RgbaImage,
) -> Result<f64, MeasureError> {
    let frame = renderer.render(gpu, time, [0.0; 4])?;
    Ok(f64::from(compare::compare(reference, &frame, 0).flip_mean))
}

/// The errors of the frames `renderer` draws at [`INSTANTS`] against
/// `references`, one by one: the table's error of the point it draws is
/// their mean.
pub fn errors_of(
    gpu: &Gpu,
    renderer: &mut OffscreenRenderer,
    references: &[image::RgbaImage],
) -> Result<[f64; 3], MeasureError> {
    let mut errors = [0.0; 3];
    for ((error, &time), reference) in errors.iter_mut().zip(&INSTANTS).zip(references) {
        *error = error_at(gpu, renderer, time, reference)?;
    }
    Ok(errors)
}

/// The mean of `errors`.
pub fn mean(errors: &[f64; 3]) -> f64 {
    errors.iter().sum::<f64>() / errors.len() as f64
}

/// Measures every row; `progress` hears what is being measured.
pub fn measure(
    gpu: &Gpu,
    size: (u32, u32),
    reference_grid: u32,
    frames: usize,
    mut progress: impl FnMut(&str),
) -> Result<Vec<TableRow>, MeasureError> {
    let references = references(size, reference_grid, &mut progress);
    let source = WgslSource::embedded();
    let (seed, _) = resolve_pass(gpu, &Options::default(), &source);
    let mut rows = Vec::new();
    for config in Config::choices() {
        let start = Point { config, scale: 1.0 }.apply(seed.options());
        let mut renderer = OffscreenRenderer::new(gpu, &start, size)?;
        for scale in SCALES {
            let point = Point { config, scale };
            progress(&point.describe());
            let drawn = seed.with_options(&point.apply(seed.options()));
            renderer.set_options(gpu, drawn.options());
            let flip_at_instants = errors_of(gpu, &mut renderer, &references)?;
            let tracer = NamedTracer::entry(&gpu.device, Entry::Window, &drawn, &source);
            let timing = measure_side_by_side(gpu, size, frames, &mut [tracer])?.remove(0);
            let flip_mean = mean(&flip_at_instants);
            rows.push(TableRow { config, scale, flip_mean, median_ms: timing.median_ms, flip_at_instants });
        }
    }
    Ok(rows)
}

/// The table as the CSV `budget::ErrorTable` reads, with how it was made.
pub fn csv_text(
    rows: &[TableRow],
    path: &str,
    size: (u32, u32),
    reference_grid: u32,
    frames: usize,
    device: &str,
) -> String {
    let instants: Vec<String> = INSTANTS.iter().map(f64::to_string).collect();
    let mut text = format!(
        "# The frame budget's error table: read by src/budget/errors.rs, which says how it is used.\n\
         # made by: spheres bench --error-table {path} --size {}x{} --frames {frames} --reference-grid {reference_grid} \
         (spheres {})\n\
         # size: {}x{}\n\
         # flip_mean: FLIP mean of the 8-bit frame against the f64 reference ({reference_grid}×{reference_grid} \
         samples per pixel, DEPTH 16), averaged over iTime {} (mouse 0)\n\
         # median_ms: median of {frames} frames through the renderer on {device}\n\
         # flip_t…: the FLIP mean at each of those instants\n\
         {HEADER}\n",
        size.0,
        size.1,
        env!("CARGO_PKG_VERSION"),
        size.0,
        size.1,
        instants.join(", "),
    );
    for row in rows {
        text.push_str(&csv_row(row));
        text.push('\n');
    }
    text
}
