//! What each `spheres` command does, given its parsed arguments: the
//! command line's work, kept in the library so that tests can call it.
//! `main.rs` only parses the arguments and calls these.
//!
//! The top floor: may import everything else. Errors here are `anyhow`,
//! for a person to read; the floors below return typed errors.

pub mod bench;
pub mod options;
pub mod record;
pub mod render;
pub mod web;
pub mod window;

/// A progress bar on stderr with an estimate of the time left.
pub(crate) fn progress_bar(length: u64, message: &str) -> indicatif::ProgressBar {
    let style = indicatif::ProgressStyle::with_template(&format!(
        "{{bar:40}} {message} ({{elapsed}} so far, about {{eta}} left)"
    ))
    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
    indicatif::ProgressBar::new(length).with_style(style)
}

/// Says on stderr that `render` and `record` draw the options as set: the
/// frame budget chooses points only in the window and `bench` (the point
/// it chose is in the other keys of a screenshot's command).
fn note_budget_not_applied(options: &crate::config::Options, command: &str) {
    if options.frame_budget_ms > 0.0 {
        eprintln!(
            "note: FRAME_BUDGET_MS = {} applies to the window and bench; {command} draws the other keys as set",
            options.frame_budget_ms
        );
    }
}

/// Says on stderr that "auto" could not time the passes and the fragment
/// pass traces: the window shows the same in its title.
fn note_pass_fallback(choice: &crate::render::PassChoice) {
    if choice.fell_back {
        eprintln!("note: {}", choice.reason);
    }
}

/// Writes `text` to stdout. A reader that stops early (`| head`) closed the
/// pipe on purpose: that ends the output quietly, as it does for other
/// tools; any other failure is reported.
pub fn print_text(text: &str) -> anyhow::Result<()> {
    use std::io::Write as _;
    let mut stdout = std::io::stdout().lock();
    match stdout.write_all(text.as_bytes()).and_then(|()| stdout.flush()) {
        Err(error) if error.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(anyhow::Error::new(error).context("cannot write to stdout"))
        }
        _ => Ok(()),
    }
}
