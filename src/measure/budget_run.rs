//! `spheres bench --set FRAME_BUDGET_MS=B`: the window's budget controller
//! over the benchmark's frames. Each frame is drawn by the renderer at the
//! point in force (the window's path, `RENDER_SCALE`'s filter included),
//! timed as the benchmark times frames, and handed to the controller, which
//! moves the point as it does in the window. Where this adapter's costs
//! are not kept yet, the controller measures them first, in frames that
//! are not counted.

use super::bench::{check_frames_and_size, measure_side_by_side, Entry, MeasureError, NamedTracer};
use crate::budget::{AdapterBudget, CostKey, ErrorTable, KeptCosts, Point};
use crate::config::Options;
use crate::gpu::Gpu;
use crate::render::{
    resolve_pass, timed_frame_inputs, timing_target, Drawn, FrameTimer, Renderer, Target, TimingSource, WgslSource,
    FRAME_FORMAT, WARM_UP_FRAMES,
};
use crate::statistics::median_of;

/// A change of point during the run.
#[derive(Debug, Clone)]
pub struct PointChange {
    /// The timed frame after which it happened (0 is the first).
    pub frame: usize,
    /// The median frame time the controller saw last, in ms.
    pub frame_ms: f64,
    pub point: Point,
}

/// A point the controller moved to: the time it predicted, the time it
/// took.
#[derive(Debug, Clone)]
pub struct Prediction {
    pub point: Point,
    pub predicted_ms: f64,
    /// The median of its frames up to the next change (at most
    /// [`PREDICTION_FRAMES`] after the first, which settles).
    pub drawn_ms: f64,
    /// Those frames' times, the first included.
    pub frames_ms: Vec<f64>,
}

/// Frames of a new point whose median is compared with its prediction.
pub const PREDICTION_FRAMES: usize = 8;

/// What the run measured.
#[derive(Debug, Clone)]
pub struct BudgetRun {
    pub start: Point,
    /// Frames spent measuring this adapter's costs (not counted), and how
    /// long they took; 0 where they were kept from an earlier start.
    pub calibration_frames: usize,
    pub calibration_seconds: f64,
    /// Whether the measurement finished before the counted frames.
    pub calibrated: bool,
    /// Each point moved to, and the chosen one at the end, predicted
    /// against drawn.
    pub predictions: Vec<Prediction>,
    pub changes: Vec<PointChange>,
    /// The point in force at the end.
    pub chosen: Point,
    /// The table's error of the chosen point.
    pub error: Option<f64>,
    /// What a larger budget would buy next, as the controller predicts it
    /// at the end ([`BudgetController::next_more_exact`]); `None` inside
    /// when nothing is more exact, `None` outside before any evaluation.
    pub next: Option<Option<(Point, f64, f64)>>,
    /// Every timed frame's time, in order.
    pub times_ms: Vec<f64>,
    pub source: TimingSource,
}

impl BudgetRun {
    /// The median over all timed frames, settling included.
    pub fn median_ms(&self) -> f64 {
        median_of(&self.times_ms)
    }

    /// The median over the second half of the frames, after most settling.
    pub fn last_half_median_ms(&self) -> f64 {
        median_of(&self.times_ms[self.times_ms.len() / 2..])
    }
}

/// Runs `frames` frames at `size` under `drawn`'s `FRAME_BUDGET_MS`, after
/// the benchmark's warm-up frames at the starting point.
pub fn run(
    gpu: &Gpu,
    drawn: &Drawn,
    source: &WgslSource,
    size: (u32, u32),
    frames: usize,
) -> Result<BudgetRun, MeasureError> {
    check_frames_and_size(gpu, size, frames)?;
    let table = ErrorTable::shipped();
    let options = drawn.options();
    let start = Point::of(options);
    let key = CostKey::new(&gpu.adapter_description(), source.code());
    let mut budget =
        AdapterBudget::start(options.frame_budget_ms, table, start, size, key, KeptCosts::from_environment());
    let target = Target::storage(FRAME_FORMAT);
    let at_point = |point: Point| drawn.with_options(&point.apply(options));
    let mut renderer = Renderer::new(&gpu.device, target, &at_point(budget.controller.point()), source);
    let view = timing_target(&gpu.device, size);
    let timer = FrameTimer::new(gpu);
    for index in 0..WARM_UP_FRAMES {
        timer.time_frame(gpu, &mut renderer, &view, &timed_frame_inputs(index, size))?;
    }
    let measuring = std::time::Instant::now();
    let mut calibration_frames = 0;
    while budget.controller.calibrating().is_some() && measuring.elapsed() < MOST_CALIBRATION_TIME {
        let inputs = timed_frame_inputs(calibration_frames, size);
        let frame_ms = timer.time_frame(gpu, &mut renderer, &view, &inputs)?;
        calibration_frames += 1;
        if let Some(point) = budget.frame(frame_ms) {
            renderer.set_options(&at_point(point));
        }
    }
    let calibration_seconds = if calibration_frames > 0 { measuring.elapsed().as_secs_f64() } else { 0.0 };
    let calibrated = budget.controller.calibrating().is_none();
    let mut times_ms = Vec::with_capacity(frames);
    let mut changes = Vec::new();
    let mut recent = Vec::new();
    let mut predicted = vec![(0, budget.controller.point(), predicted_ms(&budget))];
    for index in 0..frames {
        let inputs = timed_frame_inputs(WARM_UP_FRAMES + index, size);
        let frame_ms = timer.time_frame(gpu, &mut renderer, &view, &inputs)?;
        times_ms.push(frame_ms);
        recent.push(frame_ms);
        if let Some(point) = budget.frame(frame_ms) {
            changes.push(PointChange { frame: index, frame_ms: median_of(&recent), point });
            predicted.push((index + 1, point, predicted_ms(&budget)));
            recent.clear();
            renderer.set_options(&at_point(point));
        }
    }
    let controller = &budget.controller;
    let errors = gpu.take_errors();
    if !errors.is_empty() {
        return Err(MeasureError::Validation(errors.join("; ")));
    }
    let predictions = predictions(&predicted, &times_ms);
    Ok(BudgetRun {
        start,
        calibration_frames,
        calibration_seconds,
        calibrated,
        predictions,
        changes,
        chosen: controller.point(),
        error: controller.error(),
        next: controller.evaluated().then(|| controller.next_more_exact()),
        times_ms,
        source: timer.source(),
    })
}

/// The longest a measurement of the costs may take before the run goes on
/// without it (it says so).
const MOST_CALIBRATION_TIME: std::time::Duration = std::time::Duration::from_secs(180);

/// What the controller predicts for the point in force.
fn predicted_ms(budget: &AdapterBudget) -> f64 {
    let point = budget.controller.point();
    budget.controller.model().map_or(f64::NAN, |model| model.predicted_ms(point.config, point.scale))
}

/// Each point's prediction against the median of its frames (from the
/// second: the first settles) up to the next change; points with fewer
/// than two such frames are left out.
fn predictions(predicted: &[(usize, Point, f64)], times_ms: &[f64]) -> Vec<Prediction> {
    predicted
        .iter()
        .enumerate()
        .filter_map(|(index, &(first, point, predicted_ms))| {
            let end = predicted.get(index + 1).map_or(times_ms.len(), |next| next.0);
            let frames = times_ms.get(first..end.min(first + 1 + PREDICTION_FRAMES))?;
            (frames.len() >= 3 && predicted_ms.is_finite()).then(|| Prediction {
                point,
                predicted_ms,
                drawn_ms: median_of(&frames[1..]),
                frames_ms: frames.to_vec(),
            })
        })
        .collect()
}

/// One budget of `bench --budget-chart`: its run and the error of the
/// point it chose, measured as the table measures its rows.
#[derive(Debug, Clone)]
pub struct ChartRun {
    pub budget_ms: f64,
    pub run: BudgetRun,
    pub measured_error: f64,
    /// The chosen point's own median time, timed after the run (the run's
    /// median holds the frames before it settled too).
    pub chosen_ms: f64,
}

/// Budgets spread evenly on a log scale over the table's times: from a
/// little over its cheapest point to a little over its dearest, so the
/// chart shows the controller at both ends of the trade.
pub fn chart_budgets(table: &ErrorTable, count: usize) -> Vec<f64> {
    let times: Vec<f64> = table.rows().map(|row| row.median_ms).filter(|ms| *ms > 0.0).collect();
    // Well above the cheapest point: the smallest frames are mostly the
    // fixed cost of a submission (milliseconds on lavapipe), which no point
    // avoids and the controller's cost per traced pixel does not model.
    let low = times.iter().copied().fold(f64::INFINITY, f64::min) * 5.0;
    let high = times.iter().copied().fold(0.0, f64::max) * 1.2;
    (0..count)
        .map(|index| {
            let budget = low * (high / low).powf(index as f64 / (count - 1).max(1) as f64);
            (budget * 10.0).round() / 10.0
        })
        .collect()
}

/// Runs the controller at each of `budgets` at the table's size, from the
/// seed's options, and measures the chosen point's error.
pub fn chart_runs(
    gpu: &Gpu,
    budgets: &[f64],
    frames: usize,
    reference_grid: u32,
    mut progress: impl FnMut(&str),
) -> Result<Vec<ChartRun>, MeasureError> {
    let size = ErrorTable::shipped().size;
    let references = super::error_table::references(size, reference_grid, &mut progress);
    budgets
        .iter()
        .map(|&budget_ms| {
            progress(&format!("FRAME_BUDGET_MS = {budget_ms}"));
            let options = Options { frame_budget_ms: budget_ms, ..Options::default() };
            let source = WgslSource::embedded();
            let (drawn, _) = resolve_pass(gpu, &options, &source);
            let run = run(gpu, &drawn, &source, size, frames)?;
            let chosen = drawn.with_options(&run.chosen.apply(&options));
            let mut renderer = crate::render::OffscreenRenderer::new(gpu, chosen.options(), size)?;
            let errors = super::error_table::errors_of(gpu, &mut renderer, &references)?;
            let measured_error = super::error_table::mean(&errors);
            let tracer = NamedTracer::entry(&gpu.device, Entry::Window, &chosen, &source);
            let chosen_ms = measure_side_by_side(gpu, size, frames.min(10), &mut [tracer])?.remove(0).median_ms;
            Ok(ChartRun { budget_ms, run, measured_error, chosen_ms })
        })
        .collect()
}

/// The chart of the chosen points (green, at their median time and
/// measured error) against the error table's front (red), and the same as
/// a Markdown table.
pub fn write_chart(
    dir: &std::path::Path,
    runs: &[ChartRun],
    device: &str,
) -> Result<Vec<std::path::PathBuf>, MeasureError> {
    use super::chart::{self, ChartPoint, Marker};
    let table = ErrorTable::shipped();
    let rows: Vec<_> = table.rows().collect();
    let on_front = chart::pareto_flags(&rows.iter().map(|row| (row.median_ms, row.flip_mean)).collect::<Vec<_>>());
    let mut points: Vec<ChartPoint> = rows
        .iter()
        .zip(on_front)
        .filter(|(_, front)| *front)
        .map(|(row, _)| ChartPoint {
            label: Point { config: row.config, scale: row.scale }.describe(),
            time_ms: row.median_ms,
            error: row.flip_mean,
            marker: Marker::Front,
        })
        .collect();
    points.extend(runs.iter().map(|chart_run| ChartPoint {
        label: format!("budget {} ms", chart_run.budget_ms),
        time_ms: chart_run.chosen_ms,
        error: chart_run.measured_error,
        marker: Marker::Chosen,
    }));
    let failed = |path: &std::path::Path| {
        let path = path.display().to_string();
        move |reason| MeasureError::Write { path, reason }
    };
    std::fs::create_dir_all(dir).map_err(failed(dir))?;
    let png = dir.join("budget.png");
    let (width, height) = table.size;
    let title = format!("Frame budget: chosen points (green) on the error table's front (red), {width}×{height}");
    chart::draw(&png, &points, &title)
        .map_err(|error| MeasureError::Chart { path: png.display().to_string(), message: error.to_string() })?;
    let markdown = dir.join("budget.md");
    std::fs::write(&markdown, markdown_table(runs, device)).map_err(failed(&markdown))?;
    Ok(vec![png, markdown])
}

/// The runs as a Markdown table: budget, chosen point, median time, the
/// table's error of the point and the measured one.
pub fn markdown_table(runs: &[ChartRun], device: &str) -> String {
    let size = ErrorTable::shipped().size;
    let frames = runs.first().map_or(0, |chart_run| chart_run.run.times_ms.len());
    let mut text = format!(
        "Device: {device}. {}x{}, {frames} frames after {WARM_UP_FRAMES} warm-up from the seed's options; errors \
         are FLIP means over the error table's instants against the f64 reference.\n\n\
         | FRAME_BUDGET_MS | chosen point | changes | run's median ms | last half's | chosen point's ms | table's FLIP | measured FLIP |\n\
         | --- | --- | --- | --- | --- | --- | --- | --- |\n",
        size.0, size.1
    );
    for chart_run in runs {
        let run = &chart_run.run;
        let predicted = run.error.map_or_else(|| "—".to_string(), |error| format!("{error:.4}"));
        text.push_str(&format!(
            "| {} | {} | {} | {:.2} | {:.2} | {:.2} | {predicted} | {:.4} |\n",
            chart_run.budget_ms,
            run.chosen.describe(),
            run.changes.len(),
            run.median_ms(),
            run.last_half_median_ms(),
            chart_run.chosen_ms,
            chart_run.measured_error
        ));
    }
    text
}
