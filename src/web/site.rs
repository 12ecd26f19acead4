//! The page as a static site: the files of `web/`, the assembled shader and
//! `site.json`, which tells the page what the options are (kinds, ranges,
//! defaults, help, who reads each) and the GPU interface it drives. Nothing
//! needs a server's logic: `spheres export-web` writes these files into a
//! folder for any file server, and `spheres serve` answers with the same
//! files, made by the same function ([`site_file`]).
//!
//! The files come from the copies built into the binary, so that an
//! installed `spheres` needs no checkout; or, with `--root`, from a
//! checkout's `web/` and `shaders/raytracer/`, read again on every request
//! so that an edit shows on reload.

use std::path::{Path, PathBuf};

use crate::config::{describe_kind, fov_limits, OptionSpec, Options, Reach, ValueKind, OPTION_SPECS};
use crate::render::forms::pass::ModuleKind;
use crate::render::shader::parts::{concatenate, RAYTRACER_PARTS, RAYTRACER_PATH};
use crate::render::shader::source::{WgslSource, CPU_ADAPTER};
use crate::render::{ANIMATION_PERIOD, FRAME_FORMAT};

use super::decisions::{constant_values, decisions};
use super::gpu_interface::page_interface;
use super::query::{TRACKER_KEYS, TRACKER_PREFIX};

/// The page's own files in `web/`, embedded at build time (a test holds
/// them to the files on disk).
pub const PAGE_FILES: [(&str, &str); 5] = [
    ("index.html", include_str!("../../web/index.html")),
    ("spheres.js", include_str!("../../web/spheres.js")),
    ("options.js", include_str!("../../web/options.js")),
    ("panel.js", include_str!("../../web/panel.js")),
    ("mouse.js", include_str!("../../web/mouse.js")),
];

/// The raytracer's parts as one module, as the page loads it.
pub const SHADER_FILE: &str = "raytracer.wgsl";
/// The option table and the GPU interface, as the page loads them.
pub const DESCRIPTION_FILE: &str = "site.json";

/// Every file of the site, the page first.
pub fn site_file_names() -> Vec<&'static str> {
    PAGE_FILES.iter().map(|(name, _)| *name).chain([SHADER_FILE, DESCRIPTION_FILE]).collect()
}

/// Where the page's files come from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SiteSource {
    /// The copies built into the binary.
    Embedded,
    /// A checkout's `web/` and `shaders/raytracer/`, read on every request.
    Checkout(PathBuf),
}

impl SiteSource {
    /// A checkout's files, once it is known to hold the page and the shader.
    pub fn checkout(root: &Path) -> Result<Self, SiteError> {
        if !root.join("web/index.html").is_file() || !root.join(RAYTRACER_PATH).is_dir() {
            return Err(SiteError::NoCheckout(root.display().to_string()));
        }
        Ok(Self::Checkout(root.to_path_buf()))
    }

    /// Where they come from, in words.
    pub fn describe(&self) -> String {
        match self {
            SiteSource::Checkout(root) => format!("the checkout {}", root.display()),
            SiteSource::Embedded => "the copies built into this binary".to_string(),
        }
    }
}

/// Why the site cannot be made or written.
#[derive(Debug, thiserror::Error)]
pub enum SiteError {
    #[error("{0} holds no web/index.html and shaders/raytracer/: name a checkout of this project with --root, or leave --root out to use the page built into the binary")]
    NoCheckout(String),
    #[error("cannot read {path}: {error}")]
    Unreadable { path: String, error: std::io::Error },
    #[error("{dir} already holds files that are not the site's ({}); name an empty or new folder, or one an earlier export-web wrote", strangers.join(", "))]
    NotEmpty { dir: String, strangers: Vec<String> },
    #[error("cannot write {path}: {error}")]
    Unwritable { path: String, error: std::io::Error },
    #[error("the checkout's shader does not pass its check:\n{0}")]
    BrokenShader(String),
}

/// One file of the site.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SiteFile {
    pub name: &'static str,
    pub bytes: Vec<u8>,
}

/// The site's file called `name` (`None` when the site has none such).
pub fn site_file(source: &SiteSource, name: &str) -> Result<Option<SiteFile>, SiteError> {
    let Some(name) = site_file_names().into_iter().find(|candidate| *candidate == name) else {
        return Ok(None);
    };
    let read = |path: PathBuf| {
        std::fs::read_to_string(&path)
            .map_err(|error| SiteError::Unreadable { path: path.display().to_string(), error })
    };
    let text = match (name, source) {
        (DESCRIPTION_FILE, _) => description().to_string(),
        (SHADER_FILE, SiteSource::Embedded) => page_module(&WgslSource::embedded()),
        (SHADER_FILE, SiteSource::Checkout(root)) => {
            let parts: Vec<String> =
                RAYTRACER_PARTS.iter().map(|part| read(root.join(part.path()))).collect::<Result<_, _>>()?;
            // Checked, as a --shader file is: an edit that breaks the shader
            // shows as the checker's message, not as a blank page.
            let code = concatenate(parts.iter().map(String::as_str));
            let source = WgslSource::from_code(&root.join(RAYTRACER_PATH).display().to_string(), code)
                .map_err(|error| SiteError::BrokenShader(error.to_string()))?;
            page_module(&source)
        }
        (page, SiteSource::Embedded) => {
            PAGE_FILES.iter().find(|(file, _)| *file == page).map(|(_, text)| text.to_string()).unwrap_or_default()
        }
        (page, SiteSource::Checkout(root)) => read(root.join("web").join(page))?,
    };
    Ok(Some(SiteFile { name, bytes: text.into_bytes() }))
}

/// The raytracer as the page compiles it: the code with its bindings'
/// declarations, its compute entry points writing the page's 8-bit frame.
fn page_module(source: &WgslSource) -> String {
    source.module_code(ModuleKind::Raytracer, FRAME_FORMAT)
}

/// Every file of the site.
pub fn site_files(source: &SiteSource) -> Result<Vec<SiteFile>, SiteError> {
    site_file_names()
        .into_iter()
        .map(|name| site_file(source, name).map(|file| file.expect("a name of the site")))
        .collect()
}

/// Writes the site into `dir` (made when missing) and returns its files.
/// A folder holding anything but the site's files is refused, so that an
/// export never overwrites someone's `index.html`; one an earlier export
/// wrote is brought up to date.
pub fn export(dir: &Path, source: &SiteSource) -> Result<Vec<SiteFile>, SiteError> {
    let shown = dir.display().to_string();
    let files = site_files(source)?;
    if dir.exists() {
        let entries = std::fs::read_dir(dir).map_err(|error| SiteError::Unreadable { path: shown.clone(), error })?;
        let names = site_file_names();
        let mut strangers: Vec<String> = entries
            .filter_map(Result::ok)
            .map(|entry| entry.file_name().to_string_lossy().into_owned())
            .filter(|name| !names.contains(&name.as_str()))
            .collect();
        if !strangers.is_empty() {
            strangers.sort();
            return Err(SiteError::NotEmpty { dir: shown, strangers });
        }
    }
    std::fs::create_dir_all(dir).map_err(|error| SiteError::Unwritable { path: shown.clone(), error })?;
    for file in &files {
        let path = dir.join(file.name);
        std::fs::write(&path, &file.bytes)
            .map_err(|error| SiteError::Unwritable { path: path.display().to_string(), error })?;
    }
    Ok(files)
}

/// `site.json`: everything the page must agree on with the native app,
/// written out from the one option table and the GPU interface.
pub fn description() -> serde_json::Value {
    let keys: Vec<&str> = OPTION_SPECS.iter().map(|spec| spec.key).collect();
    // Pipeline constants that are no config key (the tests' switches), at
    // their defaults.
    let internal: serde_json::Map<String, serde_json::Value> = Options::default()
        .pipeline_constants()
        .into_iter()
        .filter(|(name, _)| !keys.contains(name))
        .map(|(name, value)| (name.to_string(), serde_json::Value::from(value)))
        .collect();
    serde_json::json!({
        "generator": format!("spheres {} export-web", env!("CARGO_PKG_VERSION")),
        "options": OPTION_SPECS.iter().map(option_description).collect::<Vec<_>>(),
        "internalConstants": internal,
        "cpuAdapterConstant": CPU_ADAPTER,
        "fovLimits": [fov_limits().0, fov_limits().1],
        "trackerParameters": { "prefix": TRACKER_PREFIX, "keys": TRACKER_KEYS },
        "animationPeriod": ANIMATION_PERIOD,
        "interface": page_interface(),
        "decisions": decisions(),
    })
}

/// One option as `site.json` lists it.
fn option_description(spec: &OptionSpec) -> serde_json::Value {
    let (kind, min, max, choices) = match spec.kind {
        ValueKind::Boolean => ("boolean", None, None, None),
        ValueKind::Integer { min, max } => ("integer", Some(min as f64), Some(max as f64), None),
        ValueKind::Number { min, max } => ("number", Some(min), Some(max), None),
        ValueKind::Choice(choices) => ("choice", None, None, Some(choices)),
    };
    let default: toml::Value = toml::from_str::<toml::Table>(&format!("v = {}", spec.default))
        .ok()
        .and_then(|mut table| table.remove("v"))
        .expect("the table's defaults are TOML values (tested)");
    serde_json::json!({
        "key": spec.key,
        "kind": kind,
        "min": min,
        "max": max,
        "choices": choices,
        "default": serde_json::to_value(&default).expect("a TOML scalar is JSON"),
        "allowed": describe_kind(spec.kind),
        "help": spec.help,
        "constantValues": constant_values(spec),
        "reach": match spec.reach {
            Reach::Constant => "constant",
            Reach::Uniform => "uniform",
            Reach::Host => "host",
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_embedded_page_is_the_files_on_disk() {
        let web = Path::new(env!("CARGO_MANIFEST_DIR")).join("web");
        let mut on_disk: Vec<String> =
            std::fs::read_dir(&web).unwrap().map(|entry| entry.unwrap().file_name().to_string_lossy().into()).collect();
        on_disk.sort();
        let mut embedded: Vec<String> = PAGE_FILES.iter().map(|(name, _)| name.to_string()).collect();
        embedded.sort();
        assert_eq!(on_disk, embedded, "every file of web/ is embedded");
        let checkout = SiteSource::checkout(Path::new(env!("CARGO_MANIFEST_DIR"))).unwrap();
        assert_eq!(site_files(&SiteSource::Embedded).unwrap(), site_files(&checkout).unwrap());
    }

    #[test]
    fn the_description_lists_every_option_with_its_default() {
        let description = description();
        let options = description["options"].as_array().unwrap();
        assert_eq!(options.len(), OPTION_SPECS.len());
        let depth = options.iter().find(|option| option["key"] == "DEPTH").unwrap();
        assert_eq!(depth["default"], 3);
        assert_eq!(depth["allowed"], "a whole number from 1 to 16");
        let mode = options.iter().find(|option| option["key"] == "ANTIALIASING_MODE").unwrap();
        assert_eq!(mode["default"], "grid");
        assert_eq!(description["internalConstants"]["SHADOW_RAYS_TEST_WALLS"], 0.0);
    }

    #[test]
    fn an_export_refuses_a_folder_of_other_files_and_updates_its_own() {
        let scratch = tempfile::tempdir().unwrap();
        let dir = scratch.path().join("site");
        let written = export(&dir, &SiteSource::Embedded).unwrap();
        assert_eq!(written.len(), site_file_names().len());
        export(&dir, &SiteSource::Embedded).expect("an earlier export is brought up to date");
        std::fs::write(dir.join("notes.txt"), "mine").unwrap();
        let error = export(&dir, &SiteSource::Embedded).unwrap_err().to_string();
        assert!(error.contains("notes.txt") && error.contains("empty or new folder"), "{error}");
        assert_eq!(std::fs::read_to_string(dir.join("notes.txt")).unwrap(), "mine", "nothing lost");
        let error = SiteSource::checkout(Path::new("/nonexistent")).unwrap_err().to_string();
        assert!(error.contains("--root"), "{error}");
    }
}
