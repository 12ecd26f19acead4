//! The option table in words: the commented example config, the key list of
//! `--help` and the README's table of keys, all made from [`OPTION_SPECS`].

use super::{format_number, ValueKind, OPTION_SPECS};

/// The allowed values of a kind in words, for messages and help.
pub fn describe_kind(kind: ValueKind) -> String {
    match kind {
        ValueKind::Boolean => "true or false".to_string(),
        ValueKind::Integer { min, max } => format!("a whole number from {min} to {max}"),
        ValueKind::Number { min, max } => {
            format!("a number from {} to {}", format_number(min), format_number(max))
        }
        ValueKind::Choice(choices) => {
            let quoted: Vec<String> = choices.iter().map(|choice| format!("\"{choice}\"")).collect();
            format!("one of {}", quoted.join(", "))
        }
    }
}

/// The commented example config shipped as `spheres.example.toml`: every key
/// with its default, its range and what it does.
pub fn example_config() -> String {
    let mut text = String::from(
        "# Bouncing spheres: example config.\n\
         # Copy it to spheres.toml in the working directory, or pass --config FILE.\n\
         # Every key is optional; the values below are the original shader's.\n\
         # A single value can also be set on the command line: --set DEPTH=5\n",
    );
    for spec in OPTION_SPECS {
        text.push_str(&format!(
            "\n# {}.\n# Allowed: {}.\n{} = {}\n",
            spec.help,
            describe_kind(spec.kind),
            spec.key,
            spec.default
        ));
    }
    text
}

/// The keys with their defaults, ranges and help, for `--help`.
pub fn help_text() -> String {
    let mut text = String::from("Config keys (for --set and the config file):\n");
    for spec in OPTION_SPECS {
        text.push_str(&format!(
            "  {:<24} default {:<6} {}; {}\n",
            spec.key,
            spec.default,
            describe_kind(spec.kind),
            spec.help
        ));
    }
    text
}

/// The README's table of keys (`spheres example-config --markdown`); a test
/// checks that the README holds exactly this.
pub fn markdown_table() -> String {
    let mut text = String::from("| key | default | allowed | meaning |\n| --- | --- | --- | --- |\n");
    for spec in OPTION_SPECS {
        text.push_str(&format!(
            "| `{}` | `{}` | {} | {} |\n",
            spec.key,
            spec.default,
            describe_kind(spec.kind),
            spec.help.replace('|', "\\|")
        ));
    }
    text
}
