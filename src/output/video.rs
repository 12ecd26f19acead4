//! MP4 (H.264) and WebM (VP9) clips: an `ffmpeg` process fed raw RGBA frames
//! on its stdin, writing a temporary file that is renamed when ffmpeg has
//! finished it.

use image::RgbaImage;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};

use super::provenance::Provenance;
use super::sink::{partial_path, publish, ClipError, ClipSettings, FrameSink};

/// The containers ffmpeg writes for `spheres record`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VideoFormat {
    /// H.264 in MP4, 4:2:0: plays everywhere.
    Mp4,
    /// VP9 in WebM, 4:2:0: what browsers and Shadertoy use.
    WebM,
}

impl VideoFormat {
    pub fn name(self) -> &'static str {
        match self {
            VideoFormat::Mp4 => "MP4",
            VideoFormat::WebM => "WebM",
        }
    }

    /// The constant rate factor when `--crf` is not given: visually
    /// lossless for these flat colours, at a few hundred kB a second at
    /// 1000×563.
    fn default_crf(self) -> u32 {
        match self {
            VideoFormat::Mp4 => 18,
            VideoFormat::WebM => 30,
        }
    }

    fn max_crf(self) -> u32 {
        match self {
            VideoFormat::Mp4 => 51,
            VideoFormat::WebM => 63,
        }
    }

    /// ffmpeg's output arguments: codec, quality, and the container.
    fn encoder_arguments(self, crf: u32) -> Vec<String> {
        let crf = crf.to_string();
        let arguments: Vec<&str> = match self {
            VideoFormat::Mp4 => {
                vec![
                    "-c:v",
                    "libx264",
                    "-preset",
                    "medium",
                    "-crf",
                    &crf,
                    "-pix_fmt",
                    "yuv420p",
                    "-movflags",
                    "+faststart",
                    "-f",
                    "mp4",
                ]
            }
            VideoFormat::WebM => {
                vec![
                    "-c:v",
                    "libvpx-vp9",
                    "-crf",
                    &crf,
                    "-b:v",
                    "0",
                    "-row-mt",
                    "1",
                    "-pix_fmt",
                    "yuv420p",
                    "-f",
                    "webm",
                ]
            }
        };
        arguments.into_iter().map(String::from).collect()
    }
}

pub struct VideoClip {
    path: PathBuf,
    partial: PathBuf,
    child: Child,
    stdin: Option<ChildStdin>,
}

impl VideoClip {
    /// Starts ffmpeg on a temporary file beside `path`.
    pub fn start(path: &Path, format: VideoFormat, settings: &ClipSettings) -> Result<Self, ClipError> {
        let (width, height) = settings.size;
        if width % 2 == 1 || height % 2 == 1 {
            return Err(ClipError::OddSize { format: format.name(), width, height });
        }
        let crf = settings.crf.unwrap_or(format.default_crf());
        if crf > format.max_crf() {
            return Err(ClipError::BadCrf { format: format.name(), crf, max: format.max_crf() });
        }
        let partial = partial_path(path)?;
        let mut command = Command::new("ffmpeg");
        command
            .args(["-hide_banner", "-loglevel", "error", "-nostdin", "-y"])
            .args(["-f", "rawvideo", "-pix_fmt", "rgba", "-s", &format!("{width}x{height}")])
            .args(["-framerate", &settings.fps.to_string(), "-i", "pipe:0"])
            .args(["-metadata", "title=Bouncing spheres", "-metadata", &format!("comment={}", settings.comment)])
            .args(format.encoder_arguments(crf))
            .arg(&partial)
            .stdin(Stdio::piped())
            .stdout(Stdio::null())
            .stderr(Stdio::piped());
        let mut child = command.spawn().map_err(|error| match error.kind() {
            std::io::ErrorKind::NotFound => ClipError::NoFfmpeg(format.name()),
            _ => ClipError::Ffmpeg { status: "not started".into(), message: error.to_string() },
        })?;
        let stdin = child.stdin.take();
        Ok(Self { path: path.to_path_buf(), partial, child, stdin })
    }

    /// Closes ffmpeg's input and waits for it; what it printed becomes the
    /// error when it failed.
    fn wait(&mut self) -> Result<(), ClipError> {
        self.stdin.take();
        let lost = |error: std::io::Error| ClipError::Ffmpeg { status: "lost".into(), message: error.to_string() };
        let mut stderr = String::new();
        if let Some(mut pipe) = self.child.stderr.take() {
            std::io::Read::read_to_string(&mut pipe, &mut stderr).map_err(lost)?;
        }
        let status = self.child.wait().map_err(lost)?;
        if status.success() {
            return Ok(());
        }
        let message = stderr.trim().lines().last().unwrap_or("no message").to_string();
        Err(ClipError::Ffmpeg { status: status.to_string(), message })
    }
}

impl FrameSink for VideoClip {
    fn write_frame(&mut self, _index: u64, image: &RgbaImage, _provenance: &Provenance) -> Result<(), ClipError> {
        let stdin = self.stdin.as_mut().expect("ffmpeg's stdin stays open until the clip ends");
        if stdin.write_all(image.as_raw()).is_err() {
            // ffmpeg stopped reading: what it said is the error.
            return Err(self.wait().err().unwrap_or(ClipError::Ffmpeg {
                status: "stopped reading".into(),
                message: "ffmpeg closed its input".into(),
            }));
        }
        Ok(())
    }

    fn finish(mut self: Box<Self>) -> Result<(), ClipError> {
        if let Err(error) = self.wait() {
            let _ = std::fs::remove_file(&self.partial);
            return Err(error);
        }
        publish(&self.partial, &self.path)
    }

    fn abort(mut self: Box<Self>) {
        self.stdin.take();
        let _ = self.child.kill();
        let _ = self.child.wait();
        let _ = std::fs::remove_file(&self.partial);
    }
}
