//! Where the WGSL lives: one file, compiled into the binary.
//!
//! The window, the offscreen path and the tests all take the shader from
//! here, so there is exactly one copy of it.

/// Path of the raytracer relative to the repository root, for messages.
pub const RAYTRACER_PATH: &str = "shaders/raytracer.wgsl";

/// The raytracer's source, embedded at build time.
pub const RAYTRACER_WGSL: &str = include_str!("../shaders/raytracer.wgsl");

/// Vertex and fragment entry points of the full-screen pass.
pub const VERTEX_ENTRY: &str = "vs_main";
pub const FRAGMENT_ENTRY: &str = "fs_main";

/// The compute entry point that traces the same pixels (`PASS = "compute"`,
/// `spheres bench --entry compute`).
pub const COMPUTE_ENTRY: &str = "cs_main";

/// The pass that copies a frame traced by [`COMPUTE_ENTRY`] onto the target.
pub const COPY_WGSL: &str = include_str!("../shaders/copy.wgsl");

/// Side of the compute entry point's square workgroup, as in `@workgroup_size`.
pub const COMPUTE_WORKGROUP_SIDE: u32 = 8;

/// WGSL source with the name its diagnostics use.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct WgslSource {
    /// The file's path, or [`RAYTRACER_PATH`] for the embedded shader.
    pub path: String,
    pub code: String,
}

impl WgslSource {
    /// The shader compiled into the binary.
    pub fn embedded() -> Self {
        Self { path: RAYTRACER_PATH.to_string(), code: RAYTRACER_WGSL.to_string() }
    }

    /// A shader read from `path` and checked with naga; the error is naga's
    /// diagnostic with file, line and column.
    pub fn from_file(path: &std::path::Path) -> Result<Self, String> {
        let code = std::fs::read_to_string(path)
            .map_err(|error| format!("{}: cannot read the shader: {error}", path.display()))?;
        let source = Self { path: path.display().to_string(), code };
        source.check()?;
        Ok(source)
    }

    /// Parses and validates the WGSL with naga, as wgpu will, and checks
    /// that it has the raytracer's entry points and options.
    pub fn check(&self) -> Result<(), String> {
        // naga's diagnostics start with "error: ", which the callers add themselves.
        let tidy = |text: String| text.trim_start_matches("error: ").to_string();
        let module = naga::front::wgsl::parse_str(&self.code)
            .map_err(|error| tidy(error.emit_to_string_with_path(&self.code, &self.path)))?;
        naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::all())
            .validate(&module)
            .map_err(|error| tidy(error.emit_to_string_with_path(&self.code, &self.path)))?;
        for entry in [VERTEX_ENTRY, FRAGMENT_ENTRY, COMPUTE_ENTRY] {
            if !module.entry_points.iter().any(|point| point.name == entry) {
                return Err(format!("{}: the shader has no entry point `{entry}`", self.path));
            }
        }
        let overrides: Vec<&str> = module.overrides.iter().filter_map(|(_, o)| o.name.as_deref()).collect();
        let missing: Vec<&str> = crate::config::Options::default()
            .pipeline_constants()
            .into_iter()
            .map(|(name, _)| name)
            .filter(|name| !overrides.contains(name))
            .collect();
        if !missing.is_empty() {
            return Err(format!("{}: the shader lacks the override constants {}", self.path, missing.join(", ")));
        }
        Ok(())
    }
}
