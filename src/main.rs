//! The `spheres` command line: parses the arguments and hands them to the
//! library's [`spheres::commands`] (or the window, or the server). Nothing
//! else happens here.

use std::io::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};

use clap::{Args, Parser, Subcommand};

use spheres::commands::bench::BenchRequest;
use spheres::commands::record::{RecordRequest, Recorded, Span};
use spheres::commands::render::RenderRequest;
use spheres::config::{self, watch::ConfigWatcher};
use spheres::measure::bench::Entry;
use spheres::output::ClipTarget;
use spheres::render::{FrameInputs, WgslSource};
use spheres::window::{self, WindowSetup};

#[derive(Parser)]
#[command(
    name = "spheres",
    version,
    about = "Bouncing spheres: a raytraced room of spheres, ported from a Shadertoy shader to WGSL",
    long_about = "Bouncing spheres (\"Springende Sphären\"): a raytraced room built only of spheres, \
                  with four bouncing spheres, one point light, Phong shading, hard shadows and \
                  reflections, while the camera orbits.\n\n\
                  Without a command, opens the demo window.",
    after_help = options_help(),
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
    #[command(after_help = options_help())]
    Window(WindowArgs),
    /// Render one frame offscreen and write it as a PNG.
    #[command(after_help = options_help())]
    Render(RenderArgs),
    /// Time frames of one configuration on the GPU (the last line is `median_ms_per_frame: X`),
    /// or with --sweep measure the speed/accuracy trade over many.
    #[command(after_help = options_help())]
    Bench(BenchArgs),
    /// Record a clip: PNG frames, MP4, WebM, GIF or raw frames on stdout, at a fixed time step, every frame
    /// written, none dropped; --loop records one seamless period.
    #[command(after_help = RECORD_HELP)]
    Record(RecordArgs),
    /// Serve the browser page (WebGPU) on http://127.0.0.1: the same files export-web writes; options come
    /// from its URL, for example /?DEPTH=5&time=1&mouse=250,0.
    Serve(ServeArgs),
    /// Write the browser page as a static site into DIR (the page, its scripts, the shader and the option
    /// table), for any file server: python3 -m http.server -d DIR, a project page, a CDN.
    ExportWeb(ExportWebArgs),
    /// Print the commented example config (all keys with their defaults and ranges).
    ExampleConfig(ExampleConfigArgs),
    /// Print the built-in raytracer as one WGSL module: the parts of shaders/raytracer/ concatenated, as the
    /// renderer and the browser page take it; a starting point for a --shader file.
    Shader,
}

#[derive(Args)]
struct ExampleConfigArgs {
    /// Print the keys as the README's Markdown table instead.
    #[arg(long)]
    markdown: bool,
}

#[derive(Args)]
struct ServeArgs {
    /// The port on 127.0.0.1; 0 takes a free one.
    #[arg(long, default_value_t = 8000)]
    port: u16,
    #[command(flatten)]
    site: SiteArgs,
}

#[derive(Args)]
struct ExportWebArgs {
    /// The folder to write; made when missing. One holding other files than the site's is refused.
    #[arg(value_name = "DIR")]
    dir: PathBuf,
    #[command(flatten)]
    site: SiteArgs,
}

/// Where the page's files come from; shared by serve and export-web.
#[derive(Args)]
struct SiteArgs {
    /// A checkout whose web/ and shaders/raytracer/ are used instead of the copies built into the binary
    /// (serve reads them again on every request, so an edit shows on reload).
    #[arg(long, value_name = "CHECKOUT")]
    root: Option<PathBuf>,
}

impl SiteArgs {
    fn source(&self) -> anyhow::Result<spheres::web::SiteSource> {
        Ok(match &self.root {
            Some(root) => spheres::web::SiteSource::checkout(root)?,
            None => spheres::web::SiteSource::Embedded,
        })
    }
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
    fn options(&self) -> anyhow::Result<config::Options> {
        Ok(config::load(self.config.as_deref(), &self.set)?)
    }

    /// The shader to render with: the file given by --shader, checked by naga, or the built-in one.
    fn shader(&self) -> anyhow::Result<WgslSource> {
        Ok(match &self.shader {
            Some(path) => WgslSource::from_file(path)?,
            None => WgslSource::embedded(),
        })
    }
}

#[derive(Args, Clone, Default)]
struct WindowArgs {
    /// Initial window size in logical pixels.
    #[arg(long, value_name = "WxH", value_parser = config::parse_size)]
    size: Option<(u32, u32)>,
    #[command(flatten)]
    options: OptionArgs,
}

#[derive(Args)]
struct RenderArgs {
    /// Shadertoy's iTime in seconds.
    #[arg(long, default_value_t = 0.0, value_parser = config::parse_time, allow_negative_numbers = true)]
    time: f64,
    /// Shadertoy's iMouse in pixels, origin bottom-left: X,Y (or X,Y,Z,W). Only X steers the camera.
    #[arg(long, default_value = "0,0", value_parser = config::parse_mouse, allow_hyphen_values = true)]
    mouse: [f32; 4],
    /// Frame size in pixels.
    #[arg(long, default_value = "1000x563", value_name = "WxH", value_parser = config::parse_size)]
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

const RECORD_HELP: &str = "--out chooses what is written, by its name:\n  \
DIR        PNG frames frame-000000.png, frame-000001.png, … with their provenance (the folder is created)\n  \
CLIP.mp4   H.264 video through ffmpeg (Debian package ffmpeg); --crf sets its quality (default 18)\n  \
CLIP.webm  VP9 video through ffmpeg; --crf default 30\n  \
CLIP.gif   a GIF that repeats forever, a 256-colour palette per frame, at most 50 fps\n  \
-          raw RGBA frames on stdout, for a pipe:\n             \
spheres record --loop --size 640x360 --fps 30 --out - | ffmpeg -f rawvideo -pix_fmt rgba -s 640x360 -r 30 -i - clip.mkv\n\
A clip file is written under a hidden temporary name beside it and renamed when complete, so a failure or \
Ctrl+C leaves nothing half-written under its name.";

#[derive(Args)]
struct RecordArgs {
    /// Time of the first frame in seconds.
    #[arg(long, default_value_t = 0.0, value_parser = config::parse_time, allow_negative_numbers = true)]
    from: f64,
    /// Time of the end of the clip in seconds (not included).
    #[arg(long, value_parser = config::parse_time, allow_negative_numbers = true, required_unless_present = "loop_once", conflicts_with = "loop_once")]
    to: Option<f64>,
    /// Record exactly one period of the animation (2π seconds) in a whole number of frames, so that the clip
    /// loops without a seam or a repeated frame: round(2π · fps) frames, 2π / that apart.
    #[arg(long = "loop", id = "loop_once")]
    loop_once: bool,
    /// Frames per second.
    #[arg(long, default_value_t = 30, value_parser = clap::value_parser!(u32).range(1..=1000))]
    fps: u32,
    /// Frame size in pixels.
    #[arg(long, default_value = "1000x563", value_name = "WxH", value_parser = config::parse_size)]
    size: (u32, u32),
    /// Shadertoy's iMouse for every frame: X,Y (or X,Y,Z,W).
    #[arg(long, default_value = "0,0", value_parser = config::parse_mouse, allow_hyphen_values = true)]
    mouse: [f32; 4],
    /// A folder for PNG frames, a .mp4, .webm or .gif file, or - for raw RGBA frames on stdout.
    #[arg(long, value_name = "DIR|CLIP.mp4|CLIP.webm|CLIP.gif|-", allow_hyphen_values = true)]
    out: PathBuf,
    /// MP4 and WebM quality as ffmpeg's constant rate factor: 0 is lossless, higher is smaller (default 18
    /// for MP4, 30 for WebM).
    #[arg(long, value_name = "CRF")]
    crf: Option<u32>,
    #[command(flatten)]
    options: OptionArgs,
}

#[derive(Args)]
struct BenchArgs {
    /// Frame size in pixels.
    #[arg(long, default_value = "640x360", value_name = "WxH", value_parser = config::parse_size)]
    size: (u32, u32),
    /// Frames to time after the warm-up; the median of their times is reported.
    #[arg(long, default_value_t = 30, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    frames: u32,
    /// What traces the frame: the product's fragment pass in one pass (with antialiasing: the seed's grid),
    /// adaptive antialiasing's two passes, the same functions from compute (PASS = "compute"), or the
    /// original's algorithm restated in GLSL through a Shadertoy host. Repeat it to time several side by
    /// side, frame by frame in one run; the last line is then the first entry's median. Default: what the
    /// options choose (PASS and ANTIALIASING_MODE).
    #[arg(long, value_enum)]
    entry: Vec<Entry>,
    /// Also time this Shadertoy `mainImage` GLSL file through the Shadertoy host, side by side with the
    /// entries (for example the original shader); ANTIALIASING_ENABLED and DEPTH reach it as #defines.
    /// Repeatable.
    #[arg(long, value_name = "FILE.glsl")]
    glsl: Vec<PathBuf>,
    /// Sweep samples per pixel, DEPTH 1 to 8, both intersections and resolution at --size, with
    /// errors against a converged f64 reference; writes results.md, results.csv and tradeoff.png.
    #[arg(long, requires = "out")]
    sweep: bool,
    /// The folder for the sweep's results.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// With --sweep: measure nothing, draw DIR/tradeoff.png again from the DIR/results.csv and
    /// DIR/results.md an earlier sweep wrote (after a change to the chart).
    #[arg(long, requires = "sweep")]
    chart_only: bool,
    /// Measure the frame budget's error table into FILE: every configuration FRAME_BUDGET_MS chooses
    /// from at render scales 0.25 to 2, FLIP against the converged reference at three instants, and
    /// its time at --size (the shipped table is src/budget/error_table.csv, at 320x180).
    #[arg(long, value_name = "FILE.csv", conflicts_with = "sweep")]
    error_table: Option<PathBuf>,
    /// Run the frame budget's controller at eight budgets over the error table's range, at the table's
    /// size, and write DIR/budget.png (the chosen points against the table's front) and DIR/budget.md.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["sweep", "error_table"])]
    budget_chart: Option<PathBuf>,
    /// Samples per pixel of the converged reference, as an N × N grid.
    #[arg(long, default_value_t = 12, value_name = "N", value_parser = clap::value_parser!(u32).range(2..=32))]
    reference_grid: u32,
    #[command(flatten)]
    options: OptionArgs,
}

/// The config keys and the window's keys, for the help text of every command.
fn options_help() -> String {
    format!(
        "{}\nIn the window: drag with the left mouse button to steer the camera. Keys: {}.",
        config::help_text(),
        window::key_help()
    )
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
        Some(Command::ExportWeb(args)) => run_export_web(&args),
        Some(Command::ExampleConfig(args)) => {
            print_text(&if args.markdown { config::markdown_table() } else { config::example_config() })
        }
        Some(Command::Shader) => print_text(&spheres::render::WgslSource::embedded().listing()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::FAILURE
        }
    }
}

fn run_window(args: &WindowArgs) -> anyhow::Result<()> {
    let options = args.options.options()?;
    // The file the options came from is watched: saving it applies the edit.
    let watched = match &args.options.config {
        Some(path) => Some(path.clone()),
        None => Some(PathBuf::from(config::DEFAULT_CONFIG_FILE)).filter(|path| path.exists()),
    };
    window::run(WindowSetup {
        options,
        size: args.size.unwrap_or(window::DEFAULT_WINDOW_SIZE),
        watch: watched.map(|path| ConfigWatcher::new(path, args.options.set.clone())),
        shader: args.options.shader()?,
        shader_file: args.options.shader.clone(),
    })
}

fn run_render(args: &RenderArgs) -> anyhow::Result<()> {
    spheres::commands::render::run(&RenderRequest {
        options: args.options.options()?,
        shader: args.options.shader()?,
        inputs: FrameInputs::new(args.time, args.size, args.mouse),
        accumulate: args.accumulate,
        out: args.out.clone(),
    })
}

fn run_bench(args: &BenchArgs) -> anyhow::Result<()> {
    if args.sweep {
        anyhow::ensure!(
            args.options.shader.is_none(),
            "the sweep measures the built-in shader; leave out --shader, or time one file without --sweep"
        );
        anyhow::ensure!(
            args.options.set.is_empty() && args.options.config.is_none(),
            "--sweep sets the options itself; leave out --set and --config"
        );
        let out = args.out.as_deref().expect("clap requires --out with --sweep");
        if args.chart_only {
            return spheres::commands::bench::redraw_sweep_chart(out);
        }
        return spheres::commands::bench::sweep(args.size, args.frames, args.reference_grid, out);
    }
    if let Some(path) = &args.error_table {
        anyhow::ensure!(
            args.options.shader.is_none() && args.options.set.is_empty() && args.options.config.is_none(),
            "--error-table measures the built-in shader with the options it sets itself; leave out --shader, \
             --set and --config"
        );
        return spheres::commands::bench::error_table(args.size, args.frames, args.reference_grid, path);
    }
    if let Some(dir) = &args.budget_chart {
        anyhow::ensure!(
            args.options.shader.is_none() && args.options.set.is_empty() && args.options.config.is_none(),
            "--budget-chart starts every budget from the seed's options with the built-in shader; leave out \
             --shader, --set and --config"
        );
        return spheres::commands::bench::budget_chart(args.frames, args.reference_grid, dir);
    }
    spheres::commands::bench::run(&BenchRequest {
        options: args.options.options()?,
        shader: args.options.shader()?,
        size: args.size,
        frames: args.frames,
        entries: args.entry.clone(),
        glsl_files: args.glsl.clone(),
    })
}

/// Set by Ctrl+C while a clip is recorded.
static STOP: AtomicBool = AtomicBool::new(false);

/// Exit code of a command stopped by Ctrl+C, as shells report SIGINT.
const INTERRUPTED: u8 = 130;

fn run_record(args: &RecordArgs) -> anyhow::Result<()> {
    let request = RecordRequest {
        options: args.options.options()?,
        shader: args.options.shader()?,
        from: args.from,
        span: match args.to {
            Some(to) => Span::Until(to),
            None => Span::OnePeriod,
        },
        fps: args.fps,
        size: args.size,
        mouse: args.mouse,
        out: args.out.clone(),
        crf: args.crf,
    };
    // A second Ctrl+C, or one before the handler is in place, ends the
    // process as usual.
    let _ = ctrlc::set_handler(|| STOP.store(true, Ordering::SeqCst));
    match spheres::commands::record::run(&request, &STOP)? {
        Recorded::Complete(frames) => {
            let target =
                if args.out.as_os_str() == "-" { "stdout".to_string() } else { args.out.display().to_string() };
            eprintln!("wrote {frames} frames to {target} ({} fps, {}×{})", args.fps, args.size.0, args.size.1);
        }
        // The reader of a pipe went away: a pipe's normal end.
        Recorded::ReaderLeft(_) => {}
        Recorded::Stopped(frames) => {
            let left = match ClipTarget::from_out(&args.out) {
                Ok(ClipTarget::PngFolder(_)) => "the frames written so far are complete",
                _ => "the partial clip was removed",
            };
            eprintln!("stopped by Ctrl+C after {frames} frames; {left}");
            std::process::exit(i32::from(INTERRUPTED));
        }
    }
    Ok(())
}

/// Writes `text` to stdout. A reader that stops early (`| head`) closed the
/// pipe on purpose: that ends the output quietly, as it does for other
/// tools; any other failure is reported.
fn print_text(text: &str) -> anyhow::Result<()> {
    use std::io::Write as _;
    let mut stdout = std::io::stdout().lock();
    match stdout.write_all(text.as_bytes()).and_then(|()| stdout.flush()) {
        Err(error) if error.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(anyhow::Error::new(error).context("cannot write to stdout"))
        }
        _ => Ok(()),
    }
}

fn run_serve(args: &ServeArgs) -> anyhow::Result<()> {
    let source = args.site.source()?;
    let from = match source {
        spheres::web::SiteSource::Checkout(_) => format!("{} (re-read on every request)", source.describe()),
        spheres::web::SiteSource::Embedded => source.describe(),
    };
    let server = spheres::web::PageServer::bind(source, args.port)?;
    // The first line is the address, for people and for scripts. A reader
    // that stops reading must not stop the server, so write errors are ignored.
    let mut out = std::io::stdout();
    let _ = writeln!(out, "serving {}", server.url());
    let _ = writeln!(
        out,
        "from {from}; Ctrl+C stops it. Options go in the URL, for example ?DEPTH=5&ANTIALIASING_ENABLED=false"
    );
    server.run();
    Ok(())
}

fn run_export_web(args: &ExportWebArgs) -> anyhow::Result<()> {
    let source = args.site.source()?;
    let files = spheres::web::export(&args.dir, &source)?;
    let mut text = format!("wrote the page from {} into {}:\n", source.describe(), args.dir.display());
    for file in &files {
        text.push_str(&format!("  {:<16} {:>7} bytes\n", file.name, file.bytes.len()));
    }
    let total: usize = files.iter().map(|file| file.bytes.len()).sum();
    text.push_str(&format!(
        "  {:<16} {:>7} bytes\n\
         Any file server hosts it, for example: python3 -m http.server -d {} 8000\n\
         then open http://127.0.0.1:8000/ (WebGPU needs http://127.0.0.1, http://localhost or https).\n",
        "in all",
        total,
        shell_word(&args.dir.display().to_string())
    ));
    print_text(&text)
}

/// `text` as one word of a POSIX shell command: as it is where it is plain,
/// else in single quotes, so that a printed command can be pasted.
fn shell_word(text: &str) -> String {
    let plain = !text.is_empty() && text.chars().all(|c| c.is_ascii_alphanumeric() || "/._-+:,@%".contains(c));
    if plain {
        text.to_string()
    } else {
        format!("'{}'", text.replace('\'', "'\\''"))
    }
}
