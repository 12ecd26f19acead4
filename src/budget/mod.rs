//! The frame budget (`FRAME_BUDGET_MS`): the points of the speed/accuracy
//! trade it chooses from, their measured errors, and the controller that
//! chooses: a cost model that learns what each point costs here and a
//! policy that picks the most exact one predicted to fit.
//!
//! May import `config` and `statistics`.

mod controller;
mod cost_model;
mod errors;
mod point;
mod policy;
#[cfg(test)]
mod synthetic_machine;

pub use controller::BudgetController;
pub use cost_model::CostModel;
pub use errors::{csv_row, ErrorTable, TableRow, HEADER, INSTANTS};
pub use point::{Config, Point, Samples};
