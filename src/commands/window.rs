//! `spheres` and `spheres window`: the demo window, watching the config
//! file and the `--shader` file it was started with.

use super::options::OptionSources;
use crate::config::watch::ConfigWatcher;
use crate::config::DEFAULT_FRAME_SIZE;
use crate::window::{self, WindowSetup};

/// Opens the window at `size` logical pixels (the original page's canvas
/// when `None`) and runs it until it is closed.
pub fn run(sources: &OptionSources, size: Option<(u32, u32)>) -> anyhow::Result<()> {
    window::run(WindowSetup {
        options: sources.options()?,
        size: size.unwrap_or(DEFAULT_FRAME_SIZE),
        watch: sources.watched_config().map(|path| ConfigWatcher::new(path, sources.set.clone())),
        shader: sources.shader()?,
        shader_file: sources.shader.clone(),
    })
}
