//! The one interface of everything that draws a frame of the scene: a
//! list of passes, the renderer that follows a plan, and the Shadertoy
//! host. The benchmark and the tests hold tracers and need not know which
//! kind they have.

use crate::render::interface::frame::{FrameInputs, LiveUniforms};

/// Two timestamp queries around a tracer's GPU work: the first is written
/// when its first pass begins, the second when its last pass ends. A tracer
/// of several passes hands each its half.
#[derive(Debug, Clone, Copy)]
pub struct PassTimestamps<'a> {
    pub query_set: &'a wgpu::QuerySet,
    pub beginning: Option<u32>,
    pub end: Option<u32>,
}

impl<'a> PassTimestamps<'a> {
    /// Queries `beginning` and `end` of `query_set`, around one pass or several.
    pub fn around(query_set: &'a wgpu::QuerySet, beginning: u32, end: u32) -> Self {
        Self { query_set, beginning: Some(beginning), end: Some(end) }
    }

    /// Only the first query: for the first of several passes.
    pub fn first_half(self) -> Self {
        Self { end: None, ..self }
    }

    /// Only the second query: for the last of several passes.
    pub fn second_half(self) -> Self {
        Self { beginning: None, ..self }
    }

    /// The queries of a render pass.
    pub fn render_pass(self) -> wgpu::RenderPassTimestampWrites<'a> {
        wgpu::RenderPassTimestampWrites {
            query_set: self.query_set,
            beginning_of_pass_write_index: self.beginning,
            end_of_pass_write_index: self.end,
        }
    }

    /// The queries of a compute pass.
    pub fn compute_pass(self) -> wgpu::ComputePassTimestampWrites<'a> {
        wgpu::ComputePassTimestampWrites {
            query_set: self.query_set,
            beginning_of_pass_write_index: self.beginning,
            end_of_pass_write_index: self.end,
        }
    }
}

/// One frame to record: `inputs` into `encoder`, over all of `target`,
/// which must be `inputs.size` and of the format the tracer was built for,
/// the uniforms written through `queue`, and GPU timestamps around its
/// passes where asked for.
pub struct Recording<'a, 'encoder> {
    pub queue: &'a wgpu::Queue,
    pub encoder: &'encoder mut wgpu::CommandEncoder,
    pub target: &'a wgpu::TextureView,
    pub inputs: &'a FrameInputs,
    pub timestamps: Option<PassTimestamps<'a>>,
}

/// Draws frames of the scene.
///
/// A tracer is built for one set of pipeline constants (the discrete
/// options) and keeps the continuous ones ([`LiveUniforms`]) as values it
/// writes with every frame, so [`set_live`](Tracer::set_live) costs nothing.
pub trait Tracer {
    /// The continuous options for the frames recorded after this call.
    fn set_live(&mut self, live: &LiveUniforms);

    /// Records one frame (see [`Recording`]). The tracer first fits its
    /// own textures to the size (made again only when it changes) and
    /// writes the frame's uniforms through the queue, which takes effect at
    /// the next submit of any encoder: so submit the encoder before
    /// recording the next frame with this tracer.
    fn encode(&mut self, frame: Recording<'_, '_>);
}
