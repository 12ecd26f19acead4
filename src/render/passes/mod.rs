//! The one mechanism that runs a tracer's passes (`pass_tracer`): the
//! resources they share at the traced size, the full-screen pipeline and
//! pass, the tracer interface every drawing shares, and the timing of its
//! frames.

pub mod frame_resources;
pub mod full_screen;
pub mod pass_tracer;
pub mod texture;
pub mod timing;
pub mod tracer;
