//! The options: what a user can set, where it is read from, and how it is
//! checked and described.
//!
//! The keys are the original shader's option names (`ANTIALIASING_ENABLED`,
//! `DEPTH`, …) with the original's values as defaults, then the port's own.
//! Each is declared once, in [`options`]'s table; parsing, help, the example
//! config and the pipeline constants all read that table.
//!
//! The ground floor with `gpu`: this folder imports nothing else of the crate.

mod frame_values;
mod options;
mod parse;
mod table;
mod text;
pub mod watch;

pub use frame_values::{default_size_text, parse_mouse, parse_size, parse_time, FrameValueError, DEFAULT_FRAME_SIZE};
pub use options::{
    fov_limits, integer_range, number_range, AntialiasingMode, Intersection, MouseMode, Options, PresentMode,
    TracePass, OPTION_SPECS,
};
pub use parse::{load, refusal_of, ConfigBuilder, ConfigError, Location, DEFAULT_CONFIG_FILE};
pub use table::{format_number, OptionSpec, Reach, ValueKind};
pub(crate) use table::{CheckedValue, OptionValue};
pub use text::{describe_kind, example_config, help_text, markdown_table};
