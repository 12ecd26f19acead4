//! `--out -`: raw RGBA frames on stdout, top row first, one after another,
//! for pipes into ffmpeg or anything else that reads `rawvideo`.

use image::RgbaImage;
use std::io::Write as _;

use super::provenance::Provenance;
use super::sink::{ClipError, FrameSink};

pub struct RawFrames {
    stdout: std::io::Stdout,
}

impl RawFrames {
    pub fn new() -> Self {
        Self { stdout: std::io::stdout() }
    }
}

/// A write error on the pipe: a closed reader is no failure of ours.
fn pipe_error(error: std::io::Error) -> ClipError {
    match error.kind() {
        std::io::ErrorKind::BrokenPipe => ClipError::ClosedPipe,
        _ => ClipError::Write { path: "stdout".into(), reason: error },
    }
}

impl FrameSink for RawFrames {
    fn write_frame(&mut self, _index: u64, image: &RgbaImage, _provenance: &Provenance) -> Result<(), ClipError> {
        let mut out = self.stdout.lock();
        out.write_all(image.as_raw()).map_err(pipe_error)?;
        out.flush().map_err(pipe_error)
    }

    fn finish(self: Box<Self>) -> Result<(), ClipError> {
        self.stdout.lock().flush().map_err(pipe_error)
    }

    fn abort(self: Box<Self>) {}
}
