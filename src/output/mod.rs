//! Where frames go: PNGs that carry their provenance.
//!
//! May import `config` and `render`.

pub mod provenance;

pub use provenance::{read_png_text, write_png, PngError, Provenance};
