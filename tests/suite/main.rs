//! The integration tests, as one test binary: every module links the
//! library (and with it wgpu) once, and the GPU tests share one device.
//!
//! Run one group with a filter, for example `cargo test --test suite
//! golden_frames`.

mod common;

mod accuracy_trade;
mod adaptive;
mod cli;
mod clips;
mod compute_pass;
mod config_fuzz;
mod config_parsing;
mod docs;
mod frame_budget;
mod golden_frames;
mod gpu_frames;
mod live_options;
mod numerics;
mod reference_match;
mod shader_validation;
mod shadertoy_host;
mod soak;
mod web_chromium;
mod window_budget;
mod window_wayland;
mod window_xvfb;
mod xvfb;
