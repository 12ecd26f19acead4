//! Where `spheres record` sends its frames, chosen by `--out`: a folder of
//! PNGs, an MP4 or WebM through ffmpeg, a GIF, or raw RGBA on stdout.
//!
//! Every file is written under a temporary name beside its final one and
//! renamed only when complete, so a failure or Ctrl+C leaves nothing
//! half-written under the name asked for.

use std::path::{Path, PathBuf};

use super::gif_clip::GifClip;
use super::provenance::{write_png, Provenance};
use super::raw::RawFrames;
use super::sink::{partial_path, publish, ClipError, ClipSettings, FrameSink};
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
