//! Live edits: noticing that a watched file (the config, a `--shader` file)
//! changed, and re-reading the options when the config did.
//!
//! The watched files are small, so reading one every [`POLL_INTERVAL`] costs
//! nothing, needs no file-system notification support, and notices every
//! save within a second, editors that replace the file instead of writing it
//! included. A broken config edit is reported and the last good options stay
//! in force until the file is fixed.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use super::{load, ConfigError, Options};

/// How often a watched file is read.
pub const POLL_INTERVAL: Duration = Duration::from_millis(250);

/// How soon a changed file is read again, and taken only if it reads the
/// same: a save that truncates the file and then writes it can be caught
/// in between, empty or half written (it was, under load: an empty config
/// is every default).
pub const SETTLE_INTERVAL: Duration = Duration::from_millis(40);

/// One watched file.
#[derive(Debug)]
pub struct FileWatcher {
    path: PathBuf,
    /// The contents when last reported (None: missing or unreadable).
    last_contents: Option<String>,
    /// New contents read once, waiting for a second read to agree.
    settling: Option<Option<String>>,
    next_poll: Instant,
}

impl FileWatcher {
    /// Starts watching; the file's current contents are the baseline.
    pub fn new(path: PathBuf) -> Self {
        let last_contents = std::fs::read_to_string(&path).ok();
        Self { path, last_contents, settling: None, next_poll: Instant::now() + POLL_INTERVAL }
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The new contents when it is time to look and the file changed and
    /// read the same twice, [`SETTLE_INTERVAL`] apart (`Some(None)`: it
    /// disappeared or became unreadable).
    pub fn poll(&mut self, now: Instant) -> Option<Option<String>> {
        if now < self.next_poll {
            return None;
        }
        let contents = std::fs::read_to_string(&self.path).ok();
        if contents == self.last_contents {
            self.settling = None;
            self.next_poll = now + POLL_INTERVAL;
            return None;
        }
        if self.settling.as_ref() != Some(&contents) {
            self.settling = Some(contents);
            self.next_poll = now + SETTLE_INTERVAL;
            return None;
        }
        self.settling = None;
        self.next_poll = now + POLL_INTERVAL;
        self.last_contents = contents.clone();
        Some(contents)
    }
}

/// What a poll of the config found.
#[derive(Debug, Clone, PartialEq)]
pub enum ConfigChange {
    /// The file changed and reads cleanly: these options apply now.
    Applied(Options),
    /// The file changed and is refused; the last good options stay.
    Refused(ConfigError),
}

/// Watches one config file plus the `--set` overrides layered over it.
#[derive(Debug)]
pub struct ConfigWatcher {
    file: FileWatcher,
    overrides: Vec<String>,
}

impl ConfigWatcher {
    /// Starts watching; the file's current contents are the baseline.
    pub fn new(path: PathBuf, overrides: Vec<String>) -> Self {
        Self { file: FileWatcher::new(path), overrides }
    }

    pub fn path(&self) -> &Path {
        self.file.path()
    }

    /// Re-reads the options when it is time to and the file changed.
    pub fn poll(&mut self, now: Instant) -> Option<ConfigChange> {
        self.file.poll(now)?;
        Some(match load(Some(self.file.path()), &self.overrides) {
            Ok(options) => ConfigChange::Applied(options),
            Err(error) => ConfigChange::Refused(error),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn applies_good_edits_and_refuses_broken_ones() {
        let scratch = tempfile::tempdir().unwrap();
        let path = scratch.path().join("spheres.toml");
        std::fs::write(&path, "DEPTH = 3\n").unwrap();
        let mut watcher = ConfigWatcher::new(path.clone(), vec!["ANTIALIASING_ENABLED=false".into()]);
        let start = Instant::now();
        let mut step = 0;
        let mut later = || {
            step += 1;
            start + POLL_INTERVAL * (2 * step)
        };
        assert_eq!(watcher.poll(later()), None, "unchanged");

        std::fs::write(&path, "").unwrap();
        assert_eq!(watcher.poll(later()), None, "a change waits for a second read");
        std::fs::write(&path, "DEPTH = 5\n").unwrap();
        assert_eq!(watcher.poll(later()), None, "the truncated file was not taken; the new one waits too");
        let Some(ConfigChange::Applied(options)) = watcher.poll(later()) else { panic!("a good edit applies") };
        assert_eq!(options.depth, 5);
        assert!(!options.antialiasing_enabled, "the --set overrides stay on top");

        std::fs::write(&path, "DEPTH = 0\n").unwrap();
        assert_eq!(watcher.poll(later()), None);
        let Some(ConfigChange::Refused(error)) = watcher.poll(later()) else { panic!("a broken edit is refused") };
        assert!(error.to_string().ends_with(&crate::config::refusal_of("DEPTH=0").unwrap()), "{error}");
        assert_eq!(watcher.poll(later()), None, "reported once, not on every poll");

        std::fs::write(&path, "DEPTH = 4\n").unwrap();
        assert_eq!(watcher.poll(later()), None);
        assert!(matches!(watcher.poll(later()), Some(ConfigChange::Applied(options)) if options.depth == 4));
    }
}
