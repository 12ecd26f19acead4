//! `spheres record`: a deterministic clip, frame i at from + i · step
//! exactly (no accumulated step error), none dropped, into the target
//! `--out` names (a PNG folder, MP4, WebM, GIF, or raw frames on stdout).
//! With `--loop` the clip is one period of the animation, in a whole number
//! of frames, so that it loops without a seam or a repeated frame.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};

use super::progress_bar;
use crate::config::Options;
use crate::gpu::Gpu;
use crate::output::{open_sink, ClipError, ClipSettings, ClipTarget, Provenance};
use crate::render::{resolve_pass, FrameInputs, OffscreenRenderer, WgslSource, ANIMATION_PERIOD, FRAME_FORMAT};

/// The most frames one command writes.
const MAX_FRAMES: f64 = 10_000_000.0;

/// Which stretch of time the clip covers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Span {
    /// From `from` up to `to` (not included), at `fps`.
    Until(f64),
    /// One period of the animation from `from`: round(2π · fps) frames.
    OnePeriod,
}

/// A clip to record.
pub struct RecordRequest {
    pub options: Options,
    pub shader: WgslSource,
    /// Time of the first frame.
    pub from: f64,
    pub span: Span,
    pub fps: u32,
    pub size: (u32, u32),
    pub mouse: [f32; 4],
    pub out: PathBuf,
    /// MP4 and WebM quality (None: the format's default).
    pub crf: Option<u32>,
}

impl RecordRequest {
    /// The number of frames and the time between them.
    pub fn frames(&self) -> anyhow::Result<(u64, f64)> {
        let fps = f64::from(self.fps);
        match self.span {
            Span::OnePeriod => {
                let count = (ANIMATION_PERIOD * fps).round().max(1.0);
                Ok((count as u64, ANIMATION_PERIOD / count))
            }
            Span::Until(to) => {
                anyhow::ensure!(to > self.from, "--to ({to}) must be later than --from ({})", self.from);
                let estimate = ((to - self.from) * fps).ceil();
                anyhow::ensure!(estimate <= MAX_FRAMES, "{estimate} frames is more than this command will write");
                // Every index whose time lies before --to.
                let mut count = (estimate as u64).saturating_sub(1);
                while self.from + count as f64 / fps < to {
                    count += 1;
                }
                Ok((count, 1.0 / fps))
            }
        }
    }

    /// The time of frame `index`: from + index · step, computed afresh each
    /// time, so that no error accumulates.
    pub fn frame_time(&self, index: u64, step: f64) -> f64 {
        match self.span {
            Span::OnePeriod => self.from + index as f64 * step,
            Span::Until(_) => self.from + index as f64 / f64::from(self.fps),
        }
    }

    /// The `spheres record` command that makes this clip again, for the
    /// clip's metadata.
    pub fn command(&self) -> String {
        let [x, y, z, w] = self.mouse;
        let mouse = if z == 0.0 && w == 0.0 { format!("{x},{y}") } else { format!("{x},{y},{z},{w}") };
        let span = match self.span {
            Span::Until(to) => format!("--to={to}"),
            Span::OnePeriod => "--loop".to_string(),
        };
        let mut command = format!(
            "spheres record --from={} {span} --fps {} --size {}x{} --mouse={mouse}",
            self.from, self.fps, self.size.0, self.size.1
        );
        if !self.shader.is_embedded() {
            command.push_str(&format!(" --shader {}", self.shader.path()));
        }
        if let Some(crf) = self.crf {
            command.push_str(&format!(" --crf {crf}"));
        }
        for (key, value) in self.options.key_values() {
            command.push_str(&format!(" --set {key}={value}"));
        }
        command.push_str(&format!(" --out {}", self.out.display()));
        command
    }
}

/// Set by Ctrl+C while a clip is recorded.
static STOP: AtomicBool = AtomicBool::new(false);

/// Exit code of a command stopped by Ctrl+C, as shells report SIGINT.
const INTERRUPTED: u8 = 130;

/// Records the clip with Ctrl+C stopping it (a second one, or one before
/// the handler is in place, ends the process as usual), and says on stderr
/// how it ended; the exit code is 130 after Ctrl+C, as shells report it.
pub fn run_until_stopped(request: &RecordRequest) -> anyhow::Result<std::process::ExitCode> {
    let _ = ctrlc::set_handler(|| STOP.store(true, Ordering::SeqCst));
    match run(request, &STOP)? {
        Recorded::Complete(frames) => {
            let target =
                if request.out.as_os_str() == "-" { "stdout".to_string() } else { request.out.display().to_string() };
            let (width, height) = request.size;
            eprintln!("wrote {frames} frames to {target} ({} fps, {width}×{height})", request.fps);
        }
        // The reader of a pipe went away: a pipe's normal end.
        Recorded::ReaderLeft(_) => {}
        Recorded::Stopped(frames) => {
            let left = match ClipTarget::from_out(&request.out) {
                Ok(ClipTarget::PngFolder(_)) => "the frames written so far are complete",
                _ => "the partial clip was removed",
            };
            eprintln!("stopped by Ctrl+C after {frames} frames; {left}");
            return Ok(std::process::ExitCode::from(INTERRUPTED));
        }
    }
    Ok(std::process::ExitCode::SUCCESS)
}

/// How a recording ended, when it did not fail.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Recorded {
    /// Every frame written.
    Complete(u64),
    /// The reader of stdout went away after this many frames: a pipe's
    /// normal end, not a failure.
    ReaderLeft(u64),
    /// `stop` was set (Ctrl+C) after this many frames; the partial clip was
    /// removed.
    Stopped(u64),
}

/// Renders and writes every frame, with a progress bar on stderr, until
/// done or `stop` is set.
pub fn run(request: &RecordRequest, stop: &AtomicBool) -> anyhow::Result<Recorded> {
    let (count, step) = request.frames()?;
    super::note_budget_not_applied(&request.options, "record");
    let target = ClipTarget::from_out(&request.out)?;
    let settings = ClipSettings { size: request.size, fps: request.fps, crf: request.crf, comment: request.command() };
    let gpu = Gpu::new()?;
    let (drawn, choice) = resolve_pass(&gpu, &request.options, &request.shader);
    super::note_pass_fallback(&choice);
    let options = *drawn.options();
    let mut renderer = OffscreenRenderer::with_shader(&gpu, &options, request.size, FRAME_FORMAT, &request.shader)?;
    let adapter = gpu.adapter_description();
    let mut sink = open_sink(&target, &settings)?;
    let bar = progress_bar(count, "frame {pos}/{len}");
    for index in 0..count {
        if stop.load(Ordering::SeqCst) {
            bar.finish_and_clear();
            sink.abort();
            return Ok(Recorded::Stopped(index));
        }
        let inputs = FrameInputs::new(request.frame_time(index, step), request.size, request.mouse);
        let written = renderer.render(&gpu, inputs.time, inputs.mouse).map_err(anyhow::Error::from).and_then(|image| {
            let provenance = Provenance::new(&inputs, &request.options, &adapter, &request.shader);
            Ok(sink.write_frame(index, &image, &provenance)?)
        });
        match written {
            Ok(()) => bar.inc(1),
            Err(error) => {
                bar.finish_and_clear();
                if matches!(error.downcast_ref::<ClipError>(), Some(ClipError::ClosedPipe)) {
                    sink.abort();
                    return Ok(Recorded::ReaderLeft(index));
                }
                sink.abort();
                return Err(error);
            }
        }
    }
    bar.finish_and_clear();
    sink.finish()?;
    Ok(Recorded::Complete(count))
}
