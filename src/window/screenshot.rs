//! S: the frame on screen rendered again offscreen, written as a PNG with
//! its provenance into the working directory.

use crate::config::Options;
use crate::gpu::Gpu;
use crate::output::{write_png, Provenance};
use crate::render::{FrameInputs, OffscreenRenderer, WgslSource, FRAME_FORMAT};

/// Writes the frame of `inputs` under `options` drawn by `shader`; the
/// message for the title says where, or why not.
pub fn save_screenshot(gpu: &Gpu, options: &Options, inputs: &FrameInputs, shader: &WgslSource) -> String {
    let millis =
        std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |since| since.as_millis());
    let path = std::path::PathBuf::from(format!("spheres-{millis}.png"));
    let result = OffscreenRenderer::with_shader(gpu, options, inputs.size, FRAME_FORMAT, shader)
        .and_then(|mut renderer| renderer.render(gpu, inputs.time, inputs.mouse))
        .map_err(anyhow::Error::from)
        .and_then(|image| {
            let provenance = Provenance::new(inputs, options, &gpu.adapter_description(), shader);
            Ok(write_png(&path, &image, &provenance)?)
        });
    match result {
        Ok(()) => format!("saved {}", path.display()),
        Err(error) => format!("screenshot failed: {error:#}"),
    }
}
