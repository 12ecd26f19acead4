//! The demo's clock: f64 seconds of animation time that can pause, resume
//! without a jump, restart, seek, step, run faster, slower or backwards, and
//! skip the time a window spent hidden.

use std::time::{Duration, Instant};

/// The farthest the clock may be set from 0, in seconds: the frames stay as
/// exact there as at second 1 (see docs/numerics.md).
pub const TIME_LIMIT: f64 = 1e9;

/// The slowest and fastest playback, as factors of real time.
pub const SPEED_LIMITS: (f64, f64) = (1.0 / 64.0, 64.0);

/// Animation time in seconds, driven by a monotonic clock.
#[derive(Debug, Clone)]
pub struct AnimationClock {
    /// Animation time when `running_since` was set (or the frozen time).
    base: f64,
    /// When the clock last started running; None while paused.
    running_since: Option<Instant>,
    /// Animation seconds per real second; negative runs backwards.
    speed: f64,
}

impl AnimationClock {
    /// A running clock at time 0.
    pub fn new(now: Instant) -> Self {
        Self { base: 0.0, running_since: Some(now), speed: 1.0 }
    }

    /// The animation time at `now`.
    pub fn time(&self, now: Instant) -> f64 {
        match self.running_since {
            Some(since) => self.base + now.saturating_duration_since(since).as_secs_f64() * self.speed,
            None => self.base,
        }
    }

    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// Keeps the time where it is at `now` and runs on from there.
    fn rebase(&mut self, now: Instant) {
        self.base = self.time(now);
        if self.running_since.is_some() {
            self.running_since = Some(now);
        }
    }

    /// Moves the time by `seconds` (paused or not); refused, with the
    /// reason, past ±[`TIME_LIMIT`].
    pub fn seek(&mut self, now: Instant, seconds: f64) -> Result<(), String> {
        let target = self.time(now) + seconds;
        if !target.is_finite() || target.abs() > TIME_LIMIT {
            return Err(format!("the time stays within ±{TIME_LIMIT:e} s; {target} s is past it"));
        }
        self.rebase(now);
        self.base = target;
        Ok(())
    }

    /// Sets the playback speed, keeping the time where it is; refused, with
    /// the reason, outside [`SPEED_LIMITS`] (in either direction) or at 0.
    pub fn set_speed(&mut self, now: Instant, speed: f64) -> Result<(), String> {
        let (slowest, fastest) = SPEED_LIMITS;
        if !(slowest..=fastest).contains(&speed.abs()) {
            return Err(format!("playback speed stays within ×{slowest} to ×{fastest}; ×{speed} is outside"));
        }
        self.rebase(now);
        self.speed = speed;
        Ok(())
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

    /// Back to time 0, keeping the paused or running state and the speed.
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
    fn seeking_steps_and_speeds_keep_the_time_exact() {
        let start = Instant::now();
        let mut clock = AnimationClock::new(start);
        let at = |seconds: f64| start + Duration::from_secs_f64(seconds);
        clock.pause(at(0.0));
        clock.seek(at(1.0), 1.0).unwrap();
        clock.seek(at(2.0), 0.1).unwrap();
        assert_eq!(clock.time(at(3.0)), 1.1, "paused seeks add exactly");
        clock.seek(at(3.0), -1.0 / 60.0).unwrap();
        assert_eq!(clock.time(at(3.0)), 1.1 - 1.0 / 60.0);
        clock.set_speed(at(3.0), -2.0).unwrap();
        clock.resume(at(4.0));
        assert!((clock.time(at(4.5)) - (1.1 - 1.0 / 60.0 - 1.0)).abs() < 1e-9, "backwards at twice the speed");
        assert!(clock.seek(at(5.0), 2e9).is_err(), "past the limit");
        assert!(clock.set_speed(at(5.0), 0.0).is_err() && clock.set_speed(at(5.0), 100.0).is_err());
        assert_eq!(clock.speed(), -2.0, "a refused change changes nothing");
    }

    #[test]
    fn hidden_time_is_skipped() {
        let start = Instant::now();
        let mut clock = AnimationClock::new(start);
        clock.skip(Duration::from_secs(100));
        assert!((clock.time(start + Duration::from_secs(101)) - 1.0).abs() < 1e-9);
    }
}
