//! Bouncing spheres ("Springende Sphären"): a WGSL port of a documented
//! Shadertoy raytracer, with a renderer that draws into any texture view.
//!
//! - [`config`]: the options (the original's names and defaults) and the TOML file.
//! - [`renderer`]: one frame into a texture view, the heart of it all.
//! - [`offscreen`]: a frame into an image, for `spheres render` and the tests.
//! - [`window`]: the demo window, a thin caller of the renderer.

pub mod accumulate;
pub mod bench;
pub mod clock;
pub mod compute;
pub mod compute_pass;
pub mod config;
pub mod config_watch;
pub mod file_watch;
pub mod frame_values;
pub mod gpu;
pub mod image_compare;
pub mod mouse;
pub mod offscreen;
pub mod provenance;
pub mod reference;
pub mod renderer;
pub mod serve;
pub mod shader;
pub mod shadertoy_host;
pub mod sweep;
pub mod sweep_chart;
pub mod uniforms;
pub mod window;
