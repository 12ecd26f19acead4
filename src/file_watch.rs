//! Noticing that a file changed, by reading and comparing it.
//!
//! The watched files (a config, a shader) are small, so reading one every
//! [`POLL_INTERVAL`] costs nothing, needs no file-system notification
//! support, and notices every save within a second, editors that replace
//! the file instead of writing it included.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// How often a watched file is read.
pub const POLL_INTERVAL: Duration = Duration::from_millis(250);

/// One watched file.
#[derive(Debug)]
pub struct FileWatcher {
    path: PathBuf,
    /// The contents when last read (None: missing or unreadable).
    last_contents: Option<String>,
    next_poll: Instant,
}

impl FileWatcher {
    /// Starts watching; the file's current contents are the baseline.
    pub fn new(path: PathBuf) -> Self {
        let last_contents = std::fs::read_to_string(&path).ok();
        Self { path, last_contents, next_poll: Instant::now() + POLL_INTERVAL }
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The new contents when it is time to look and the file changed
    /// (`Some(None)`: it disappeared or became unreadable).
    pub fn poll(&mut self, now: Instant) -> Option<Option<String>> {
        if now < self.next_poll {
            return None;
        }
        self.next_poll = now + POLL_INTERVAL;
        let contents = std::fs::read_to_string(&self.path).ok();
        if contents == self.last_contents {
            return None;
        }
        self.last_contents = contents.clone();
        Some(contents)
    }
}
