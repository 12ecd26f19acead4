//! The title bar: the median frame time, the size, the settings in force
//! and one line of status (an error, a message, or what the keys do).

use std::collections::VecDeque;
use std::time::{Duration, Instant};

use crate::config::Options;

/// How often the title bar's frame time is refreshed, and the span of
/// frames its median covers.
pub const TITLE_REFRESH: Duration = Duration::from_millis(500);

/// How long a message (a saved screenshot, an error) stays in the title bar.
pub const MESSAGE_TIME: Duration = Duration::from_secs(4);

/// The title's state: the last [`TITLE_REFRESH`] of frame times, the
/// message of the moment and the errors that stay until fixed.
pub struct TitleBar {
    last_frame: Option<Instant>,
    last_refresh: Instant,
    /// When each recent frame was presented, and its time in ms. A
    /// refresh keeps them: one soon after a change (a slider dragged
    /// ten times a second) would otherwise take the median of the two or
    /// three frames since the last, the slowest of a change among them.
    recent: VecDeque<(Instant, f64)>,
    message: Option<(String, Instant)>,
    /// Why the config file's last edit was refused, until it is fixed.
    pub config_error: Option<String>,
    /// Why the shader file's last edit was refused, until it is fixed.
    pub shader_error: Option<String>,
    /// The frame budget and the point it chose, while one is in force.
    pub budget: Option<String>,
}

/// What the window is doing, for the status part of the title.
pub enum Activity {
    Running,
    Paused,
    /// Paused and averaging: frames done and frames wanted.
    Converging(u32, u32),
}

impl TitleBar {
    pub fn new(now: Instant) -> Self {
        Self {
            last_frame: None,
            last_refresh: now,
            recent: VecDeque::new(),
            message: None,
            config_error: None,
            shader_error: None,
            budget: None,
        }
    }

    /// Shows `message` for a few seconds (and prints it on stderr).
    pub fn show(&mut self, message: String, now: Instant) {
        eprintln!("{message}");
        self.message = Some((message, now + MESSAGE_TIME));
        self.refresh_soon(now);
    }

    /// Makes the next frame refresh the title, after a change it should show.
    pub fn refresh_soon(&mut self, now: Instant) {
        self.last_refresh = now - TITLE_REFRESH;
    }

    /// Forgets the last frame's time, after a pause in drawing (hidden
    /// window), so that the gap is not counted as a frame.
    pub fn forget_last_frame(&mut self) {
        self.last_frame = None;
    }

    /// Counts a presented frame; returns the new title when it is time to
    /// refresh it.
    /// `clock` is the frame's time and the playback speed.
    pub fn frame_presented(
        &mut self,
        now: Instant,
        size: (u32, u32),
        clock: (f64, f64),
        options: &Options,
        activity: Activity,
        key_help: &str,
    ) -> Option<String> {
        if let Some(last) = self.last_frame.replace(now) {
            self.recent.push_back((now, (now - last).as_secs_f64() * 1000.0));
        }
        while self.recent.front().is_some_and(|&(at, _)| now - at > TITLE_REFRESH) && self.recent.len() > 1 {
            self.recent.pop_front();
        }
        if now - self.last_refresh < TITLE_REFRESH || self.recent.is_empty() {
            return None;
        }
        let times: Vec<f64> = self.recent.iter().map(|&(_, ms)| ms).collect();
        let median = crate::statistics::median_of(&times);
        self.last_refresh = now;
        let status = match (&self.shader_error, &self.config_error, &self.message) {
            (Some(error), _, _) => format!("shader error, last good kept: {error}"),
            (None, Some(error), _) => format!("config error, last good settings kept: {error}"),
            (None, None, Some((message, until))) if *until > now => message.clone(),
            _ => match activity {
                Activity::Converging(done, wanted) => format!("paused, converging: {done}/{wanted} frames"),
                Activity::Paused => "paused".to_string(),
                Activity::Running => format!("drag to steer · {key_help}"),
            },
        };
        let (time, speed) = clock;
        let scale =
            if options.render_scale == 1.0 { String::new() } else { format!(" at scale {}", options.render_scale) };
        let budget = self.budget.as_ref().map_or_else(String::new, |budget| format!(" · {budget}"));
        Some(format!(
            "Bouncing spheres · {median:.1} ms ({:.0} fps) · {}×{}{scale} · t {time:.2} s ×{speed} · AA {} · DEPTH {}{budget} · {status}",
            1000.0 / median,
            size.0,
            size.1,
            match (options.antialiasing_enabled, options.antialiasing_mode) {
                (false, _) => "off",
                (true, crate::config::AntialiasingMode::Grid) => "on",
                (true, crate::config::AntialiasingMode::Adaptive) => "on (adaptive)",
            },
            options.depth,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_outrank_messages_and_messages_expire() {
        let start = Instant::now();
        let mut title = TitleBar::new(start);
        let options = Options::default();
        let at = |ms: u64| start + Duration::from_millis(ms);
        assert_eq!(title.frame_presented(at(0), (4, 3), (0.0, 1.0), &options, Activity::Running, "keys"), None);
        title.show("saved x.png".into(), at(10));
        let shown = title.frame_presented(at(20), (4, 3), (2.5, -0.5), &options, Activity::Paused, "keys").unwrap();
        assert!(shown.contains("saved x.png") && shown.contains("4×3") && shown.contains("DEPTH 3"), "{shown}");
        assert!(shown.contains("t 2.50 s ×-0.5"), "time and speed: {shown}");
        title.config_error = Some("a refused edit".into());
        title.refresh_soon(at(30));
        let shown = title.frame_presented(at(40), (4, 3), (2.5, 1.0), &options, Activity::Paused, "keys").unwrap();
        assert!(shown.contains("config error, last good settings kept: a refused edit"), "{shown}");
        title.config_error = None;
        let later = at(10) + MESSAGE_TIME + TITLE_REFRESH;
        let shown = title.frame_presented(later, (4, 3), (2.5, 1.0), &options, Activity::Paused, "keys").unwrap();
        assert!(shown.ends_with("· paused"), "{shown}");
    }

    #[test]
    fn a_refresh_soon_after_a_change_still_takes_the_median_of_the_last_half_second() {
        let start = Instant::now();
        let mut title = TitleBar::new(start);
        let options = Options::default();
        let frame = |title: &mut TitleBar, ms: u64| {
            title.frame_presented(
                start + Duration::from_millis(ms),
                (4, 3),
                (0.0, 1.0),
                &options,
                Activity::Running,
                "",
            )
        };
        // 10 ms frames for a second, then a change and one slow frame.
        for ms in (0..=1000).step_by(10) {
            frame(&mut title, ms);
        }
        title.refresh_soon(start + Duration::from_millis(1000));
        let shown = frame(&mut title, 1040).expect("refreshed soon after the change");
        assert!(shown.contains("· 10.0 ms (100 fps)"), "{shown}");
        // Half a second of slow frames later the median is theirs.
        for ms in (1080..=1600).step_by(40) {
            frame(&mut title, ms);
        }
        title.refresh_soon(start + Duration::from_millis(1600));
        let shown = frame(&mut title, 1640).expect("refreshed");
        assert!(shown.contains("· 40.0 ms (25 fps)"), "{shown}");
    }
}
