//! `spheres record`: a deterministic PNG sequence, frame i at
//! from + i / fps exactly (no accumulated step error), none dropped.

use std::path::PathBuf;

use anyhow::Context as _;

use super::progress_bar;
use crate::config::Options;
use crate::gpu::Gpu;
use crate::output::{write_png, Provenance};
use crate::render::{FrameInputs, OffscreenRenderer, WgslSource, OFFSCREEN_FORMAT};

/// The most frames one command writes.
const MAX_FRAMES: f64 = 10_000_000.0;

/// A clip to record.
pub struct RecordRequest {
    pub options: Options,
    pub shader: WgslSource,
    /// Time of the first frame, and of the end of the clip (not included).
    pub from: f64,
    pub to: f64,
    pub fps: u32,
    pub size: (u32, u32),
    pub mouse: [f32; 4],
    /// The folder for the frames, created when missing.
    pub out: PathBuf,
}

impl RecordRequest {
    /// The time of frame `index`.
    pub fn frame_time(&self, index: u64) -> f64 {
        self.from + index as f64 / f64::from(self.fps)
    }

    /// How many frames lie in [from, to): every index whose time is before `to`.
    pub fn frame_count(&self) -> anyhow::Result<u64> {
        anyhow::ensure!(self.to > self.from, "--to ({}) must be later than --from ({})", self.to, self.from);
        let estimate = ((self.to - self.from) * f64::from(self.fps)).ceil();
        anyhow::ensure!(estimate <= MAX_FRAMES, "{estimate} frames is more than this command will write");
        let mut count = (estimate as u64).saturating_sub(1);
        while self.frame_time(count) < self.to {
            count += 1;
        }
        Ok(count)
    }
}

/// Renders and writes every frame, with a progress bar on stderr.
pub fn run(request: &RecordRequest) -> anyhow::Result<()> {
    let count = request.frame_count()?;
    std::fs::create_dir_all(&request.out).with_context(|| format!("cannot create {}", request.out.display()))?;
    let gpu = Gpu::new()?;
    let renderer =
        OffscreenRenderer::with_shader(&gpu, &request.options, request.size, OFFSCREEN_FORMAT, &request.shader)?;
    let adapter = gpu.adapter_description();
    let bar = progress_bar(count, "frame {pos}/{len}");
    for index in 0..count {
        let inputs = FrameInputs::new(request.frame_time(index), request.size, request.mouse);
        let image = renderer.render(&gpu, inputs.time, inputs.mouse)?;
        let path = request.out.join(format!("frame-{index:06}.png"));
        write_png(&path, &image, &Provenance::new(&inputs, &request.options, &adapter, &request.shader))?;
        bar.inc(1);
    }
    bar.finish_and_clear();
    eprintln!(
        "wrote {count} frames to {} ({} fps, {}×{})",
        request.out.display(),
        request.fps,
        request.size.0,
        request.size.1
    );
    Ok(())
}
