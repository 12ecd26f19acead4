//! Drawing the scene on the GPU. From the ground up: the GPU interface
//! (`interface`: bindings, formats, the uniform block), the ways of tracing
//! as lists of passes (`forms`), the shader and the modules made of it
//! (`shader`), the one mechanism that runs a list of passes (`passes`),
//! the plan that the drawn options resolve into (`plan`), and the
//! [`Renderer`] that follows it; then the frames it draws offscreen or
//! accumulates, and the Shadertoy host the benchmark compares with.
//!
//! Each folder imports only the ones before it. Nothing here knows about
//! windows, measurements or files; the rest of the crate takes what it
//! needs through the names below.

pub mod accumulate;
pub mod forms;
pub mod interface;
pub mod offscreen;
pub mod passes;
pub mod pixels;
pub mod plan;
pub mod renderer;
pub mod shader;
pub mod shadertoy;

pub use accumulate::{accumulate, Accumulator};
pub use forms::adaptive::FullPathSharing;
pub use forms::tracing::Tracing;
pub use interface::formats::{Target, FLOAT_FORMAT, FRAME_FORMAT};
pub use interface::frame::{FrameInputs, FrameUniforms, LiveUniforms, ANIMATION_PERIOD};
pub use offscreen::{render_frame, OffscreenError, OffscreenRenderer};
pub use passes::frame_resources::traced_size;
pub use passes::pass_tracer::PassTracer;
pub use passes::timing::{
    time_side_by_side, timed_frame_inputs, timing_target, FrameTimer, TimingError, TimingSource, WARM_UP_FRAMES,
};
pub use passes::tracer::{PassTimestamps, Recording, Tracer};
pub use pixels::linear_to_rgba8;
pub use plan::drawn::{Drawn, TracedPass};
pub use plan::pass_choice::{resolve_pass, PassChoice, PassInForce};
pub use plan::render_plan::{adapts, RenderPlan, Route};
pub use renderer::Renderer;
pub use shader::source::{ShaderError, WgslSource};
pub use shadertoy::{GlslError, ShadertoyHost, ORIGINAL_GLSL};
