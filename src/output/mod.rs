//! Where frames go: PNGs that carry their provenance, and the clips of
//! `spheres record` (a PNG folder, MP4 or WebM through ffmpeg, GIF, raw
//! frames on stdout).
//!
//! May import `config` and `render`.

pub mod clip;
mod gif_clip;
pub mod provenance;
mod raw;
mod sink;
mod video;

pub use clip::{open_sink, ClipTarget};
pub use gif_clip::PALETTE_MEAN_ERROR_BOUND;
pub use provenance::{read_png_text, write_png, PngError, Provenance};
pub use sink::{ClipError, ClipSettings, FrameSink};
pub use video::VideoFormat;
