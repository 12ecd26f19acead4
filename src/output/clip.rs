//! Where `spheres record` sends its frames, chosen by `--out`: a folder of
//! PNGs, an MP4 or WebM through ffmpeg, a GIF, or raw RGBA on stdout.
//!
//! Every file is written under a temporary name beside its final one and
//! renamed only when complete, so a failure or Ctrl+C leaves nothing
//! half-written under the name asked for.

use std::path::{Path, PathBuf};

use super::gif_clip::GifClip;
use super::provenance::{write_png, PngError, Provenance};
use super::raw::RawFrames;
use super::video::{VideoClip, VideoFormat};

/// What `--out` names.
#[derive(Debug, Clone, PartialEq)]
pub enum ClipTarget {
    /// A folder of `frame-000000.png`, … (created when missing).
    PngFolder(PathBuf),
    Video(PathBuf, VideoFormat),
    Gif(PathBuf),
    /// `-`: raw RGBA frames on stdout, for pipes.
    Stdout,
}

impl ClipTarget {
    /// The target `--out` names: `-`, a `.mp4`, `.webm` or `.gif` file, or
    /// else a folder for PNGs. Another file extension is refused.
    pub fn from_out(out: &Path) -> Result<Self, ClipError> {
        if out.as_os_str() == "-" {
            return Ok(ClipTarget::Stdout);
        }
        let extension = out.extension().and_then(|extension| extension.to_str()).map(str::to_ascii_lowercase);
        match extension.as_deref() {
            Some("mp4") => Ok(ClipTarget::Video(out.to_path_buf(), VideoFormat::Mp4)),
            Some("webm") => Ok(ClipTarget::Video(out.to_path_buf(), VideoFormat::WebM)),
            Some("gif") => Ok(ClipTarget::Gif(out.to_path_buf())),
            Some(other) if !out.is_dir() => Err(ClipError::UnknownFormat(other.to_string())),
            _ => Ok(ClipTarget::PngFolder(out.to_path_buf())),
        }
    }
}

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

/// The sink for `target`; checks what can be checked before the first frame.
pub fn open_sink(target: &ClipTarget, settings: &ClipSettings) -> Result<Box<dyn FrameSink>, ClipError> {
    Ok(match target {
        ClipTarget::PngFolder(folder) => {
            std::fs::create_dir_all(folder)
                .map_err(|reason| ClipError::Write { path: folder.display().to_string(), reason })?;
            Box::new(PngFolder { folder: folder.clone() })
        }
        ClipTarget::Video(path, format) => Box::new(VideoClip::start(path, *format, settings)?),
        ClipTarget::Gif(path) => Box::new(GifClip::start(path, settings)?),
        ClipTarget::Stdout => Box::new(RawFrames::new()),
    })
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

/// PNG frames in a folder, each written whole under a temporary name first.
struct PngFolder {
    folder: PathBuf,
}

impl FrameSink for PngFolder {
    fn write_frame(&mut self, index: u64, image: &image::RgbaImage, provenance: &Provenance) -> Result<(), ClipError> {
        let path = self.folder.join(format!("frame-{index:06}.png"));
        let partial = partial_path(&path)?;
        if let Err(error) = write_png(&partial, image, provenance) {
            let _ = std::fs::remove_file(&partial);
            return Err(error.into());
        }
        publish(&partial, &path)
    }

    fn finish(self: Box<Self>) -> Result<(), ClipError> {
        Ok(())
    }

    /// The frames written so far are whole; they stay.
    fn abort(self: Box<Self>) {}
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_extension_chooses_the_target() {
        assert_eq!(ClipTarget::from_out(Path::new("-")).unwrap(), ClipTarget::Stdout);
        assert_eq!(
            ClipTarget::from_out(Path::new("a/clip.MP4")).unwrap(),
            ClipTarget::Video(PathBuf::from("a/clip.MP4"), VideoFormat::Mp4)
        );
        assert!(matches!(
            ClipTarget::from_out(Path::new("clip.webm")).unwrap(),
            ClipTarget::Video(_, VideoFormat::WebM)
        ));
        assert_eq!(ClipTarget::from_out(Path::new("clip.gif")).unwrap(), ClipTarget::Gif(PathBuf::from("clip.gif")));
        assert_eq!(ClipTarget::from_out(Path::new("frames")).unwrap(), ClipTarget::PngFolder(PathBuf::from("frames")));
        let refused = ClipTarget::from_out(Path::new("clip.avi")).unwrap_err().to_string();
        assert!(refused.contains(".avi") && refused.contains(".mp4"), "{refused}");
    }

    #[test]
    fn a_partial_file_lies_beside_the_final_one_and_needs_its_folder() {
        let partial = partial_path(Path::new("clip.gif")).unwrap();
        assert_eq!(partial.parent(), Some(Path::new(".")));
        assert!(partial.file_name().unwrap().to_string_lossy().starts_with(".clip.gif.partial-"));
        let missing = partial_path(Path::new("/no/such/folder/clip.gif")).unwrap_err().to_string();
        assert!(missing.contains("/no/such/folder") && missing.contains("does not exist"), "{missing}");
    }
}
