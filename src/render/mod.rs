//! Drawing the scene on the GPU: the tracers (the fragment pass, the compute
//! entry point, the Shadertoy host), the render plan that the options and
//! the adapter resolve into, the [`Renderer`] that follows it, and the
//! frames it draws offscreen or accumulates.
//!
//! May import `config` and `gpu`; nothing here knows about windows,
//! measurements or files.

mod accumulate;
mod adaptive;
mod adaptive_compute;
mod compute;
mod compute_copy;
mod copy_pass;
mod fragment;
mod frame;
mod full_screen;
pub mod interface;
mod offscreen;
mod pass_choice;
mod pixels;
mod plan;
mod renderer;
mod scale;
pub mod shader;
mod shadertoy;
mod texture;
mod timing;
mod tracer;
mod uniforms;

pub use accumulate::{accumulate, Accumulator};
pub use adaptive::{AdaptiveTracer, FullPathSharing};
pub use adaptive_compute::AdaptiveComputeTracer;
pub use compute::{ComputeTracer, COMPUTE_FORMAT};
pub use copy_pass::CopyPass;
pub use fragment::FragmentTracer;
pub use frame::{FrameInputs, FrameUniforms, LiveUniforms, ANIMATION_PERIOD};
pub use full_screen::{draw_full_screen, full_screen_pipeline};
pub use offscreen::{render_frame, OffscreenError, OffscreenRenderer, LINEAR_FORMAT, OFFSCREEN_FORMAT};
pub use pass_choice::{resolve_pass, PassChoice, PassInForce};
pub use pixels::linear_to_rgba8;
pub use plan::{adapts, RenderPlan, Target, TracerKind};
pub use renderer::Renderer;
pub use scale::traced_size;
pub use shader::{ShaderError, WgslSource};
pub use shadertoy::{GlslError, ShadertoyHost, ORIGINAL_GLSL};
pub use texture::create_frame_view;
pub use timing::{
    median, time_side_by_side, timed_frame_inputs, timing_target, FrameTimer, TimingError, TimingSource, WARM_UP_FRAMES,
};
pub use tracer::{PassTimestamps, Tracer};
