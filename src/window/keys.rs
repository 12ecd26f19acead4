//! The window's keys: one table of bindings, from which both the handling
//! and the help text (`--help`, the title bar) are made.

use winit::keyboard::{Key, NamedKey};

/// What a key asks the window to do.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Action {
    TogglePause,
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

/// Keys, the action they trigger, whether holding them repeats it, and the
/// help's words for them (None: left out of the help).
struct Binding {
    keys: &'static [KeyName],
    action: Action,
    repeats: bool,
    help: Option<&'static str>,
}

const BINDINGS: &[Binding] = &[
    Binding {
        keys: &[KeyName::Named(NamedKey::Space), KeyName::Character(" ")],
        action: Action::TogglePause,
        repeats: false,
        help: Some("Space pause"),
    },
    Binding {
        keys: &[KeyName::Character("c")],
        action: Action::ToggleConverging,
        repeats: false,
        help: Some("C converge (while paused)"),
    },
    Binding { keys: &[KeyName::Character("r")], action: Action::Restart, repeats: false, help: Some("R restart") },
    Binding {
        keys: &[KeyName::Character("a")],
        action: Action::ToggleAntialiasing,
        repeats: false,
        help: Some("A antialiasing"),
    },
    Binding {
        keys: &[KeyName::Character("m")],
        action: Action::ToggleAntialiasingMode,
        repeats: false,
        help: Some("M adaptive antialiasing"),
    },
    Binding {
        keys: &[KeyName::Character("d")],
        action: Action::ToggleAntialiasingDebug,
        repeats: false,
        help: Some("D show where it traces all nine"),
    },
    Binding {
        keys: &[KeyName::Named(NamedKey::ArrowUp), KeyName::Character("+"), KeyName::Character("=")],
        action: Action::DepthUp,
        repeats: true,
        help: Some("Up/Down depth"),
    },
    Binding {
        keys: &[KeyName::Named(NamedKey::ArrowDown), KeyName::Character("-")],
        action: Action::DepthDown,
        repeats: true,
        help: None,
    },
    Binding { keys: &[KeyName::Character("s")], action: Action::Screenshot, repeats: false, help: Some("S screenshot") },
    Binding {
        keys: &[KeyName::Character("f"), KeyName::Named(NamedKey::F11)],
        action: Action::ToggleFullscreen,
        repeats: false,
        help: Some("F fullscreen"),
    },
    Binding { keys: &[KeyName::Named(NamedKey::Escape)], action: Action::Quit, repeats: false, help: Some("Esc quit") },
    Binding { keys: &[KeyName::Character("l")], action: Action::LoseDevice, repeats: false, help: None },
];

/// The action of a pressed key; `repeat` is true for the presses a held key
/// repeats, which only some actions follow.
pub fn action_for(key: &Key, repeat: bool) -> Option<Action> {
    let matches = |name: &KeyName| match (name, key) {
        (KeyName::Named(named), Key::Named(pressed)) => named == pressed,
        (KeyName::Character(text), Key::Character(pressed)) => pressed.to_lowercase() == *text,
        _ => false,
    };
    let binding = BINDINGS.iter().find(|binding| binding.keys.iter().any(matches))?;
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
    BINDINGS.iter().filter_map(|binding| binding.help).collect::<Vec<_>>().join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_map_to_their_actions_in_either_case() {
        assert_eq!(action_for(&Key::Character("A".into()), false), Some(Action::ToggleAntialiasing));
        assert_eq!(action_for(&Key::Character("a".into()), false), Some(Action::ToggleAntialiasing));
        assert_eq!(action_for(&Key::Named(NamedKey::Space), false), Some(Action::TogglePause));
        assert_eq!(action_for(&Key::Character("q".into()), false), None);
    }

    #[test]
    fn only_depth_follows_a_held_key() {
        assert_eq!(action_for(&Key::Named(NamedKey::ArrowUp), true), Some(Action::DepthUp));
        assert_eq!(action_for(&Key::Character("a".into()), true), None);
    }

    #[test]
    fn the_help_names_every_documented_key() {
        assert_eq!(
            key_help(),
            "Space pause, C converge (while paused), R restart, A antialiasing, M adaptive antialiasing, \
             D show where it traces all nine, Up/Down depth, S screenshot, F fullscreen, Esc quit"
        );
    }
}
