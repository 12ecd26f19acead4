//! Where a command's options and shader come from: a config file, `--set`
//! overrides and a `--shader` file, as every command that renders takes
//! them.

use std::path::PathBuf;

use crate::config::{self, Options};
use crate::render::WgslSource;

/// The command line's choices of options and shader.
#[derive(Debug, Clone, Default)]
pub struct OptionSources {
    /// The TOML file (default: `spheres.toml` in the working directory,
    /// when present).
    pub config: Option<PathBuf>,
    /// `--set KEY=VALUE` overrides, in order.
    pub set: Vec<String>,
    /// A WGSL file instead of the built-in shader.
    pub shader: Option<PathBuf>,
}

impl OptionSources {
    /// The options they make, checked.
    pub fn options(&self) -> anyhow::Result<Options> {
        Ok(config::load(self.config.as_deref(), &self.set)?)
    }

    /// The shader: the file given, checked by naga, or the built-in one.
    pub fn shader(&self) -> anyhow::Result<WgslSource> {
        Ok(match &self.shader {
            Some(path) => WgslSource::from_file(path)?,
            None => WgslSource::embedded(),
        })
    }

    /// Whether they name nothing: the seed's options and the built-in
    /// shader (a spheres.toml in the working directory aside).
    pub fn named_nothing(&self) -> bool {
        self.config.is_none() && self.set.is_empty() && self.shader.is_none()
    }

    /// The config file a window watches: the one named, or `spheres.toml`
    /// where it exists. Saving it applies the edit.
    pub fn watched_config(&self) -> Option<PathBuf> {
        match &self.config {
            Some(path) => Some(path.clone()),
            None => Some(PathBuf::from(config::DEFAULT_CONFIG_FILE)).filter(|path| path.exists()),
        }
    }
}
