//! `spheres render`: one frame offscreen into a PNG with its provenance,
//! optionally the average of jittered frames of the same instant.

use std::path::PathBuf;

use anyhow::Context as _;

use super::progress_bar;
use crate::config::Options;
use crate::gpu::Gpu;
use crate::output::{write_png, Provenance};
use crate::render::{accumulate, resolve_pass, FrameInputs, OffscreenRenderer, WgslSource, FRAME_FORMAT};

/// One frame to render.
pub struct RenderRequest {
    pub options: Options,
    pub shader: WgslSource,
    pub inputs: FrameInputs,
    /// Jittered frames to average; 1 is the ordinary frame.
    pub accumulate: u32,
    pub out: PathBuf,
}

/// Renders the frame, writes the PNG and says so on stderr.
pub fn run(request: &RenderRequest) -> anyhow::Result<()> {
    super::note_budget_not_applied(&request.options, "render");
    let gpu = Gpu::new()?;
    let RenderRequest { shader, inputs, .. } = request;
    let (drawn, choice) = resolve_pass(&gpu, &request.options, shader);
    super::note_pass_fallback(&choice);
    let options = drawn.options();
    let image = if request.accumulate > 1 {
        let bar = progress_bar(u64::from(request.accumulate), "accumulating {pos}/{len} frames");
        let image =
            accumulate(&gpu, options, shader, inputs.size, inputs.time, inputs.mouse, request.accumulate, |done| {
                bar.set_position(u64::from(done))
            })?;
        bar.finish_and_clear();
        image
    } else {
        OffscreenRenderer::with_shader(&gpu, options, inputs.size, FRAME_FORMAT, shader)?.render(
            &gpu,
            inputs.time,
            inputs.mouse,
        )?
    };
    let adapter = gpu.adapter_description();
    let provenance = Provenance::new(inputs, options, &adapter, shader).accumulated(request.accumulate);
    write_png(&request.out, &image, &provenance)
        .with_context(|| format!("cannot write the frame to {}", request.out.display()))?;
    eprintln!("wrote {} ({}×{}, time {}, {adapter})", request.out.display(), inputs.size.0, inputs.size.1, inputs.time,);
    Ok(())
}
