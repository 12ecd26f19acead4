//! `spheres bench`: several tracers timed side by side, the report printed
//! on stdout (its last line `median_ms_per_frame: X`, for scripts); or, with
//! `--sweep`, the speed/accuracy trade measured over many configurations.

use std::path::{Path, PathBuf};

use anyhow::Context as _;

use super::options::OptionSources;
use super::progress_bar;
use crate::config::Options;
use crate::gpu::Gpu;
use crate::measure::bench::{self, Entry, NamedTracer};
use crate::measure::{budget_run, error_table, sweep, sweep_results};
use crate::render::{resolve_pass, Drawn, WgslSource};

/// What `spheres bench` is asked to measure.
#[derive(Debug, Clone)]
pub enum BenchMode {
    /// Tracers timed side by side (or, with `FRAME_BUDGET_MS`, the budget's
    /// controller over the frames).
    Time,
    /// The speed/accuracy trade into a folder; `chart_only` draws its chart
    /// again from an earlier sweep's results.
    Sweep { out: PathBuf, chart_only: bool },
    /// The frame budget's error table into a file.
    ErrorTable(PathBuf),
    /// The controller at eight budgets, charted into a folder.
    BudgetChart(PathBuf),
}

/// `spheres bench`'s arguments.
pub struct BenchArguments {
    pub mode: BenchMode,
    pub sources: OptionSources,
    pub size: (u32, u32),
    pub frames: u32,
    pub entries: Vec<Entry>,
    pub glsl_files: Vec<PathBuf>,
    /// Samples per side of the converged reference's pixel grid.
    pub reference_grid: u32,
}

/// Does what `arguments` ask, refusing combinations that mean nothing.
pub fn dispatch(arguments: &BenchArguments) -> anyhow::Result<()> {
    let sources = &arguments.sources;
    let (size, frames, grid) = (arguments.size, arguments.frames, arguments.reference_grid);
    match &arguments.mode {
        BenchMode::Sweep { out, chart_only } => {
            anyhow::ensure!(
                sources.shader.is_none(),
                "the sweep measures the built-in shader; leave out --shader, or time one file without --sweep"
            );
            anyhow::ensure!(sources.named_nothing(), "--sweep sets the options itself; leave out --set and --config");
            if *chart_only {
                redraw_sweep_chart(out)
            } else {
                sweep(size, frames, grid, out)
            }
        }
        BenchMode::ErrorTable(path) => {
            anyhow::ensure!(
                sources.named_nothing(),
                "--error-table measures the built-in shader with the options it sets itself; leave out --shader, \
                 --set and --config"
            );
            error_table(size, frames, grid, path)
        }
        BenchMode::BudgetChart(dir) => {
            anyhow::ensure!(
                sources.named_nothing(),
                "--budget-chart starts every budget from the seed's options with the built-in shader; leave out \
                 --shader, --set and --config"
            );
            budget_chart(frames, grid, dir)
        }
        BenchMode::Time => run(&BenchRequest {
            options: sources.options()?,
            shader: sources.shader()?,
            size,
            frames,
            entries: arguments.entries.clone(),
            glsl_files: arguments.glsl_files.clone(),
        }),
    }
}

/// One configuration to time.
pub struct BenchRequest {
    pub options: Options,
    pub shader: WgslSource,
    pub size: (u32, u32),
    pub frames: u32,
    /// Built-in tracers; when empty and no GLSL file is named, the one the
    /// options choose.
    pub entries: Vec<Entry>,
    /// Shadertoy `mainImage` files timed through the Shadertoy host.
    pub glsl_files: Vec<PathBuf>,
}

/// Times the tracers and prints the report; with `FRAME_BUDGET_MS`, runs
/// the budget's controller instead.
pub fn run(request: &BenchRequest) -> anyhow::Result<()> {
    let gpu = Gpu::new()?;
    let (drawn, choice) = resolve_pass(&gpu, &request.options, &request.shader);
    let options = drawn.options();
    if options.frame_budget_ms > 0.0 {
        anyhow::ensure!(
            request.entries.is_empty() && request.glsl_files.is_empty(),
            "FRAME_BUDGET_MS times the window's renderer at the points it chooses; leave out --entry and --glsl"
        );
        return run_budget(&gpu, &drawn, request, &choice.reason);
    }
    let chosen = request.entries.is_empty() && request.glsl_files.is_empty();
    let entries = if chosen { vec![Entry::chosen_by(&gpu.device, &drawn)] } else { request.entries.clone() };
    let mut tracers: Vec<NamedTracer> =
        entries.iter().map(|entry| NamedTracer::entry(&gpu.device, *entry, &drawn, &request.shader)).collect();
    for path in &request.glsl_files {
        let source =
            std::fs::read_to_string(path).with_context(|| format!("cannot read the GLSL shader {}", path.display()))?;
        tracers.push(NamedTracer::glsl(&gpu.device, &path.display().to_string(), &source, options)?);
    }
    let measurements = bench::measure_side_by_side(&gpu, request.size, request.frames as usize, &mut tracers)?;
    let settings: Vec<String> = options.key_values().iter().map(|(key, value)| format!("{key}={value}")).collect();
    let names: Vec<&str> = tracers.iter().map(|tracer| tracer.name.as_str()).collect();
    println!("device: {}", gpu.adapter_description());
    println!("size: {}x{}, entry: {}, {}", request.size.0, request.size.1, names.join(" + "), settings.join(" "));
    println!("shader: {}", request.shader.path());
    if chosen {
        println!("pass: {}", choice.reason);
    }
    let first = &measurements[0];
    println!("frames: {} after {} warm-up, timed by {}", first.frames, bench::WARM_UP_FRAMES, first.source.describe());
    for (tracer, measurement) in tracers.iter().zip(&measurements) {
        println!(
            "{:<8} median_ms: {:.3}, min_ms: {:.3}, max_ms: {:.3}",
            format!("{}:", tracer.line_label),
            measurement.median_ms,
            measurement.min_ms,
            measurement.max_ms
        );
    }
    for (name, measurement) in names.iter().zip(&measurements).skip(1) {
        println!("ratio {name}/{}: {:.2}", names[0], measurement.median_ms / first.median_ms);
    }
    if let Some(note) = bench::wide_spread_note(&measurements) {
        println!("{note}");
    }
    println!("median_ms_per_frame: {:.3}", first.median_ms);
    Ok(())
}

/// `bench --set FRAME_BUDGET_MS=B`: the controller over the frames, its
/// changes, the point it chose (as `--set` arguments for `spheres render`),
/// that point's error from the error table and the median frame time.
fn run_budget(gpu: &Gpu, drawn: &Drawn, request: &BenchRequest, pass: &str) -> anyhow::Result<()> {
    let options = drawn.options();
    let run = budget_run::run(gpu, drawn, &request.shader, request.size, request.frames as usize)?;
    let table = crate::budget::ErrorTable::shipped();
    println!("device: {}", gpu.adapter_description());
    println!(
        "size: {}x{}, FRAME_BUDGET_MS={}, {} frames after {} warm-up, timed by {}",
        request.size.0,
        request.size.1,
        options.frame_budget_ms,
        run.times_ms.len(),
        bench::WARM_UP_FRAMES,
        run.source.describe()
    );
    println!("pass: {pass}");
    match (run.calibration_frames, run.calibrated) {
        (0, _) => println!("costs: kept from an earlier start (SPHERES_CACHE_DIR, else ~/.cache/spheres)"),
        (frames, true) => {
            println!("costs: measured in {frames} frames ({:.1} s) before the counted ones", run.calibration_seconds)
        }
        (frames, false) => println!(
            "costs: still measuring after {frames} frames ({:.1} s): the counted frames go on measuring",
            run.calibration_seconds
        ),
    }
    println!("start: {}", run.start.describe());
    for change in &run.changes {
        println!("after frame {:>3} ({:.2} ms): {}", change.frame, change.frame_ms, change.point.describe());
    }
    for prediction in &run.predictions {
        let frames: Vec<String> = prediction.frames_ms.iter().map(|ms| format!("{ms:.2}")).collect();
        println!(
            "predicted {:.3} ms, drawn {:.3} ms ({:+.1} %): {} (frames {})",
            prediction.predicted_ms,
            prediction.drawn_ms,
            100.0 * (prediction.drawn_ms / prediction.predicted_ms - 1.0),
            prediction.point.describe(),
            frames.join(" ")
        );
    }
    println!("chosen: {}", run.chosen.describe());
    println!("chosen_set: {}", run.chosen.set_arguments().join(" "));
    let (width, height) = table.size;
    match run.error {
        Some(error) => println!(
            "error: FLIP mean {error:.4} (the error table's, measured at {width}x{height}: src/budget/error_table.csv)"
        ),
        None => println!("error: not in the error table (a start outside the budget's choices)"),
    }
    // Why a budget is left unspent: the next step costs more.
    match run.next {
        Some(Some((point, error, predicted_ms))) => {
            println!("next: {}, FLIP {error:.4}, predicted {predicted_ms:.2} ms", point.describe())
        }
        Some(None) => println!("next: none (the chosen point is the error table's most exact)"),
        None => println!("next: not known (no evaluation in so few frames)"),
    }
    println!("last half median_ms: {:.3}", run.last_half_median_ms());
    println!("median_ms_per_frame: {:.3}", run.median_ms());
    Ok(())
}

/// `bench --sweep --chart-only`: the chart in `out` drawn again from the
/// results a sweep wrote there.
pub fn redraw_sweep_chart(out: &Path) -> anyhow::Result<()> {
    let chart = sweep_results::redraw_chart(out)?;
    eprintln!("wrote {}", chart.display());
    Ok(())
}

/// `bench --sweep`: the trade at `size`, written into `out`.
pub fn sweep(size: (u32, u32), frames: u32, reference_grid: u32, out: &Path) -> anyhow::Result<()> {
    let gpu = Gpu::new()?;
    let max = gpu.max_texture_size();
    let doubled = (size.0.checked_mul(2), size.1.checked_mul(2));
    anyhow::ensure!(
        matches!(doubled, (Some(w), Some(h)) if w <= max && h <= max),
        "--sweep also measures double the size, so --size may be at most {}x{} on this adapter",
        max / 2,
        max / 2
    );
    let cases = sweep::default_cases(size);
    let bar = progress_bar(cases.len() as u64 + 1, "{msg}");
    bar.set_message(format!("converged reference ({reference_grid}×{reference_grid} samples per pixel, f64)"));
    let reference = sweep::converged_reference(size, reference_grid);
    let rows = sweep::run(&gpu, &cases, frames as usize, &reference, |name| {
        bar.inc(1);
        bar.set_message(name.to_string());
    })?;
    bar.finish_and_clear();
    let device = gpu.adapter_description();
    let written = sweep::write_outputs(out, &rows, &device, reference_grid)?;
    print!("{}", sweep::markdown_table(&rows, &device, reference_grid));
    for path in written {
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}

/// `bench --error-table FILE`: the frame budget's error table at `size`.
pub fn error_table(size: (u32, u32), frames: u32, reference_grid: u32, path: &Path) -> anyhow::Result<()> {
    let gpu = Gpu::new()?;
    let steps = crate::budget::Config::choices().len() * error_table::SCALES.len() + crate::budget::INSTANTS.len();
    let bar = progress_bar(steps as u64, "{msg}");
    let rows = error_table::measure(&gpu, size, reference_grid, frames as usize, |step| {
        bar.inc(1);
        bar.set_message(step.to_string());
    })?;
    bar.finish_and_clear();
    let shown = path.display().to_string();
    let text = error_table::csv_text(&rows, &shown, size, reference_grid, frames as usize, &gpu.adapter_description());
    std::fs::write(path, text).with_context(|| format!("cannot write {}", path.display()))?;
    eprintln!("wrote {} ({} rows)", path.display(), rows.len());
    Ok(())
}

/// `bench --budget-chart DIR`: the controller at eight budgets, its chosen
/// points against the error table's front.
pub fn budget_chart(frames: u32, reference_grid: u32, dir: &Path) -> anyhow::Result<()> {
    let gpu = Gpu::new()?;
    let budgets = budget_run::chart_budgets(crate::budget::ErrorTable::shipped(), 8);
    let bar = progress_bar(budgets.len() as u64 + crate::budget::INSTANTS.len() as u64, "{msg}");
    let runs = budget_run::chart_runs(&gpu, &budgets, frames as usize, reference_grid, |step| {
        bar.inc(1);
        bar.set_message(step.to_string());
    })?;
    bar.finish_and_clear();
    let device = gpu.adapter_description();
    let written = budget_run::write_chart(dir, &runs, &device)?;
    print!("{}", budget_run::markdown_table(&runs, &device));
    for path in written {
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}
