//! The demo's clock: f64 seconds of animation time that can pause, resume
//! without a jump, restart, and skip the time a window spent hidden.

use std::time::{Duration, Instant};

/// Animation time in seconds, driven by a monotonic clock.
#[derive(Debug, Clone)]
pub struct AnimationClock {
    /// Animation time when `running_since` was set (or the frozen time).
    base: f64,
    /// When the clock last started running; None while paused.
    running_since: Option<Instant>,
}

impl AnimationClock {
    /// A running clock at time 0.
    pub fn new(now: Instant) -> Self {
        Self { base: 0.0, running_since: Some(now) }
    }

    /// The animation time at `now`.
    pub fn time(&self, now: Instant) -> f64 {
        match self.running_since {
            Some(since) => self.base + now.saturating_duration_since(since).as_secs_f64(),
            None => self.base,
        }
    }

    pub fn is_paused(&self) -> bool {
        self.running_since.is_none()
    }

    /// Freezes the time; a second call does nothing.
    pub fn pause(&mut self, now: Instant) {
        if self.running_since.is_some() {
            self.base = self.time(now);
            self.running_since = None;
        }
    }

    /// Continues from the frozen time, without a jump.
    pub fn resume(&mut self, now: Instant) {
        if self.running_since.is_none() {
            self.running_since = Some(now);
        }
    }

    pub fn toggle_pause(&mut self, now: Instant) {
        if self.is_paused() {
            self.resume(now)
        } else {
            self.pause(now)
        }
    }

    /// Back to time 0, keeping the paused or running state.
    pub fn restart(&mut self, now: Instant) {
        self.base = 0.0;
        if self.running_since.is_some() {
            self.running_since = Some(now);
        }
    }

    /// Leaves out `hidden` of wall time (a minimized window's), so the
    /// animation continues where it was when the window went away.
    pub fn skip(&mut self, hidden: Duration) {
        if let Some(since) = self.running_since.as_mut() {
            *since += hidden;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pausing_freezes_and_resuming_continues_without_a_jump() {
        let start = Instant::now();
        let mut clock = AnimationClock::new(start);
        let at = |seconds: f64| start + Duration::from_secs_f64(seconds);
        assert!((clock.time(at(2.0)) - 2.0).abs() < 1e-9);
        clock.pause(at(2.0));
        assert!((clock.time(at(10.0)) - 2.0).abs() < 1e-9, "paused: time stands still");
        clock.resume(at(10.0));
        assert!((clock.time(at(11.5)) - 3.5).abs() < 1e-9, "resumed from 2 s, not from 10 s");
        clock.toggle_pause(at(12.0));
        assert!(clock.is_paused());
        clock.restart(at(13.0));
        assert_eq!(clock.time(at(20.0)), 0.0, "restart keeps the pause");
    }

    #[test]
    fn hidden_time_is_skipped() {
        let start = Instant::now();
        let mut clock = AnimationClock::new(start);
        clock.skip(Duration::from_secs(100));
        assert!((clock.time(start + Duration::from_secs(101)) - 1.0).abs() < 1e-9);
    }
}
