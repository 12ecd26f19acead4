//! The frames not counted after a change of point. After a new scale, the
//! first (it makes a texture). After a new configuration, the first (it
//! builds a pipeline) and as many as take [`SETTLE_MS`] together: a GPU
//! whose clocks fell while the CPU built pipelines draws the next frames
//! slower until they rise again under load. On an H100 at 4K its clock
//! fell from 1980 to about 900 MHz during the budget's measuring, and the
//! measured costs came out up to twice the drawn ones with 60 ms of
//! settling (docs/speed.md, "Figures behind the code").

use super::point::Point;

/// Milliseconds of frames not counted after a new configuration, at least.
pub const SETTLE_MS: f64 = 250.0;

/// How much of the settling is left.
#[derive(Debug, Clone, Copy)]
pub struct Settling {
    first: bool,
    left_ms: f64,
}

impl Settling {
    /// Settling after a new configuration (a pipeline built).
    pub fn after_build() -> Self {
        Self { first: true, left_ms: SETTLE_MS }
    }

    /// Settling after a new scale (a texture made).
    pub fn after_resize() -> Self {
        Self { first: true, left_ms: 0.0 }
    }

    /// Settling after a move from `from` to `to`: a build where the
    /// configuration changes, else a new scale.
    pub fn after_move(from: Point, to: Point) -> Self {
        if to.config == from.config {
            Self::after_resize()
        } else {
            Self::after_build()
        }
    }

    /// Takes a frame's time; whether the frame is still settling (not to
    /// be counted).
    pub fn settling(&mut self, frame_ms: f64) -> bool {
        let settling = self.first || self.left_ms > 0.0;
        self.first = false;
        self.left_ms -= frame_ms.max(0.0);
        settling
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_build_settles_its_first_frame_and_then_a_time_a_resize_one_frame() {
        let mut slow = Settling::after_build();
        assert!(slow.settling(1000.0), "the first, however long");
        assert!(!slow.settling(100.0));
        let mut fast = Settling::after_build();
        let settled = (0..1000).take_while(|_| fast.settling(2.0)).count();
        assert_eq!(settled, 125, "{SETTLE_MS} ms of 2 ms frames, the first included");
        let mut resized = Settling::after_resize();
        assert!(resized.settling(2.0));
        assert!(!resized.settling(2.0));
    }
}
