//! The frame budget (`FRAME_BUDGET_MS`): the points of the speed/accuracy
//! trade it chooses from, their measured errors, and the controller that
//! chooses.
//!
//! May import `config`.

mod controller;
mod errors;
mod point;

pub use controller::BudgetController;
pub use errors::{csv_row, ErrorTable, TableRow, HEADER, INSTANTS};
pub use point::{Config, Point, Samples};
