//! The window's keys: one table of bindings, from which the handling, the
//! help text (`--help`, the title bar) and the help overlay are made.

use winit::keyboard::{Key, ModifiersState, NamedKey};

/// How far one frame step moves the time: the window's nominal frame.
pub const FRAME_STEP: f64 = 1.0 / 60.0;

/// What a key asks the window to do.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Action {
    TogglePause,
    /// Moves the time by this many seconds.
    Seek(f64),
    /// While paused: one frame (FRAME_STEP) forward (1) or back (−1).
    Step(i32),
    /// Halves or doubles the playback speed.
    Slower,
    Faster,
    /// Runs the time the other way.
    Reverse,
    /// The options panel, hidden by default.
    TogglePanel,
    /// The overlay listing the keys.
    ToggleHelp,
    /// Average jittered frames of the paused instant (see `converge`).
    ToggleConverging,
    Restart,
    ToggleAntialiasing,
    /// `ANTIALIASING_MODE`: grid or adaptive.
    ToggleAntialiasingMode,
    /// `ANTIALIASING_DEBUG`: tint the pixels adaptive antialiasing traced in full.
    ToggleAntialiasingDebug,
    DepthUp,
    DepthDown,
    /// `FRAME_BUDGET_MS`: off, or back to the last budget (else 60 fps's).
    ToggleBudget,
    Screenshot,
    ToggleFullscreen,
    Quit,
    /// Only with `SPHERES_TEST_KEYS=1`: lose the GPU device on purpose, so
    /// that the tests can check the recovery.
    LoseDevice,
}

/// A key as the table names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum KeyName {
    Named(NamedKey),
    /// A character, compared without case.
    Character(&'static str),
}

/// Keys (with Shift held or not; None: either), the action they trigger,
/// whether holding them repeats it, and the help's words for them (None:
/// left out of the help).
struct Binding {
    keys: &'static [KeyName],
    shift: Option<bool>,
    action: Action,
    repeats: bool,
    help: Option<&'static str>,
}

const BINDINGS: &[Binding] = &[
    Binding {
        keys: &[KeyName::Named(NamedKey::Space), KeyName::Character(" ")],
        shift: None,
        action: Action::TogglePause,
        repeats: false,
        help: Some("Space pause"),
    },
    Binding {
        keys: &[KeyName::Named(NamedKey::ArrowRight)],
        shift: Some(false),
        action: Action::Seek(1.0),
        repeats: true,
        help: Some("Left/Right seek 1 s (with Shift 0.1 s)"),
    },
    Binding {
        keys: &[KeyName::Named(NamedKey::ArrowLeft)],
        shift: Some(false),
        action: Action::Seek(-1.0),
        repeats: true,
        help: None,
    },
    Binding {
        keys: &[KeyName::Named(NamedKey::ArrowRight)],
        shift: Some(true),
        action: Action::Seek(0.1),
        repeats: true,
        help: None,
    },
    Binding {
        keys: &[KeyName::Named(NamedKey::ArrowLeft)],
        shift: Some(true),
        action: Action::Seek(-0.1),
        repeats: true,
        help: None,
    },
    Binding {
        keys: &[KeyName::Character(".")],
        shift: None,
        action: Action::Step(1),
        repeats: true,
        help: Some("comma/period step a frame back/forward (paused)"),
    },
    Binding { keys: &[KeyName::Character(",")], shift: None, action: Action::Step(-1), repeats: true, help: None },
    Binding {
        keys: &[KeyName::Character("[")],
        shift: None,
        action: Action::Slower,
        repeats: false,
        help: Some("[ ] speed ÷2 ×2"),
    },
    Binding { keys: &[KeyName::Character("]")], shift: None, action: Action::Faster, repeats: false, help: None },
    Binding {
        keys: &[KeyName::Character("\\"), KeyName::Character("b")],
        shift: None,
        action: Action::Reverse,
        repeats: false,
        help: Some("B reverse"),
    },
    Binding {
        keys: &[KeyName::Character("c")],
        shift: None,
        action: Action::ToggleConverging,
        repeats: false,
        help: Some("C converge (while paused)"),
    },
    Binding {
        keys: &[KeyName::Character("r"), KeyName::Named(NamedKey::Home)],
        shift: None,
        action: Action::Restart,
        repeats: false,
        help: Some("R restart"),
    },
    Binding {
        keys: &[KeyName::Character("a")],
        shift: None,
        action: Action::ToggleAntialiasing,
        repeats: false,
        help: Some("A antialiasing"),
    },
    Binding {
        keys: &[KeyName::Character("m")],
        shift: None,
        action: Action::ToggleAntialiasingMode,
        repeats: false,
        help: Some("M adaptive antialiasing"),
    },
    Binding {
        keys: &[KeyName::Character("d")],
        shift: None,
        action: Action::ToggleAntialiasingDebug,
        repeats: false,
        help: Some("D show where it traces all nine"),
    },
    Binding {
        keys: &[KeyName::Character("t")],
        shift: None,
        action: Action::ToggleBudget,
        repeats: false,
        help: Some("T frame budget on/off"),
    },
    Binding {
        keys: &[KeyName::Named(NamedKey::ArrowUp), KeyName::Character("+"), KeyName::Character("=")],
        shift: None,
        action: Action::DepthUp,
        repeats: true,
        help: Some("Up/Down depth"),
    },
    Binding {
        keys: &[KeyName::Named(NamedKey::ArrowDown), KeyName::Character("-")],
        shift: None,
        action: Action::DepthDown,
        repeats: true,
        help: None,
    },
    Binding {
        keys: &[KeyName::Character("s")],
        shift: None,
        action: Action::Screenshot,
        repeats: false,
        help: Some("S screenshot"),
    },
    Binding {
        keys: &[KeyName::Character("p")],
        shift: None,
        action: Action::TogglePanel,
        repeats: false,
        help: Some("P options panel"),
    },
    Binding {
        keys: &[KeyName::Character("h"), KeyName::Named(NamedKey::F1)],
        shift: None,
        action: Action::ToggleHelp,
        repeats: false,
        help: Some("H help"),
    },
    Binding {
        keys: &[KeyName::Character("f"), KeyName::Named(NamedKey::F11)],
        shift: None,
        action: Action::ToggleFullscreen,
        repeats: false,
        help: Some("F fullscreen"),
    },
    Binding {
        keys: &[KeyName::Named(NamedKey::Escape)],
        shift: None,
        action: Action::Quit,
        repeats: false,
        help: Some("Esc quit"),
    },
    Binding { keys: &[KeyName::Character("l")], shift: None, action: Action::LoseDevice, repeats: false, help: None },
];

/// The action of a pressed key with `modifiers` held; `repeat` is true for
/// the presses a held key repeats, which only some actions follow.
/// `DEPTH` one step up or down (`delta` ±1), within its range in the
/// option table.
pub fn depth_step(depth: u32, delta: i64) -> u32 {
    let (min, max) = crate::config::integer_range("DEPTH");
    (i64::from(depth) + delta).clamp(min, max) as u32
}

pub fn action_for(key: &Key, modifiers: ModifiersState, repeat: bool) -> Option<Action> {
    let matches = |name: &KeyName| match (name, key) {
        (KeyName::Named(named), Key::Named(pressed)) => named == pressed,
        (KeyName::Character(text), Key::Character(pressed)) => pressed.to_lowercase() == *text,
        _ => false,
    };
    let shift = modifiers.shift_key();
    let binding = BINDINGS
        .iter()
        .find(|binding| binding.keys.iter().any(matches) && binding.shift.is_none_or(|wanted| wanted == shift))?;
    if repeat && !binding.repeats {
        return None;
    }
    let test_keys = std::env::var_os("SPHERES_TEST_KEYS").is_some_and(|value| value == "1");
    if binding.action == Action::LoseDevice && !test_keys {
        return None;
    }
    Some(binding.action)
}

/// The keys in words, for `--help` and the title bar.
pub fn key_help() -> String {
    key_help_lines().join(", ")
}

/// One line per documented key, for the help overlay.
pub fn key_help_lines() -> Vec<&'static str> {
    BINDINGS.iter().filter_map(|binding| binding.help).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_map_to_their_actions_in_either_case() {
        let none = ModifiersState::empty();
        assert_eq!(action_for(&Key::Character("A".into()), none, false), Some(Action::ToggleAntialiasing));
        assert_eq!(action_for(&Key::Character("a".into()), none, false), Some(Action::ToggleAntialiasing));
        assert_eq!(action_for(&Key::Named(NamedKey::Space), none, false), Some(Action::TogglePause));
        assert_eq!(action_for(&Key::Character("q".into()), none, false), None);
    }

    #[test]
    fn only_depth_follows_a_held_key() {
        let none = ModifiersState::empty();
        assert_eq!(action_for(&Key::Named(NamedKey::ArrowUp), none, true), Some(Action::DepthUp));
        assert_eq!(action_for(&Key::Character("a".into()), none, true), None);
    }

    #[test]
    fn shift_makes_the_seek_finer() {
        let right = Key::Named(NamedKey::ArrowRight);
        assert_eq!(action_for(&right, ModifiersState::empty(), false), Some(Action::Seek(1.0)));
        assert_eq!(action_for(&right, ModifiersState::SHIFT, false), Some(Action::Seek(0.1)));
        assert_eq!(action_for(&Key::Named(NamedKey::ArrowLeft), ModifiersState::SHIFT, true), Some(Action::Seek(-0.1)));
    }

    #[test]
    fn the_help_names_every_documented_key() {
        assert_eq!(
            key_help(),
            "Space pause, Left/Right seek 1 s (with Shift 0.1 s), comma/period step a frame back/forward (paused), \
             [ ] speed ÷2 ×2, B reverse, \
             C converge (while paused), R restart, A antialiasing, M adaptive antialiasing, \
             D show where it traces all nine, T frame budget on/off, Up/Down depth, S screenshot, P options panel, H help, F fullscreen, Esc quit"
        );
    }
}
