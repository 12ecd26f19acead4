//! GIF clips, encoded here (the `gif` crate): each frame gets its own
//! 256-colour palette chosen by NeuQuant from its pixels, the delay is the
//! frame time in hundredths of a second, and the clip repeats forever.

use image::RgbaImage;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use super::provenance::Provenance;
use super::sink::{partial_path, publish, ClipError, ClipSettings, FrameSink};

/// NeuQuant's sampling: 1 looks at every pixel, 30 at a thirtieth; the
/// least error of the choices (docs/speed.md, "Figures behind the code").
const QUANTIZER_SPEED: i32 = 1;

/// How far a GIF frame may lie from the frame it was made of: the mean
/// difference over all channels, in 8-bit levels. NeuQuant spends its 256
/// colours where most pixels are, so a rare colour (a small highlight) can
/// land tens of levels off while the mean stays small; the bound is on the
/// mean, and `tests/suite/clips.rs` asserts it with a PSNR of 32 dB.
pub const PALETTE_MEAN_ERROR_BOUND: f64 = 3.0;

/// The GIF comment extension's label.
const COMMENT_LABEL: u8 = 0xFE;

pub struct GifClip {
    path: PathBuf,
    partial: PathBuf,
    encoder: gif::Encoder<BufWriter<File>>,
    /// Hundredths of a second a frame shows.
    delay: u16,
}

impl GifClip {
    pub fn start(path: &Path, settings: &ClipSettings) -> Result<Self, ClipError> {
        if settings.fps > 50 {
            return Err(ClipError::GifTooFast);
        }
        let (width, height) = settings.size;
        let too_large = || ClipError::Gif(format!("{width}×{height} is larger than a GIF's 65535×65535"));
        let (width, height) =
            (u16::try_from(width).map_err(|_| too_large())?, u16::try_from(height).map_err(|_| too_large())?);
        let partial = partial_path(path)?;
        let file = File::create(&partial)
            .map_err(|reason| ClipError::Write { path: partial.display().to_string(), reason })?;
        let gif_error = |error: gif::EncodingError| ClipError::Gif(error.to_string());
        let mut encoder = gif::Encoder::new(BufWriter::new(file), width, height, &[]).map_err(gif_error)?;
        encoder.set_repeat(gif::Repeat::Infinite).map_err(gif_error)?;
        // The comment goes in sub-blocks of at most 255 bytes.
        let comment: Vec<&[u8]> = settings.comment.as_bytes().chunks(255).collect();
        encoder
            .write_raw_extension(gif::AnyExtension(COMMENT_LABEL), &comment)
            .map_err(|error| ClipError::Gif(error.to_string()))?;
        let delay = (100.0 / f64::from(settings.fps)).round() as u16;
        Ok(Self { path: path.to_path_buf(), partial, encoder, delay })
    }
}

impl FrameSink for GifClip {
    fn write_frame(&mut self, _index: u64, image: &RgbaImage, _provenance: &Provenance) -> Result<(), ClipError> {
        let mut pixels = image.as_raw().clone();
        let mut frame =
            gif::Frame::from_rgba_speed(image.width() as u16, image.height() as u16, &mut pixels, QUANTIZER_SPEED);
        frame.delay = self.delay;
        self.encoder.write_frame(&frame).map_err(|error| ClipError::Gif(error.to_string()))
    }

    fn finish(self: Box<Self>) -> Result<(), ClipError> {
        let GifClip { path, partial, encoder, .. } = *self;
        let written = encoder
            .into_inner()
            .map_err(|error| ClipError::Gif(error.to_string()))
            .and_then(|writer| writer.into_inner().map_err(|error| ClipError::Gif(error.to_string())));
        if let Err(error) = written {
            let _ = std::fs::remove_file(&partial);
            return Err(error);
        }
        publish(&partial, &path)
    }

    fn abort(self: Box<Self>) {
        let partial = self.partial.clone();
        drop(self);
        let _ = std::fs::remove_file(partial);
    }
}
