//! The ways of tracing a frame as data: each is a list of passes
//! ([`pass::Pass`]: entry point, what it draws onto or dispatches over,
//! the bindings it uses), which one mechanism builds and runs
//! (`passes::pass_tracer`). A new way of tracing is a new list here.
//!
//! Imports only `render::interface`.

pub mod adaptive;
pub mod copy;
pub mod grid;
pub mod pass;
pub mod tracing;
