//! The frame budget (`FRAME_BUDGET_MS`): the points of the speed/accuracy
//! trade it chooses from, their measured errors, and the controller that
//! chooses: what each point costs on this adapter (measured when the
//! budget starts and kept between starts), a cost model that follows what
//! they cost now, and a policy that picks the most exact one predicted to
//! fit.
//!
//! May import `config` and `statistics`.

mod adapter_budget;
mod calibrating;
mod calibration;
mod controller;
mod cost_model;
mod errors;
mod kept_costs;
mod point;
mod policy;
mod settling;
#[cfg(test)]
mod synthetic_machine;
#[cfg(test)]
mod synthetic_transients;

pub use adapter_budget::AdapterBudget;
pub use calibration::Calibration;
pub use controller::BudgetController;
pub use cost_model::CostModel;
pub use errors::{csv_row, ErrorTable, TableRow, HEADER, INSTANTS};
pub use kept_costs::{CostKey, KeptCosts};
pub use point::{Config, Point, Samples};
pub use policy::AIM;
