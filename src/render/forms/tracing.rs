//! The ways of tracing a frame, as a type that names nothing without
//! meaning (the full path's sharing exists only in the fragment form of
//! adaptive antialiasing), and the pass list of each.

use super::adaptive::{self, FullPathSharing};
use super::grid;
use super::pass::Pass;

/// How the frame is traced.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tracing {
    /// Every sample of every pixel, in the full-screen fragment pass.
    Fragment,
    /// Adaptive antialiasing in three fragment passes, the full path
    /// shared as said.
    Adaptive(FullPathSharing),
    /// Every sample of every pixel, from the compute entry point.
    Compute,
    /// Adaptive antialiasing in three dispatches.
    AdaptiveCompute,
}

impl Tracing {
    /// Its name in the log, `spheres bench` and the page's settings.
    pub fn name(self) -> &'static str {
        match self {
            Self::Fragment => "fragment",
            Self::Adaptive(_) => "adaptive",
            Self::Compute => "compute",
            Self::AdaptiveCompute => "adaptive-compute",
        }
    }

    /// Whether its passes are compute dispatches.
    pub fn is_compute(self) -> bool {
        matches!(self, Self::Compute | Self::AdaptiveCompute)
    }

    /// Its passes, in order; each writes the output or what a later one
    /// reads.
    pub fn passes(self) -> Vec<Pass> {
        match self {
            Self::Fragment => grid::FRAGMENT.to_vec(),
            Self::Adaptive(sharing) => adaptive::fragment(sharing).to_vec(),
            Self::Compute => grid::COMPUTE.to_vec(),
            Self::AdaptiveCompute => adaptive::COMPUTE.to_vec(),
        }
    }

    /// Every form, for the shader's check and the page.
    pub const ALL: [Tracing; 5] = [
        Self::Fragment,
        Self::Adaptive(FullPathSharing::Quad),
        Self::Adaptive(FullPathSharing::Vector),
        Self::Compute,
        Self::AdaptiveCompute,
    ];
}
