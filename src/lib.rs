//! Bouncing spheres ("Springende Sphären"): a WGSL port of a documented
//! Shadertoy raytracer, with a renderer that draws into any texture view.
//!
//! The house, from the ground floor up; each folder imports only from the
//! floors below it:
//!
//! | floor | module | what it holds |
//! | --- | --- | --- |
//! | 1 | [`config`] | the options (one table), the TOML file, `--set`, live watching |
//! | 1 | [`gpu`] | adapter and device, with errors a user can act on |
//! | 1 | [`font`] | the system font the chart and the panel draw with |
//! | 1 | [`statistics`] | the median of frame times |
//! | 2 | [`budget`] | the frame budget: points of the trade, their errors, the controller |
//! | 2 | [`render`] | the tracers, the renderer, offscreen frames, accumulation |
//! | 3 | [`measure`] | the benchmark and its sweep, the f64 reference, frame comparison |
//! | 3 | [`output`] | PNGs with their provenance |
//! | 4 | [`window`] | the demo window |
//! | 4 | [`web`] | the browser page as a static site, and its server |
//! | 5 | [`commands`] | what each `spheres` command does |
//!
//! The shader itself is the parts in `shaders/raytracer/`, embedded and
//! concatenated by [`render::shader`]. Errors are typed (`thiserror`) everywhere except in
//! the two modules that report to a person, [`window`] and [`commands`],
//! which use `anyhow`.

pub mod budget;
pub mod commands;
pub mod config;
pub mod font;
pub mod gpu;
pub mod measure;
pub mod output;
pub mod render;
pub mod statistics;
pub mod web;
pub mod window;
