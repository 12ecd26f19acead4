//! The options a frame is drawn with: the stage between the options as a
//! user asked for them (`config::Options`, where `PASS` may be "auto") and
//! the render plan. A [`Drawn`] is the user's options at the frame budget's
//! point where one runs, with `PASS` resolved for the adapter; only these
//! reach a renderer, so "auto" never does.

use crate::config::{Options, TracePass};

/// The pass a frame is traced by.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TracedPass {
    /// The full-screen fragment pass the product is defined by.
    Fragment,
    /// The same functions from compute entry points.
    Compute,
}

impl TracedPass {
    /// `PASS` naming this pass.
    pub fn option(self) -> TracePass {
        match self {
            TracedPass::Fragment => TracePass::Fragment,
            TracedPass::Compute => TracePass::Compute,
        }
    }

    /// The pass `PASS` names, `None` for "auto".
    pub fn named(pass: TracePass) -> Option<Self> {
        match pass {
            TracePass::Auto => None,
            TracePass::Fragment => Some(TracedPass::Fragment),
            TracePass::Compute => Some(TracedPass::Compute),
        }
    }
}

/// The options of a frame as drawn: `PASS` resolved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drawn {
    /// With `pass` set to the resolved one.
    options: Options,
    pass: TracedPass,
}

impl Drawn {
    /// `options` traced by `pass`.
    pub fn new(options: &Options, pass: TracedPass) -> Self {
        Self { options: Options { pass: pass.option(), ..*options }, pass }
    }

    /// `options` as they name their pass; `None` while `PASS` is "auto",
    /// which only a pass choice resolves (`super::pass_choice`).
    pub fn named(options: &Options) -> Option<Self> {
        TracedPass::named(options.pass).map(|pass| Self::new(options, pass))
    }

    /// Other options traced by the same pass (the frame budget's point
    /// applied, say).
    pub fn with_options(&self, options: &Options) -> Self {
        Self::new(options, self.pass)
    }

    /// The options, their `PASS` the resolved one.
    pub fn options(&self) -> &Options {
        &self.options
    }

    pub fn pass(&self) -> TracedPass {
        self.pass
    }
}
