//! Measuring the product: how fast (the benchmark and its sweep), how exact (the f64 reference renderer and the
//! comparison of frames), and the chart of the trade between the two.
//!
//! May import `config`, `gpu`, `budget` and `render`.

pub mod bench;
pub mod budget_run;
pub mod chart;
pub mod compare;
pub mod error_table;
pub mod reference;
pub mod sweep;
pub mod sweep_results;
