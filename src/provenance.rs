//! PNGs that say how to make them again.
//!
//! Every PNG the program writes carries its provenance as iTXt chunks: the
//! time, mouse, size, every option, the adapter and driver, the program's
//! version, and the `spheres render` command line that reproduces the frame.

use std::io::BufWriter;
use std::path::Path;

use crate::config::Options;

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

impl Provenance {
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
pub fn write_png(path: &Path, image: &image::RgbaImage, provenance: &Provenance) -> anyhow::Result<()> {
    use anyhow::Context as _;
    let file = std::fs::File::create(path).with_context(|| format!("cannot create {}", path.display()))?;
    let mut encoder = png::Encoder::new(BufWriter::new(file), image.width(), image.height());
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    for (keyword, text) in provenance.text_chunks() {
        encoder.add_itxt_chunk(keyword, text).context("cannot add a PNG text chunk")?;
    }
    let mut writer = encoder.write_header().with_context(|| format!("cannot write {}", path.display()))?;
    writer.write_image_data(image.as_raw()).with_context(|| format!("cannot write {}", path.display()))?;
    writer.finish().with_context(|| format!("cannot finish {}", path.display()))?;
    Ok(())
}

/// The iTXt chunks of a PNG file, keyword and text.
pub fn read_png_text(path: &Path) -> anyhow::Result<Vec<(String, String)>> {
    use anyhow::Context as _;
    let file = std::fs::File::open(path).with_context(|| format!("cannot open {}", path.display()))?;
    let decoder = png::Decoder::new(std::io::BufReader::new(file));
    let reader = decoder.read_info().with_context(|| format!("cannot read {}", path.display()))?;
    let mut chunks = Vec::new();
    for chunk in &reader.info().utf8_text {
        chunks.push((chunk.keyword.clone(), chunk.get_text().context("bad iTXt chunk")?));
    }
    Ok(chunks)
}
