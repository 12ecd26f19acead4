//! What the page's URL means: its query read as the command line reads
//! `--set`, `--time` and `--mouse`, and the state the page draws from.
//!
//! The page checks its own URL (`web/options.js`, from the exported option
//! table), so that it runs on any static host. This is the Rust side of
//! that check: [`PageSettings::page_state`] is exactly what the page's
//! `pageState` must compute from the same query, and
//! `tests/suite/web_chromium.rs` runs both on the same generated queries.

use crate::config::{self, ConfigBuilder, ConfigError, FrameValueError, Options, TracePass};
use crate::render::{adapts, LiveUniforms};

/// The query keys that are not config keys.
const TIME_KEY: &str = "time";
const MOUSE_KEY: &str = "mouse";
const PRESENT_KEY: &str = "present";

/// Parameters that link trackers add to a shared address (the prefix, then
/// whole keys): not the page's, so they are passed over instead of refusing
/// a shared link as an unknown key. `site.json` carries them to the page.
pub const TRACKER_PREFIX: &str = "utm_";
pub const TRACKER_KEYS: [&str; 8] = ["fbclid", "gclid", "dclid", "gbraid", "wbraid", "msclkid", "igshid", "mc_eid"];

fn added_by_a_tracker(key: &str) -> bool {
    key.starts_with(TRACKER_PREFIX) || TRACKER_KEYS.contains(&key)
}

/// What is wrong with the page's URL.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PageError {
    #[error("time: {0}")]
    Time(FrameValueError),
    #[error("mouse: {0}")]
    Mouse(FrameValueError),
    #[error("present: `{0}` is not a way to show frames: write canvas (the default) or copy")]
    Present(String),
    /// A config key's value, refused as `--set` refuses it.
    #[error(transparent)]
    Config(#[from] ConfigError),
    #[error("URL parameter PASS: the page always draws the fragment pass; leave PASS out (or write auto or fragment)")]
    ComputePass,
}

/// What the page's URL asks for, checked as the command line checks it.
#[derive(Debug, Clone, PartialEq)]
pub struct PageSettings {
    pub options: Options,
    /// `time=T`: draw this one frame and stop.
    pub time: Option<f64>,
    /// `mouse=X,Y` or `mouse=X,Y,Z,W`.
    pub mouse: Option<[f32; 4]>,
    /// `present=copy`: show animated frames by reading each back into a 2D
    /// canvas, for browsers whose WebGPU canvas stays black (headless ones).
    pub present_by_copy: bool,
}

/// Parses a URL query such as `time=1&mouse=250,0&DEPTH=5`. Every other key
/// is a config key, with `--set`'s spelling, ranges and messages.
pub fn parse_query(query: &str) -> Result<PageSettings, PageError> {
    let mut builder = ConfigBuilder::new();
    let mut settings = PageSettings { options: Options::default(), time: None, mouse: None, present_by_copy: false };
    for (key, value) in form_urlencoded::parse(query.as_bytes()) {
        match key.as_ref() {
            TIME_KEY => settings.time = Some(config::parse_time(&value).map_err(PageError::Time)?),
            MOUSE_KEY => settings.mouse = Some(config::parse_mouse(&value).map_err(PageError::Mouse)?),
            PRESENT_KEY => {
                settings.present_by_copy = match value.as_ref() {
                    "canvas" => false,
                    "copy" => true,
                    other => return Err(PageError::Present(other.to_string())),
                }
            }
            tracker if added_by_a_tracker(tracker) => {}
            _ => builder.apply_url_parameter(&key, &value)?,
        }
    }
    settings.options = builder.finish()?;
    if settings.options.pass == TracePass::Compute {
        return Err(PageError::ComputePass);
    }
    Ok(settings)
}

impl PageSettings {
    /// What the page draws from, as JSON: the pipeline constants (without
    /// the adapter's `CPU_ADAPTER`), the live block as f32s, which tracer
    /// (`grid`, one pass, or `adaptive`, three), the still frame's time and
    /// mouse, the mouse mode, how frames are shown, and the options as
    /// `KEY=value` words.
    pub fn page_state(&self) -> serde_json::Value {
        let constants: serde_json::Map<String, serde_json::Value> = self
            .options
            .pipeline_constants()
            .into_iter()
            .map(|(name, value)| (name.to_string(), serde_json::Value::from(value)))
            .collect();
        let live = LiveUniforms::of(&self.options);
        let described: Vec<String> =
            self.options.key_values().iter().map(|(key, value)| format!("{key}={value}")).collect();
        serde_json::json!({
            "constants": constants,
            // f32s as the f64s they are, as JavaScript holds them.
            "live": bytemuck::cast_slice::<LiveUniforms, f32>(std::slice::from_ref(&live))
                .iter()
                .map(|&value| f64::from(value))
                .collect::<Vec<_>>(),
            "tracer": if adapts(&self.options) { "adaptive" } else { "grid" },
            "time": self.time,
            "mouse": self.mouse.map(|mouse| mouse.map(f64::from)),
            "mouseMode": self.options.mouse_mode.name(),
            "present": if self.present_by_copy { "copy" } else { "canvas" },
            "options": described.join(" "),
        })
    }
}

/// The page state of `query`, or `{"error": message}`: what the page's
/// `pageState` returns for the same query.
pub fn page_state_of(query: &str) -> serde_json::Value {
    match parse_query(query) {
        Ok(settings) => settings.page_state(),
        Err(error) => serde_json::json!({ "error": error.to_string() }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_query_becomes_options_time_and_mouse() {
        let settings = parse_query("time=7.3&mouse=250,0&ANTIALIASING_ENABLED=false&DEPTH=5").unwrap();
        assert_eq!(settings.time, Some(7.3));
        assert_eq!(settings.mouse, Some([250.0, 0.0, 0.0, 0.0]));
        assert!(!settings.options.antialiasing_enabled);
        assert_eq!(settings.options.depth, 5);
        assert_eq!(
            parse_query("INTERSECTION=textbook").unwrap().options.intersection,
            crate::config::Intersection::Textbook
        );
        assert_eq!(
            parse_query("").unwrap(),
            PageSettings { options: Options::default(), time: None, mouse: None, present_by_copy: false }
        );
        assert!(parse_query("present=copy").unwrap().present_by_copy);
        assert_eq!(parse_query("DEPTH=5&utm_source=mastodon&fbclid=x").unwrap().options.depth, 5);
    }

    #[test]
    fn a_bad_query_is_refused_with_the_command_lines_message() {
        let message = |query: &str| parse_query(query).unwrap_err().to_string();
        let depth = message("DEPTH=99");
        let refusal = crate::config::refusal_of("DEPTH=99").unwrap();
        assert_eq!(depth, format!("URL parameter DEPTH=99: {refusal}"), "the config's message after the parameter");
        let typo = message("DEPHT=3");
        assert!(typo.contains("did you mean DEPTH?"), "suggests the right key: {typo}");
        assert!(message("time=soon").starts_with("time:"));
        assert!(message("mouse=1").starts_with("mouse:"));
        assert!(message("present=screen").starts_with("present:"));
        assert!(message("PASS=compute").starts_with("URL parameter PASS"));
        assert!(parse_query("PASS=fragment").is_ok());
    }

    #[test]
    fn the_page_state_names_the_tracer_and_the_live_block() {
        let state = page_state_of("ANTIALIASING_MODE=adaptive&START_FOV=60");
        assert_eq!(state["tracer"], "adaptive");
        assert_eq!(state["live"][0], 60.0);
        assert_eq!(state["constants"]["ANTIALIASING_MODE"], 1.0);
        assert_eq!(page_state_of("ANTIALIASING_MODE=adaptive&ANTIALIASING_ENABLED=false")["tracer"], "grid");
        assert!(page_state_of("DEPTH=0")["error"].as_str().unwrap().starts_with("URL parameter DEPTH=0"));
    }
}
