//! The `spheres` command line: parses the arguments and hands them to the
//! library's [`spheres::commands`], which does the work and says what
//! went wrong.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};

use spheres::commands::bench::{BenchArguments, BenchMode};
use spheres::commands::options::OptionSources;
use spheres::commands::record::{RecordRequest, Span};
use spheres::commands::render::RenderRequest;
use spheres::commands::{self, print_text};
use spheres::config;
use spheres::measure::bench::Entry;
use spheres::render::FrameInputs;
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
    fn sources(&self) -> OptionSources {
        OptionSources { config: self.config.clone(), set: self.set.clone(), shader: self.shader.clone() }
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
    #[arg(long, default_value = config::default_size_text(), value_name = "WxH", value_parser = config::parse_size)]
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
    #[arg(long, default_value = config::default_size_text(), value_name = "WxH", value_parser = config::parse_size)]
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
    /// adaptive antialiasing's three passes, the same functions from compute (PASS = "compute"), or the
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

/// What is logged unless RUST_LOG says otherwise: warnings, without
/// wgpu_hal's (with no Vulkan driver its loader messages would bury the one
/// line that says what to install) and without the Wayland decorations'
/// note that no desktop settings portal answered (it then draws its light
/// theme, as it should on a desktop without one).
const LOG_FILTER: &str = "warn,wgpu_hal=off,sctk_adwaita::config=off";

fn main() -> ExitCode {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or(LOG_FILTER)).init();
    let cli = Cli::parse();
    let result = match cli.command {
        None => commands::window::run(&cli.window.options.sources(), cli.window.size),
        Some(Command::Window(args)) => commands::window::run(&args.options.sources(), args.size),
        Some(Command::Render(args)) => render_request(&args).and_then(|request| commands::render::run(&request)),
        Some(Command::Bench(args)) => commands::bench::dispatch(&bench_arguments(args)),
        Some(Command::Record(args)) => {
            return match record_request(&args).and_then(|request| commands::record::run_until_stopped(&request)) {
                Ok(code) => code,
                Err(error) => failed(&error),
            }
        }
        Some(Command::Serve(args)) => args.site.source().and_then(|source| commands::web::serve(source, args.port)),
        Some(Command::ExportWeb(args)) => {
            args.site.source().and_then(|source| commands::web::export(&args.dir, &source))
        }
        Some(Command::ExampleConfig(args)) => {
            print_text(&if args.markdown { config::markdown_table() } else { config::example_config() })
        }
        Some(Command::Shader) => print_text(&spheres::render::WgslSource::embedded().listing()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => failed(&error),
    }
}

/// The one line a failure ends with, and exit code 1.
fn failed(error: &anyhow::Error) -> ExitCode {
    eprintln!("error: {error:#}");
    ExitCode::FAILURE
}

fn render_request(args: &RenderArgs) -> anyhow::Result<RenderRequest> {
    let sources = args.options.sources();
    Ok(RenderRequest {
        options: sources.options()?,
        shader: sources.shader()?,
        inputs: FrameInputs::new(args.time, args.size, args.mouse),
        accumulate: args.accumulate,
        out: args.out.clone(),
    })
}

fn bench_arguments(args: BenchArgs) -> BenchArguments {
    let mode = match (&args.error_table, &args.budget_chart) {
        _ if args.sweep => {
            let out = args.out.clone().expect("clap requires --out with --sweep");
            BenchMode::Sweep { out, chart_only: args.chart_only }
        }
        (Some(path), _) => BenchMode::ErrorTable(path.clone()),
        (None, Some(dir)) => BenchMode::BudgetChart(dir.clone()),
        (None, None) => BenchMode::Time,
    };
    BenchArguments {
        mode,
        sources: args.options.sources(),
        size: args.size,
        frames: args.frames,
        entries: args.entry,
        glsl_files: args.glsl,
        reference_grid: args.reference_grid,
    }
}

fn record_request(args: &RecordArgs) -> anyhow::Result<RecordRequest> {
    let sources = args.options.sources();
    Ok(RecordRequest {
        options: sources.options()?,
        shader: sources.shader()?,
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
    })
}
