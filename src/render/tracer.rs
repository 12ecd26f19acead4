//! The one interface of everything that draws a frame of the scene: the
//! fragment pass, the compute entry point (alone or copied onto a target)
//! and the Shadertoy host. The renderer, the benchmark and the tests hold
//! tracers and need not know which kind they have.

use super::FrameInputs;

/// Two timestamp queries around a tracer's GPU work: the first is written
/// when its first pass begins, the second when its last pass ends.
#[derive(Debug, Clone, Copy)]
pub struct PassTimestamps<'a> {
    pub query_set: &'a wgpu::QuerySet,
    pub beginning: u32,
    pub end: u32,
}

impl<'a> PassTimestamps<'a> {
    /// Both queries on one render pass.
    pub fn render_pass(self) -> wgpu::RenderPassTimestampWrites<'a> {
        wgpu::RenderPassTimestampWrites {
            query_set: self.query_set,
            beginning_of_pass_write_index: Some(self.beginning),
            end_of_pass_write_index: Some(self.end),
        }
    }

    /// The first query on the first of several render passes.
    pub fn beginning_of(self) -> wgpu::RenderPassTimestampWrites<'a> {
        wgpu::RenderPassTimestampWrites {
            query_set: self.query_set,
            beginning_of_pass_write_index: Some(self.beginning),
            end_of_pass_write_index: None,
        }
    }

    /// The second query on the last of several render passes.
    pub fn end_of(self) -> wgpu::RenderPassTimestampWrites<'a> {
        wgpu::RenderPassTimestampWrites {
            query_set: self.query_set,
            beginning_of_pass_write_index: None,
            end_of_pass_write_index: Some(self.end),
        }
    }

    /// Both queries on one compute pass.
    pub fn compute_pass(self) -> wgpu::ComputePassTimestampWrites<'a> {
        wgpu::ComputePassTimestampWrites {
            query_set: self.query_set,
            beginning_of_pass_write_index: Some(self.beginning),
            end_of_pass_write_index: Some(self.end),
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
