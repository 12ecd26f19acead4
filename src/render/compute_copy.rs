//! `PASS = "compute"`: the frame traced by a compute tracer (the grid's
//! `cs_main` or adaptive antialiasing's three dispatches) into a storage
//! texture of its own, then copied onto the target by one full-screen
//! triangle ([`CopyPass`]; the window's surface is BGRA and no storage
//! texture, so a texture copy cannot do it).
//!
//! Both passes run the same tracing functions and give the same 8-bit
//! pixels; this one exists because some GPUs run fragment shaders far slower
//! than compute shaders.

use super::compute::COMPUTE_FORMAT;
use super::copy_pass::{CopyPass, CopySource};
use super::texture::create_frame_view;
use super::tracer::{PassTimestamps, Tracer};
use super::{FrameInputs, LiveUniforms};

/// A compute tracer, its storage texture and the copy onto the target.
pub struct ComputeCopyTracer {
    device: wgpu::Device,
    /// Draws into [`COMPUTE_FORMAT`] storage textures.
    tracer: Box<dyn Tracer>,
    copy: CopyPass,
    /// Follows the size of the frames asked for.
    traced: TracedTexture,
}

/// The storage texture the compute tracer writes, and the copy's view of it.
struct TracedTexture {
    view: wgpu::TextureView,
    source: CopySource,
}

impl ComputeCopyTracer {
    /// `tracer` draws into [`COMPUTE_FORMAT`] views of storage textures;
    /// the result lands on targets of `target_format`.
    pub fn new(device: &wgpu::Device, target_format: wgpu::TextureFormat, tracer: Box<dyn Tracer>) -> Self {
        let copy = CopyPass::new(device, target_format);
        let traced = create_traced_texture(device, &copy, (1, 1));
        Self { device: device.clone(), tracer, copy, traced }
    }
}

impl Tracer for ComputeCopyTracer {
    fn set_live(&mut self, live: &LiveUniforms) {
        self.tracer.set_live(live);
    }

    /// The timestamps bracket the tracing and the copy, as a frame of the
    /// window costs them.
    fn encode(
        &mut self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        inputs: &FrameInputs,
        timestamps: Option<PassTimestamps<'_>>,
    ) {
        if self.traced.source.size != inputs.size {
            self.traced = create_traced_texture(&self.device, &self.copy, inputs.size);
        }
        let traced = &self.traced;
        self.tracer.encode(queue, encoder, &traced.view, inputs, timestamps.map(PassTimestamps::first_half));
        let copy_timestamps = timestamps.map(|t| t.second_half().render_pass());
        self.copy.draw(queue, encoder, &traced.source, target, inputs.size, copy_timestamps);
    }
}

fn create_traced_texture(device: &wgpu::Device, copy: &CopyPass, size: (u32, u32)) -> TracedTexture {
    let view = create_frame_view(
        device,
        "traced frame",
        size,
        COMPUTE_FORMAT,
        wgpu::TextureUsages::STORAGE_BINDING | wgpu::TextureUsages::TEXTURE_BINDING,
    );
    let source = copy.bind(device, &view, size);
    TracedTexture { view, source }
}
