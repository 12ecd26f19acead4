//! Frames that say how to make them again.
//!
//! Every PNG the program writes carries its provenance as iTXt chunks: the
//! time, mouse, size, every option, the adapter and driver, the program's
//! version, and the `spheres render` command line that reproduces the frame.

use std::io::BufWriter;
use std::path::Path;

use crate::config::Options;
use crate::render::{FrameInputs, WgslSource};

/// Everything needed to render the same frame again.
#[derive(Debug, Clone, PartialEq)]
pub struct Provenance {
    pub time: f64,
    pub mouse: [f32; 4],
    pub size: (u32, u32),
    pub options: Options,
    /// Adapter name, backend and driver, as `Gpu::adapter_description` gives them.
    pub adapter: String,
    /// Jittered frames averaged into this one (1: an ordinary frame).
    pub accumulated_frames: u32,
    /// The WGSL file rendered with, when not the built-in shader.
    pub shader: Option<String>,
}

/// Why a PNG could not be written or read.
#[derive(Debug, thiserror::Error)]
pub enum PngError {
    #[error("cannot create {path}: {reason}")]
    Create { path: String, reason: std::io::Error },
    #[error("cannot open {path}: {reason}")]
    Open { path: String, reason: std::io::Error },
    #[error("cannot write {path}: {reason}")]
    Encode { path: String, reason: png::EncodingError },
    #[error("cannot read {path}: {reason}")]
    Decode { path: String, reason: png::DecodingError },
}

impl Provenance {
    /// An ordinary frame of `inputs` drawn by `shader` on `adapter`.
    pub fn new(inputs: &FrameInputs, options: &Options, adapter: &str, shader: &WgslSource) -> Self {
        Self {
            time: inputs.time,
            mouse: inputs.mouse,
            size: inputs.size,
            options: *options,
            adapter: adapter.to_string(),
            accumulated_frames: 1,
            shader: (!shader.is_embedded()).then(|| shader.path().to_string()),
        }
    }

    /// The same, averaged over `frames` jittered frames.
    pub fn accumulated(self, frames: u32) -> Self {
        Self { accumulated_frames: frames, ..self }
    }

    /// The `spheres render` arguments that draw this frame again.
    pub fn command(&self) -> String {
        let [x, y, z, w] = self.mouse;
        let mouse = if z == 0.0 && w == 0.0 { format!("{x},{y}") } else { format!("{x},{y},{z},{w}") };
        // `--mouse=` keeps a negative x from reading as an option.
        let mut command =
            format!("spheres render --time={} --mouse={mouse} --size {}x{}", self.time, self.size.0, self.size.1);
        if let Some(shader) = &self.shader {
            command.push_str(&format!(" --shader {shader}"));
        }
        if self.accumulated_frames > 1 {
            command.push_str(&format!(" --accumulate {}", self.accumulated_frames));
        }
        for (key, value) in self.options.key_values() {
            command.push_str(&format!(" --set {key}={value}"));
        }
        command
    }

    /// Keyword and text of each chunk, in the order they are written.
    pub fn text_chunks(&self) -> Vec<(String, String)> {
        let [x, y, z, w] = self.mouse;
        let mut chunks = vec![
            ("Software".to_string(), format!("spheres {}", env!("CARGO_PKG_VERSION"))),
            ("spheres.time".to_string(), self.time.to_string()),
            ("spheres.mouse".to_string(), format!("{x},{y},{z},{w}")),
            ("spheres.size".to_string(), format!("{}x{}", self.size.0, self.size.1)),
            ("spheres.adapter".to_string(), self.adapter.clone()),
            ("spheres.accumulated_frames".to_string(), self.accumulated_frames.to_string()),
            ("spheres.shader".to_string(), self.shader.clone().unwrap_or_else(|| "built-in".to_string())),
        ];
        for (key, value) in self.options.key_values() {
            chunks.push((format!("spheres.{key}"), value));
        }
        chunks.push(("spheres.command".to_string(), self.command()));
        chunks
    }
}

/// Writes `image` as an RGBA PNG with the provenance chunks.
pub fn write_png(path: &Path, image: &image::RgbaImage, provenance: &Provenance) -> Result<(), PngError> {
    let shown = || path.display().to_string();
    let encode = |reason| PngError::Encode { path: shown(), reason };
    let file = std::fs::File::create(path).map_err(|reason| PngError::Create { path: shown(), reason })?;
    let mut encoder = png::Encoder::new(BufWriter::new(file), image.width(), image.height());
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    for (keyword, text) in provenance.text_chunks() {
        encoder.add_itxt_chunk(keyword, text).map_err(encode)?;
    }
    let mut writer = encoder.write_header().map_err(encode)?;
    writer.write_image_data(image.as_raw()).map_err(encode)?;
    writer.finish().map_err(encode)?;
    Ok(())
}

/// The iTXt chunks of a PNG file, keyword and text.
pub fn read_png_text(path: &Path) -> Result<Vec<(String, String)>, PngError> {
    let shown = || path.display().to_string();
    let file = std::fs::File::open(path).map_err(|reason| PngError::Open { path: shown(), reason })?;
    let decoder = png::Decoder::new(std::io::BufReader::new(file));
    let reader = decoder.read_info().map_err(|reason| PngError::Decode { path: shown(), reason })?;
    let mut chunks = Vec::new();
    for chunk in &reader.info().utf8_text {
        let text = chunk.get_text().map_err(|reason| PngError::Decode { path: shown(), reason })?;
        chunks.push((chunk.keyword.clone(), text));
    }
    Ok(chunks)
}
