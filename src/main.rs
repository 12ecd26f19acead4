//! The `spheres` command line: the demo window, offscreen renders and the
//! example config. Parsing and error reporting only; the work is in the library.

use std::io::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context as _;
use clap::{Args, Parser, Subcommand};

use spheres::accumulate;
use spheres::bench;
use spheres::config::{self, OPTION_SPECS};
use spheres::frame_values;
use spheres::gpu::Gpu;
use spheres::offscreen;
use spheres::provenance::{self, Provenance};
use spheres::window;

#[derive(Parser)]
#[command(
    name = "spheres",
    version,
    about = "Bouncing spheres: a raytraced room of spheres, ported from a Shadertoy shader to WGSL",
    long_about = "Bouncing spheres (\"Springende Sphären\"): a raytraced room built only of spheres, \
                  with four bouncing spheres, one point light, Phong shading, hard shadows and \
                  reflections, while the camera orbits.\n\n\
                  Without a command, opens the demo window.",
    after_help = config_help(),
    args_conflicts_with_subcommands = true
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    #[command(flatten)]
    window: WindowArgs,
}

#[derive(Subcommand)]
enum Command {
    /// Open the demo window (the default): drag with the left mouse button to steer the camera; keys below.
    #[command(after_help = config_help())]
    Window(WindowArgs),
    /// Render one frame offscreen and write it as a PNG.
    #[command(after_help = config_help())]
    Render(RenderArgs),
    /// Time frames of one configuration on the GPU (the last line is `median_ms_per_frame: X`),
    /// or with --sweep measure the speed/accuracy trade over many.
    #[command(after_help = config_help())]
    Bench(BenchArgs),
    /// Render a deterministic PNG sequence: a fixed time step, every frame written, none dropped.
    #[command(after_help = RECORD_HELP)]
    Record(RecordArgs),
    /// Serve the browser page (web/, WebGPU) and the shader on http://127.0.0.1; options come from its URL,
    /// for example /web/index.html?DEPTH=5&time=1&mouse=250,0.
    Serve(ServeArgs),
    /// Print the commented example config (all keys with their defaults and ranges).
    ExampleConfig,
}

#[derive(Args)]
struct ServeArgs {
    /// The port on 127.0.0.1; 0 takes a free one.
    #[arg(long, default_value_t = 8000)]
    port: u16,
    /// The folder that holds web/ and shaders/ (default: the repository this binary was built from).
    #[arg(long, value_name = "DIR")]
    root: Option<PathBuf>,
}

/// Where the options come from; shared by every command that renders.
#[derive(Args, Clone, Default)]
struct OptionArgs {
    /// Read options from this TOML file (default: spheres.toml in the working directory, when present).
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
    /// Set one option, overriding the config file; repeatable, e.g. --set ANTIALIASING_ENABLED=false.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Use this WGSL file instead of the built-in shader (the window reloads it on save).
    #[arg(long, value_name = "FILE.wgsl")]
    shader: Option<PathBuf>,
}

impl OptionArgs {
    /// The shader to render with: the file given by --shader, checked by naga, or the built-in one.
    fn shader_source(&self) -> anyhow::Result<spheres::shader::WgslSource> {
        match &self.shader {
            Some(path) => spheres::shader::WgslSource::from_file(path).map_err(anyhow::Error::msg),
            None => Ok(spheres::shader::WgslSource::embedded()),
        }
    }
}

#[derive(Args, Clone, Default)]
struct WindowArgs {
    /// Initial window size in logical pixels.
    #[arg(long, value_name = "WxH", value_parser = frame_values::parse_size)]
    size: Option<(u32, u32)>,
    #[command(flatten)]
    options: OptionArgs,
}

#[derive(Args)]
struct RenderArgs {
    /// Shadertoy's iTime in seconds.
    #[arg(long, default_value_t = 0.0, value_parser = frame_values::parse_time, allow_negative_numbers = true)]
    time: f64,
    /// Shadertoy's iMouse in pixels, origin bottom-left: X,Y (or X,Y,Z,W). Only X steers the camera.
    #[arg(long, default_value = "0,0", value_parser = frame_values::parse_mouse, allow_hyphen_values = true)]
    mouse: [f32; 4],
    /// Frame size in pixels.
    #[arg(long, default_value = "1000x563", value_name = "WxH", value_parser = frame_values::parse_size)]
    size: (u32, u32),
    /// Where to write the PNG.
    #[arg(long, value_name = "FILE.png")]
    out: PathBuf,
    /// Average this many frames of the same instant, each with its samples shifted by a
    /// different sub-pixel offset, so the frame converges towards the many-sample reference.
    #[arg(long, default_value_t = 1, value_name = "FRAMES", value_parser = clap::value_parser!(u32).range(1..=65_536))]
    accumulate: u32,
    #[command(flatten)]
    options: OptionArgs,
}

const RECORD_HELP: &str = "Frames are named frame-000000.png, frame-000001.png, … and carry their provenance.\n\
Turn them into a video with ffmpeg, for example:\n  \
ffmpeg -framerate 30 -i DIR/frame-%06d.png -c:v libx264 -pix_fmt yuv420p clip.mp4";

#[derive(Args)]
struct RecordArgs {
    /// Time of the first frame in seconds.
    #[arg(long, default_value_t = 0.0, value_parser = frame_values::parse_time, allow_negative_numbers = true)]
    from: f64,
    /// Time of the end of the clip in seconds (not included).
    #[arg(long, value_parser = frame_values::parse_time, allow_negative_numbers = true)]
    to: f64,
    /// Frames per second of animation time.
    #[arg(long, default_value_t = 30, value_parser = clap::value_parser!(u32).range(1..=1000))]
    fps: u32,
    /// Frame size in pixels.
    #[arg(long, default_value = "1000x563", value_name = "WxH", value_parser = frame_values::parse_size)]
    size: (u32, u32),
    /// Shadertoy's iMouse for every frame: X,Y (or X,Y,Z,W).
    #[arg(long, default_value = "0,0", value_parser = frame_values::parse_mouse, allow_hyphen_values = true)]
    mouse: [f32; 4],
    /// The folder for the frames (created when missing).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    #[command(flatten)]
    options: OptionArgs,
}

#[derive(Args)]
struct BenchArgs {
    /// Frame size in pixels.
    #[arg(long, default_value = "640x360", value_name = "WxH", value_parser = frame_values::parse_size)]
    size: (u32, u32),
    /// Frames to time after the warm-up; the median of their times is reported.
    #[arg(long, default_value_t = 30, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    frames: u32,
    /// Which entry point traces the frame: the product's fragment pass, the same functions from compute
    /// (PASS = "compute"), or the original's GLSL through a Shadertoy host. Repeat it to time several side
    /// by side, frame by frame in one run; the last line is then the first entry's median. Default: the
    /// config's PASS.
    #[arg(long, value_enum)]
    entry: Vec<bench::Entry>,
    /// Sweep samples per pixel, DEPTH 1 to 8, both intersections and resolution at --size, with
    /// errors against a converged f64 reference; writes results.md, results.csv and tradeoff.png.
    #[arg(long, requires = "out")]
    sweep: bool,
    /// The folder for the sweep's results.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Samples per pixel of the converged reference, as an N × N grid.
    #[arg(long, default_value_t = 12, value_name = "N", value_parser = clap::value_parser!(u32).range(2..=32))]
    reference_grid: u32,
    #[command(flatten)]
    options: OptionArgs,
}

/// The config keys, for the help text of every command.
fn config_help() -> String {
    let mut text = String::from("Config keys (for --set and the config file):\n");
    for spec in OPTION_SPECS {
        text.push_str(&format!(
            "  {:<24} default {:<6} {}; {}\n",
            spec.key,
            spec.default,
            config::describe_kind(spec.kind),
            spec.help
        ));
    }
    text.push_str(&format!(
        "\nIn the window: drag with the left mouse button to steer the camera. Keys: {}.",
        window::KEY_HELP
    ));
    text
}

/// wgpu_hal is silenced by default: with no Vulkan driver, its loader
/// messages would bury the one line that says what to install (RUST_LOG
/// brings them back).
fn main() -> ExitCode {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn,wgpu_hal=off")).init();
    let cli = Cli::parse();
    let result = match cli.command {
        None => run_window(&cli.window),
        Some(Command::Window(args)) => run_window(&args),
        Some(Command::Render(args)) => run_render(&args),
        Some(Command::Bench(args)) => run_bench(&args),
        Some(Command::Record(args)) => run_record(&args),
        Some(Command::Serve(args)) => run_serve(&args),
        Some(Command::ExampleConfig) => {
            print!("{}", config::example_config());
            Ok(())
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::FAILURE
        }
    }
}

fn load_options(args: &OptionArgs) -> anyhow::Result<config::Options> {
    Ok(config::load(args.config.as_deref(), &args.set)?)
}

fn run_window(args: &WindowArgs) -> anyhow::Result<()> {
    let options = load_options(&args.options)?;
    // The file the options came from is watched: saving it applies the edit.
    let watched = match &args.options.config {
        Some(path) => Some(path.clone()),
        None => Some(PathBuf::from(config::DEFAULT_CONFIG_FILE)).filter(|path| path.exists()),
    };
    let watch = watched.map(|path| spheres::config_watch::ConfigWatcher::new(path, args.options.set.clone()));
    let shader = args.options.shader_source()?;
    let shader_file = args.options.shader.clone();
    window::run(options, args.size.unwrap_or(window::DEFAULT_WINDOW_SIZE), watch, shader, shader_file)
}

fn run_render(args: &RenderArgs) -> anyhow::Result<()> {
    let options = load_options(&args.options)?;
    anyhow::ensure!(
        args.options.shader.is_none() || args.accumulate == 1,
        "--shader and --accumulate do not combine yet: accumulation uses the built-in shader"
    );
    let gpu = Gpu::new()?;
    let image = if args.accumulate > 1 {
        let bar = indicatif::ProgressBar::new(u64::from(args.accumulate))
            .with_style(progress_style("accumulating {pos}/{len} frames"));
        let image =
            accumulate::accumulate(&gpu, &options, args.size, args.time, args.mouse, args.accumulate, |done| {
                bar.set_position(u64::from(done))
            })?;
        bar.finish_and_clear();
        image
    } else {
        let mut renderer = offscreen::OffscreenRenderer::new(&gpu, &options, args.size)?;
        if args.options.shader.is_some() {
            renderer.renderer.set_shader(&gpu.device, &args.options.shader_source()?).map_err(anyhow::Error::msg)?;
        }
        renderer.render(&gpu, args.time, args.mouse)?
    };
    let provenance = Provenance {
        time: args.time,
        mouse: args.mouse,
        size: args.size,
        options,
        adapter: gpu.adapter_description(),
        accumulated_frames: args.accumulate,
        shader: args.options.shader.as_ref().map(|path| path.display().to_string()),
    };
    provenance::write_png(&args.out, &image, &provenance)
        .with_context(|| format!("cannot write the frame to {}", args.out.display()))?;
    eprintln!(
        "wrote {} ({}×{}, time {}, {})",
        args.out.display(),
        args.size.0,
        args.size.1,
        args.time,
        gpu.adapter_description()
    );
    Ok(())
}

fn run_bench(args: &BenchArgs) -> anyhow::Result<()> {
    anyhow::ensure!(
        args.options.shader.is_none() || !args.sweep,
        "the sweep measures the built-in shader; leave out --shader, or time one file without --sweep"
    );
    let options = load_options(&args.options)?;
    let shader = args.options.shader_source()?;
    let gpu = Gpu::new()?;
    if args.sweep {
        return run_sweep(args, &gpu);
    }
    let chosen = if args.entry.is_empty() {
        vec![match options.pass {
            config::TracePass::Fragment => bench::Entry::Fragment,
            config::TracePass::Compute => bench::Entry::Compute,
        }]
    } else {
        args.entry.clone()
    };
    let measurements =
        bench::measure_side_by_side(&gpu, &options, args.size, args.frames as usize, &chosen, &shader)?;
    let settings: Vec<String> = options.key_values().iter().map(|(key, value)| format!("{key}={value}")).collect();
    let entries: Vec<String> = chosen.iter().map(|entry| format!("{entry:?}")).collect();
    println!("device: {}", gpu.adapter_description());
    println!("size: {}x{}, entry: {}, {}", args.size.0, args.size.1, entries.join(" + "), settings.join(" "));
    println!("shader: {}", shader.path);
    let first = &measurements[0];
    let source = match first.source {
        bench::TimingSource::GpuTimestamps => "GPU timestamps around the pass",
        bench::TimingSource::WallClock => "wall time from submit to idle (no timestamp queries on this adapter)",
    };
    println!("frames: {} after {} warm-up, timed by {source}", first.frames, bench::WARM_UP_FRAMES);
    for (entry, measurement) in chosen.iter().zip(&measurements) {
        println!(
            "{:<8} median_ms: {:.3}, min_ms: {:.3}, max_ms: {:.3}",
            format!("{entry:?}:").to_lowercase(),
            measurement.median_ms,
            measurement.min_ms,
            measurement.max_ms
        );
    }
    for (entry, measurement) in chosen.iter().zip(&measurements).skip(1) {
        println!("ratio {:?}/{:?}: {:.2}", entry, chosen[0], measurement.median_ms / first.median_ms);
    }
    println!("median_ms_per_frame: {:.3}", first.median_ms);
    Ok(())
}

fn run_serve(args: &ServeArgs) -> anyhow::Result<()> {
    let root = args.root.clone().unwrap_or_else(spheres::serve::default_root);
    let server = spheres::serve::PageServer::bind(&root, args.port)?;
    // The first line is the address, for people and for scripts. A reader
    // that stops reading must not stop the server, so write errors are ignored.
    let mut out = std::io::stdout();
    let _ = writeln!(out, "serving {}", server.url());
    let _ = writeln!(
        out,
        "from {}; Ctrl+C stops it. Options go in the URL, for example ?DEPTH=5&ANTIALIASING_ENABLED=false",
        root.display()
    );
    server.run();
    Ok(())
}

/// A progress bar with an estimate of the time left, on stderr.
fn progress_style(message: &str) -> indicatif::ProgressStyle {
    indicatif::ProgressStyle::with_template(&format!("{{bar:40}} {message} ({{elapsed}} so far, about {{eta}} left)"))
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
}

fn run_sweep(args: &BenchArgs, gpu: &Gpu) -> anyhow::Result<()> {
    let out = args.out.as_deref().expect("clap requires --out with --sweep");
    anyhow::ensure!(
        args.options.set.is_empty() && args.options.config.is_none(),
        "--sweep sets the options itself; leave out --set and --config"
    );
    let max = gpu.max_texture_size();
    let doubled = (args.size.0.checked_mul(2), args.size.1.checked_mul(2));
    anyhow::ensure!(
        matches!(doubled, (Some(w), Some(h)) if w <= max && h <= max),
        "--sweep also measures double the size, so --size may be at most {}x{} on this adapter",
        max / 2,
        max / 2
    );
    let cases = spheres::sweep::default_cases(args.size);
    let bar = indicatif::ProgressBar::new(cases.len() as u64 + 1).with_style(progress_style("{msg}"));
    bar.set_message(format!("converged reference ({0}×{0} samples per pixel, f64)", args.reference_grid));
    let reference = spheres::sweep::converged_reference(args.size, args.reference_grid);
    let rows = spheres::sweep::run(gpu, &cases, args.frames as usize, &reference, |name| {
        bar.inc(1);
        bar.set_message(name.to_string());
    })?;
    bar.finish_and_clear();
    let device = gpu.adapter_description();
    let written = spheres::sweep::write_outputs(out, &rows, &device, args.reference_grid)?;
    print!("{}", spheres::sweep::markdown_table(&rows, &device, args.reference_grid));
    for path in written {
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}

fn run_record(args: &RecordArgs) -> anyhow::Result<()> {
    anyhow::ensure!(args.to > args.from, "--to ({}) must be later than --from ({})", args.to, args.from);
    let options = load_options(&args.options)?;
    // Frame i is at from + i / fps, exactly (no accumulated step error), for
    // every i whose time lies before --to.
    let frame_time = |index: u64| args.from + index as f64 / f64::from(args.fps);
    let estimate = ((args.to - args.from) * f64::from(args.fps)).ceil();
    anyhow::ensure!(estimate <= 10_000_000.0, "{estimate} frames is more than this command will write");
    let mut count = (estimate as u64).saturating_sub(1);
    while frame_time(count) < args.to {
        count += 1;
    }
    std::fs::create_dir_all(&args.out).with_context(|| format!("cannot create {}", args.out.display()))?;
    let shader = args.options.shader_source()?;
    let gpu = Gpu::new()?;
    let mut renderer = offscreen::OffscreenRenderer::new(&gpu, &options, args.size)?;
    renderer.renderer.set_shader(&gpu.device, &shader).map_err(anyhow::Error::msg)?;
    let adapter = gpu.adapter_description();
    let bar = indicatif::ProgressBar::new(count).with_style(progress_style("frame {pos}/{len}"));
    for index in 0..count {
        let time = frame_time(index);
        let image = renderer.render(&gpu, time, args.mouse)?;
        let path = args.out.join(format!("frame-{index:06}.png"));
        let provenance = Provenance {
            time,
            mouse: args.mouse,
            size: args.size,
            options,
            adapter: adapter.clone(),
            accumulated_frames: 1,
            shader: args.options.shader.as_ref().map(|path| path.display().to_string()),
        };
        provenance::write_png(&path, &image, &provenance)?;
        bar.inc(1);
    }
    bar.finish_and_clear();
    eprintln!("wrote {count} frames to {} ({} fps, {}×{})", args.out.display(), args.fps, args.size.0, args.size.1);
    Ok(())
}
