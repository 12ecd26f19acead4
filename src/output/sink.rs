//! What every clip format shares: its settings, its errors, the
//! [`FrameSink`] each implements, and writing under a temporary name that
//! is renamed only when the file is complete.

use std::path::{Path, PathBuf};

use super::provenance::{PngError, Provenance};

/// How a clip is encoded, beyond its frames.
#[derive(Debug, Clone, PartialEq)]
pub struct ClipSettings {
    pub size: (u32, u32),
    /// Frames per second of playback.
    pub fps: u32,
    /// Constant rate factor of MP4 and WebM (None: the format's default).
    pub crf: Option<u32>,
    /// What made the clip (the command that makes it again), for the
    /// container's metadata.
    pub comment: String,
}

/// Why a clip could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ClipError {
    #[error(
        "`.{0}` is not a clip format: name a .mp4, .webm or .gif file, a folder for PNG frames, or - for raw frames on stdout"
    )]
    UnknownFormat(String),
    #[error("the folder {0} does not exist: create it first, or name another --out")]
    MissingFolder(String),
    #[error("cannot write {path}: {reason}")]
    Write { path: String, reason: std::io::Error },
    #[error(transparent)]
    Png(#[from] PngError),
    #[error(
        "ffmpeg is not installed, and {0} clips are encoded by it: sudo apt-get install ffmpeg (Debian's package \
         ffmpeg). GIFs and PNG frames need no ffmpeg"
    )]
    NoFfmpeg(&'static str),
    #[error("ffmpeg failed ({status}): {message}")]
    Ffmpeg { status: String, message: String },
    #[error("{format} needs an even width and height (its colours are stored at half resolution): {width}×{height} is not; try {}×{}", width + width % 2, height + height % 2)]
    OddSize { format: &'static str, width: u32, height: u32 },
    #[error("--crf {crf} is out of range for {format}: allowed is 0 (lossless) to {max}")]
    BadCrf { format: &'static str, crf: u32, max: u32 },
    #[error("a GIF plays at most 50 frames per second (its delays are whole hundredths, and browsers slow shorter ones down): use --fps 50 or less")]
    GifTooFast,
    #[error("cannot encode the GIF: {0}")]
    Gif(String),
    /// The reader of stdout went away: not a failure of the clip.
    #[error("the reader closed the pipe")]
    ClosedPipe,
}

/// Frames in, one clip out.
pub trait FrameSink {
    fn write_frame(&mut self, index: u64, image: &image::RgbaImage, provenance: &Provenance) -> Result<(), ClipError>;
    /// Completes the clip under its final name.
    fn finish(self: Box<Self>) -> Result<(), ClipError>;
    /// Stops and removes what was written under a temporary name.
    fn abort(self: Box<Self>);
}

/// The name a file is written under until it is complete: hidden, beside
/// the final one, so that the rename stays on one file system.
pub(crate) fn partial_path(path: &Path) -> Result<PathBuf, ClipError> {
    let folder = match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if !folder.is_dir() {
        return Err(ClipError::MissingFolder(folder.display().to_string()));
    }
    let name = path.file_name().map_or_else(|| "clip".into(), |name| name.to_string_lossy().into_owned());
    Ok(folder.join(format!(".{name}.partial-{}", std::process::id())))
}

/// Moves a finished file to its final name.
pub(crate) fn publish(partial: &Path, path: &Path) -> Result<(), ClipError> {
    std::fs::rename(partial, path).map_err(|reason| ClipError::Write { path: path.display().to_string(), reason })
}
