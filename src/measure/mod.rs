//! Measuring the product: how fast (the benchmark and its sweep), how exact (the f64 reference renderer and the
//! comparison of frames), and the chart of the trade between the two.
//!
//! May import `config`, `gpu` and `render`.

pub mod bench;
pub mod chart;
pub mod compare;
pub mod reference;
pub mod sweep;
