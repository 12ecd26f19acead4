//! The one interface of everything that draws a frame of the scene: the
//! fragment pass, the compute entry point (alone or copied onto a target)
//! and the Shadertoy host. The renderer, the benchmark and the tests hold
//! tracers and need not know which kind they have.

use super::FrameInputs;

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

/// Draws frames of the scene.
pub trait Tracer {
    /// Records one frame of `inputs` into `encoder`, over all of `target`,
    /// which must be `inputs.size` and of the format the tracer was built
    /// for. Uniforms are written through `queue`, so submit `encoder` before
    /// the next call.
    fn encode(
        &self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        inputs: &FrameInputs,
        timestamps: Option<PassTimestamps<'_>>,
    );
}
