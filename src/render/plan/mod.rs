//! What the drawn options decide: the stage of the options as drawn (the
//! pass resolved), the choice of pass for "auto", and the render plan that
//! names the passes and builds the tracer.

pub mod drawn;
pub mod pass_choice;
pub mod render_plan;
