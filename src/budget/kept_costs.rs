//! Where this adapter's measured costs ([`Calibration`]) are kept between
//! starts: one file per adapter and build in the cache folder
//! (`$SPHERES_CACHE_DIR`, else `$XDG_CACHE_HOME/spheres`, else
//! `~/.cache/spheres`), `costs-<hash>.csv`, holding a calibration per frame
//! size. A start finds the one of its size, or of the nearest size within
//! [`NEAREST_SIZE_FACTOR`] in pixels (what a traced pixel costs does not
//! depend on the size; the live fit learns what else differs); a file of
//! another adapter or build is never read, since a new driver or shader
//! changes every cost.

use std::path::{Path, PathBuf};

use super::calibration::{pixels, Calibration};

/// A kept calibration serves frames of up to this factor more or fewer
/// pixels.
pub const NEAREST_SIZE_FACTOR: f64 = 4.0;

/// What the costs belong to: the adapter (name, backend, driver) and the
/// build (version and the shader's text).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CostKey {
    pub adapter: String,
    pub build: String,
}

impl CostKey {
    /// The key of `adapter` (as `Gpu::adapter_description` writes it)
    /// drawing `shader_code` with this build.
    pub fn new(adapter: &str, shader_code: &str) -> Self {
        let build = format!("spheres {}, shader {:016x}", env!("CARGO_PKG_VERSION"), fnv1a(shader_code.as_bytes()));
        Self { adapter: adapter.to_string(), build }
    }

    fn file_name(&self) -> String {
        format!("costs-{:016x}.csv", fnv1a(format!("{}\n{}", self.adapter, self.build).as_bytes()))
    }

    fn provenance(&self) -> Vec<String> {
        vec![
            "The frame budget's costs measured on one adapter (src/budget/calibration.rs); delete to measure again."
                .to_string(),
            format!("adapter: {}", self.adapter),
            format!("build: {}", self.build),
        ]
    }
}

/// The 64-bit FNV-1a hash: stable across builds and platforms, unlike
/// the standard library's hasher, so a file name stays the same.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |hash, &byte| (hash ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3))
}

/// The cache folder the costs are kept in.
#[derive(Debug, Clone)]
pub struct KeptCosts {
    folder: Option<PathBuf>,
}

impl KeptCosts {
    /// The folder the environment names; none (nothing kept) where it
    /// names none.
    pub fn from_environment() -> Self {
        let variable = |name: &str| std::env::var_os(name).filter(|value| !value.is_empty()).map(PathBuf::from);
        let folder = variable("SPHERES_CACHE_DIR")
            .or_else(|| variable("XDG_CACHE_HOME").map(|cache| cache.join("spheres")))
            .or_else(|| variable("HOME").map(|home| home.join(".cache").join("spheres")));
        Self { folder }
    }

    /// Costs kept in `folder`.
    pub fn in_folder(folder: &Path) -> Self {
        Self { folder: Some(folder.to_path_buf()) }
    }

    /// The file of `key`, where there is a folder.
    pub fn path(&self, key: &CostKey) -> Option<PathBuf> {
        Some(self.folder.as_ref()?.join(key.file_name()))
    }

    /// Every calibration kept for `key`; none for a missing, foreign or
    /// broken file (a broken one is measured again and replaced).
    fn read(&self, key: &CostKey) -> Vec<Calibration> {
        let Some(text) = self.path(key).and_then(|path| std::fs::read_to_string(path).ok()) else { return Vec::new() };
        let ours = key.provenance().iter().skip(1).all(|line| text.lines().any(|kept| kept == format!("# {line}")));
        if !ours {
            return Vec::new();
        }
        Calibration::parse_all(&text).unwrap_or_default()
    }

    /// The calibration kept for `key` at `size` or the nearest size.
    pub fn load(&self, key: &CostKey, size: (u32, u32)) -> Option<Calibration> {
        let distance = |calibration: &Calibration| (pixels(calibration.size) / pixels(size)).ln().abs();
        self.read(key)
            .into_iter()
            .filter(|calibration| distance(calibration) <= NEAREST_SIZE_FACTOR.ln())
            .min_by(|a, b| distance(a).total_cmp(&distance(b)))
    }

    /// Keeps `calibration` for `key`, replacing the one of its size; the
    /// file written, or why not.
    pub fn save(&self, key: &CostKey, calibration: &Calibration) -> Result<PathBuf, String> {
        let path = self.path(key).ok_or("no cache folder: set SPHERES_CACHE_DIR, XDG_CACHE_HOME or HOME")?;
        let mut all: Vec<Calibration> =
            self.read(key).into_iter().filter(|kept| kept.size != calibration.size).collect();
        all.push(calibration.clone());
        let folder = path.parent().expect("a file in a folder");
        let failed = |error: std::io::Error| format!("cannot keep the measured costs in {}: {error}", path.display());
        std::fs::create_dir_all(folder).map_err(failed)?;
        // Written whole, then renamed over the old one: a reader never
        // sees half a file.
        let partial = path.with_extension("csv.partial");
        std::fs::write(&partial, Calibration::write_all(&all, &key.provenance())).map_err(failed)?;
        std::fs::rename(&partial, &path).map_err(failed)?;
        Ok(path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::budget::point::{Config, Samples};

    fn calibration(size: (u32, u32)) -> Calibration {
        let per_megapixel = [(Config { samples: Samples::One, depth: 1 }, vec![(1.0, 1.5)])].into_iter().collect();
        Calibration { size, fixed_ms: 1.0, scaled_ms: 0.5, per_megapixel }
    }

    #[test]
    fn costs_are_kept_per_adapter_build_and_size() {
        let folder = tempfile::tempdir().unwrap();
        let kept = KeptCosts::in_folder(folder.path());
        let key = CostKey::new("llvmpipe (Vulkan, llvmpipe Mesa)", "fn main() {}");
        assert_eq!(kept.load(&key, (1000, 563)), None, "nothing kept yet");
        kept.save(&key, &calibration((1000, 563))).unwrap();
        kept.save(&key, &calibration((3840, 2160))).unwrap();
        kept.save(&key, &Calibration { fixed_ms: 2.0, ..calibration((1000, 563)) }).unwrap();
        assert_eq!(kept.load(&key, (1000, 563)).unwrap().fixed_ms, 2.0, "replaced, not added");
        assert_eq!(kept.load(&key, (1200, 700)).unwrap().size, (1000, 563), "the nearest size");
        assert_eq!(kept.load(&key, (3000, 2000)).unwrap().size, (3840, 2160));
        assert_eq!(kept.load(&key, (200, 100)), None, "too far from any kept size");
        let other_build = CostKey::new(&key.adapter, "fn main() { }");
        let other_adapter = CostKey::new("NVIDIA H100", "fn main() {}");
        assert_eq!(kept.load(&other_build, (1000, 563)), None);
        assert_eq!(kept.load(&other_adapter, (1000, 563)), None);
    }

    #[test]
    fn a_broken_file_is_measured_again_and_replaced() {
        let folder = tempfile::tempdir().unwrap();
        let kept = KeptCosts::in_folder(folder.path());
        let key = CostKey::new("adapter", "shader");
        let path = kept.path(&key).unwrap();
        std::fs::write(&path, "not costs").unwrap();
        assert_eq!(kept.load(&key, (100, 100)), None);
        kept.save(&key, &calibration((100, 100))).unwrap();
        assert_eq!(kept.load(&key, (100, 100)), Some(calibration((100, 100))));
    }

    #[test]
    fn an_unwritable_folder_says_where_and_why() {
        let folder = tempfile::tempdir().unwrap();
        let file = folder.path().join("a file");
        std::fs::write(&file, "").unwrap();
        let error = KeptCosts::in_folder(&file).save(&CostKey::new("a", "b"), &calibration((1, 1))).unwrap_err();
        assert!(error.contains("cannot keep the measured costs in") && error.contains("a file"), "{error}");
    }
}
