//! Where the WGSL lives: the raytracer's parts, compiled into the binary
//! and concatenated in the order of one table, or a file the user names
//! with `--shader` (the assembled text, as `spheres shader` prints it, or a
//! variant of it), checked by naga before anything builds it.
//!
//! The window, the offscreen path, the browser page and the tests all take
//! the shader from here, so there is exactly one copy of it. A
//! [`WgslSource`] can only be made through a check, so every one the
//! renderer gets has passed it. naga's diagnostics of the built-in shader
//! name the part and the line in it.

use std::sync::OnceLock;

/// The folder of the raytracer's parts, relative to the repository root;
/// also the name its diagnostics give the assembled shader.
pub const RAYTRACER_PATH: &str = "shaders/raytracer";

/// One part of the raytracer: a file in [`RAYTRACER_PATH`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ShaderPart {
    /// The file's name without `.wgsl`.
    pub name: &'static str,
    pub code: &'static str,
}

impl ShaderPart {
    /// The part's path relative to the repository root.
    pub fn path(&self) -> String {
        format!("{RAYTRACER_PATH}/{}.wgsl", self.name)
    }
}

macro_rules! raytracer_parts {
    ($($name:literal),* $(,)?) => {
        &[$(ShaderPart { name: $name, code: include_str!(concat!("../../shaders/raytracer/", $name, ".wgsl")) }),*]
    };
}

/// The raytracer's parts in the order they are concatenated: its interface
/// (options, uniforms), what the scene is made of, how a ray is traced, the
/// grid's entry points, then adaptive antialiasing's probe, exchanges and
/// passes. WGSL resolves names across the whole module, so the order is the
/// reader's: the tracing in `shading` calls the cone tests of `cone`, which
/// follows it because only adaptive antialiasing asks for them.
pub const RAYTRACER_PARTS: &[ShaderPart] = raytracer_parts![
    "interface",
    "trigonometry",
    "scene",
    "camera",
    "intersection",
    "shading",
    "cone",
    "entries",
    "adaptive_probes",
    "quad_exchange",
    "adaptive_resolve",
    "adaptive_compute",
];

/// The raytracer's parts, concatenated.
pub fn raytracer_wgsl() -> &'static str {
    static ASSEMBLED: OnceLock<String> = OnceLock::new();
    ASSEMBLED.get_or_init(|| assemble(RAYTRACER_PARTS.iter().map(|part| part.code)))
}

/// Parts' texts as one module: each ends its last line, so they follow one
/// another line for line.
pub fn assemble<'a>(parts: impl IntoIterator<Item = &'a str>) -> String {
    let mut assembled = String::new();
    for code in parts {
        assembled.push_str(code);
        if !code.ends_with('\n') {
            assembled.push('\n');
        }
    }
    assembled
}

/// The part of the raytracer that line `line` (1-based) of
/// [`raytracer_wgsl`] comes from, and the line's number in that part.
pub fn part_of_line(line: u32) -> Option<(&'static ShaderPart, u32)> {
    let mut first = 1;
    for part in RAYTRACER_PARTS {
        let lines = part.code.lines().count() as u32;
        if line < first + lines {
            return Some((part, line - first + 1));
        }
        first += lines;
    }
    None
}

/// Vertex and fragment entry points of the full-screen pass.
pub const VERTEX_ENTRY: &str = "vs_main";
pub const FRAGMENT_ENTRY: &str = "fs_main";

/// Adaptive antialiasing's passes: the centre samples with their paths,
/// then the pixels resolved from them in two passes, the cheap half for
/// every pixel and the full path in the quads of pixels where it marked
/// one.
pub const PROBE_ENTRY: &str = "fs_probe";
pub const RESOLVE_EASY_ENTRY: &str = "fs_resolve_easy";
pub const RESOLVE_FULL_ENTRY: &str = "fs_resolve_full";

/// The compute entry point that traces the same pixels (`PASS = "compute"`,
/// `spheres bench --entry compute`).
pub const COMPUTE_ENTRY: &str = "cs_main";

/// Adaptive antialiasing in compute form: the probe, the cheap half of the
/// resolve that lists the rest, and the full path over that list.
pub const COMPUTE_PROBE_ENTRY: &str = "cs_probe";
pub const COMPUTE_RESOLVE_EASY_ENTRY: &str = "cs_resolve_easy";
pub const COMPUTE_RESOLVE_FULL_ENTRY: &str = "cs_resolve_full";

/// Adaptive antialiasing's full path shared by a whole SIMD vector through
/// subgroup operations, appended to the raytracer where the adapter suits
/// it (`FullPathSharing` in `adaptive.rs`): a module that uses them is
/// refused on a device without them, so the raytracer itself stays free of
/// them.
pub const FULL_PATH_VECTOR_PATH: &str = "shaders/full_path_vector.wgsl";
pub const FULL_PATH_VECTOR_WGSL: &str = include_str!("../../shaders/full_path_vector.wgsl");
pub const RESOLVE_FULL_VECTOR_ENTRY: &str = "fs_resolve_full_vector";

/// The pass that copies a traced frame onto a target of another format or
/// size (`super::CopyPass`).
pub const COPY_WGSL: &str = include_str!("../../shaders/copy.wgsl");

/// Side of the adaptive compute passes' square tiles, as in their
/// `@workgroup_size`; the grid's `cs_main` may have any size, which
/// [`WgslSource::compute_workgroup_size`] reads from the shader.
pub const COMPUTE_WORKGROUP_SIDE: u32 = 8;

/// The pipeline constant the host sets by the adapter rather than by the
/// options: 1 on a CPU adapter such as lavapipe, whose SIMD favours other
/// code than a GPU does (see `CPU_ADAPTER` in the shader).
pub const CPU_ADAPTER: &str = "CPU_ADAPTER";

/// The pipeline constants of `options` on `device`: the options' own and
/// [`CPU_ADAPTER`].
pub fn pipeline_constants(options: &crate::config::Options, device: &wgpu::Device) -> Vec<(&'static str, f64)> {
    let mut constants = options.pipeline_constants();
    let cpu = device.adapter_info().device_type == wgpu::DeviceType::Cpu;
    constants.push((CPU_ADAPTER, f64::from(u8::from(cpu))));
    constants
}

/// Why a shader cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum ShaderError {
    #[error("{path}: cannot read the shader: {reason}")]
    Unreadable { path: String, reason: std::io::Error },
    /// naga's diagnostic, with file, line and column.
    #[error("{0}")]
    Invalid(String),
    #[error("{path}: the shader has no entry point `{entry}`")]
    MissingEntryPoint { path: String, entry: &'static str },
    #[error("{path}: the shader lacks the override constants {}", names.join(", "))]
    MissingOverrides { path: String, names: Vec<&'static str> },
    /// The functions that [`FULL_PATH_VECTOR_WGSL`] uses are missing or differ.
    #[error(
        "{path}: {FULL_PATH_VECTOR_PATH} does not fit the shader, which it is appended to on CPU adapters: {reason}"
    )]
    VectorFullPathMisfit { path: String, reason: String },
    /// naga accepted it, wgpu did not.
    #[error("{path}: wgpu refused the shader: {message}")]
    Refused { path: String, message: String },
}

/// WGSL source that passed [`WgslSource::check`], with the name its
/// diagnostics use.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct WgslSource {
    path: String,
    code: String,
    /// `@workgroup_size` of [`COMPUTE_ENTRY`], x and y, read once from the
    /// module the check parsed.
    compute_workgroup: (u32, u32),
}

impl WgslSource {
    /// The shader compiled into the binary (the tests check it).
    pub fn embedded() -> Self {
        // Parsed once per process (the tests validate it), not per tracer.
        static WORKGROUP: OnceLock<(u32, u32)> = OnceLock::new();
        let compute_workgroup = *WORKGROUP.get_or_init(|| {
            compute_workgroup_of(&naga::front::wgsl::parse_str(raytracer_wgsl()).expect("the built-in shader parses"))
        });
        Self { path: RAYTRACER_PATH.to_string(), code: raytracer_wgsl().to_string(), compute_workgroup }
    }

    /// A shader read from `path` and checked.
    pub fn from_file(path: &std::path::Path) -> Result<Self, ShaderError> {
        let shown = path.display().to_string();
        let code =
            std::fs::read_to_string(path).map_err(|reason| ShaderError::Unreadable { path: shown.clone(), reason })?;
        Self::from_code(&shown, code)
    }

    /// Source text named `path` in diagnostics, checked.
    pub fn from_code(path: &str, code: String) -> Result<Self, ShaderError> {
        let mut source = Self { path: path.to_string(), code, compute_workgroup: (0, 0) };
        source.compute_workgroup = source.check()?;
        Ok(source)
    }

    /// The file's path, or [`RAYTRACER_PATH`] for the built-in shader.
    pub fn path(&self) -> &str {
        &self.path
    }

    pub fn code(&self) -> &str {
        &self.code
    }

    /// The `@workgroup_size` of [`COMPUTE_ENTRY`] (x and y; z is 1), read
    /// from the shader so that a `--shader` file may try another: the
    /// dispatch covers the frame with whatever tiles the shader declares.
    pub fn compute_workgroup_size(&self) -> (u32, u32) {
        self.compute_workgroup
    }

    /// Whether this is the shader compiled into the binary.
    pub fn is_embedded(&self) -> bool {
        self.path == RAYTRACER_PATH && self.code == raytracer_wgsl()
    }

    /// The shader module for `device` (see [`create_trusted_module`]).
    pub fn create_module(&self, device: &wgpu::Device) -> wgpu::ShaderModule {
        create_trusted_module(device, &self.path, &self.code)
    }

    /// The shader module with the first `from` in its code replaced by
    /// `to` (the compute target's declared format, see
    /// `compute::module_writing`); the code as it is where `from` is absent,
    /// and wgpu's validation then says why it does not fit.
    pub fn create_module_replacing(&self, device: &wgpu::Device, from: &str, to: &str) -> wgpu::ShaderModule {
        create_trusted_module(device, &self.path, &self.code.replacen(from, to, 1))
    }

    /// The shader module with [`FULL_PATH_VECTOR_WGSL`] appended, for a
    /// device with subgroup operations.
    pub fn create_module_with_vector_full_path(&self, device: &wgpu::Device) -> wgpu::ShaderModule {
        create_trusted_module(device, &self.path, &self.code_with_vector_full_path())
    }

    /// The code with [`FULL_PATH_VECTOR_WGSL`] appended, as a CPU adapter
    /// builds it.
    pub fn code_with_vector_full_path(&self) -> String {
        format!("{}\n{FULL_PATH_VECTOR_WGSL}", self.code)
    }

    /// Parses and validates the WGSL with naga, as wgpu will, and checks
    /// that it has the raytracer's entry points and options; returns
    /// [`COMPUTE_ENTRY`]'s workgroup size, read from the same parse.
    pub fn check(&self) -> Result<(u32, u32), ShaderError> {
        // Where the adapter suits it, the vector form of the full path is
        // appended and uses the raytracer's functions. The appendix only
        // adds an entry point, so where the whole validates the shader does
        // too and one parse serves both; where it does not, the shader alone
        // tells whether the fault is its own or the appendix's misfit.
        let label = format!("{} + {FULL_PATH_VECTOR_PATH}", self.path);
        let (module, misfit) = match validated_module(&self.code_with_vector_full_path(), &label) {
            Ok(module) => (module, None),
            Err(reason) => (validated_module(&self.code, &self.path).map_err(ShaderError::Invalid)?, Some(reason)),
        };
        for entry in [
            VERTEX_ENTRY,
            FRAGMENT_ENTRY,
            PROBE_ENTRY,
            RESOLVE_EASY_ENTRY,
            RESOLVE_FULL_ENTRY,
            COMPUTE_ENTRY,
            COMPUTE_PROBE_ENTRY,
            COMPUTE_RESOLVE_EASY_ENTRY,
            COMPUTE_RESOLVE_FULL_ENTRY,
        ] {
            if !module.entry_points.iter().any(|point| point.name == entry) {
                return Err(ShaderError::MissingEntryPoint { path: self.path.clone(), entry });
            }
        }
        let overrides: Vec<&str> = module.overrides.iter().filter_map(|(_, o)| o.name.as_deref()).collect();
        let names: Vec<&'static str> = crate::config::Options::default()
            .pipeline_constants()
            .into_iter()
            .map(|(name, _)| name)
            .chain([CPU_ADAPTER])
            .filter(|name| !overrides.contains(name))
            .collect();
        if !names.is_empty() {
            return Err(ShaderError::MissingOverrides { path: self.path.clone(), names });
        }
        match misfit {
            Some(reason) => Err(ShaderError::VectorFullPathMisfit { path: self.path.clone(), reason }),
            None => Ok(compute_workgroup_of(&module)),
        }
    }
}

/// The x and y of [`COMPUTE_ENTRY`]'s `@workgroup_size` in `module`, which
/// has that entry point (the check made sure).
fn compute_workgroup_of(module: &naga::Module) -> (u32, u32) {
    let entry = module.entry_points.iter().find(|point| point.name == COMPUTE_ENTRY).expect("the compute entry point");
    (entry.workgroup_size[0], entry.workgroup_size[1])
}

/// `code` parsed and validated by naga, as wgpu will, or naga's diagnostic
/// with file (`label`), line and column; for the built-in shader (`label`
/// [`RAYTRACER_PATH`]) with the part's file and its line instead.
fn validated_module(code: &str, label: &str) -> Result<naga::Module, String> {
    // naga's diagnostics start with "error: ", which the callers add themselves.
    let diagnostic = |text: String, location: Option<naga::SourceLocation>, message: String| match location
        .filter(|_| label.starts_with(RAYTRACER_PATH))
        .and_then(|at| in_part(code, at, &message))
    {
        Some(in_part) => in_part,
        None => text.trim_start_matches("error: ").to_string(),
    };
    let module = naga::front::wgsl::parse_str(code).map_err(|error| {
        diagnostic(error.emit_to_string_with_path(code, label), error.location(code), error.message().to_string())
    })?;
    naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::all())
        .validate(&module)
        .map_err(|error| {
            let message = error.as_inner().to_string();
            diagnostic(error.emit_to_string_with_path(code, label), error.location(code), message)
        })?;
    Ok(module)
}

/// A diagnostic at `at` in the assembled raytracer `code` as the part's
/// own: `shaders/raytracer/camera.wgsl:12:5: message`, the line and a
/// caret under the span. None where the line lies past the parts (the
/// appended vector full path, whose own file the caller names).
fn in_part(code: &str, at: naga::SourceLocation, message: &str) -> Option<String> {
    let (part, line) = part_of_line(at.line_number)?;
    let text = code.lines().nth(at.line_number as usize - 1)?;
    let column = at.line_position as usize;
    let width = (at.length as usize).clamp(1, text.len().saturating_sub(column.saturating_sub(1)).max(1));
    let caret = format!("{}{}", " ".repeat(column.saturating_sub(1)), "^".repeat(width));
    Some(format!("{}:{line}:{column}: {message}\n    {text}\n    {caret}", part.path()))
}

/// The shader module for `device` from `code`, without the counter naga
/// would add to every loop.
///
/// naga bounds each loop by a 64-bit counter of its own, so that a loop
/// that never ends cannot let a driver's compiler assume the opposite
/// and draw conclusions from it. The raytracer's loops all end: each
/// runs over a constant range, up to `DEPTH` bounces, or over the bits
/// of a mask it clears one by one; a `--shader` file, a variant of this
/// one for experiments (`check` asks for its entry points and options),
/// is taken to keep that promise. On lavapipe the counters cost 2 to 3 %
/// of a frame (640×360: the grid 695 → 684 million instructions, adaptive
/// 375 → 361; `docs/speed.md`). Bounds checks stay.
fn create_trusted_module(device: &wgpu::Device, label: &str, code: &str) -> wgpu::ShaderModule {
    let checks = wgpu::ShaderRuntimeChecks { force_loop_bounding: false, ..wgpu::ShaderRuntimeChecks::checked() };
    let descriptor = wgpu::ShaderModuleDescriptor { label: Some(label), source: wgpu::ShaderSource::Wgsl(code.into()) };
    // SAFETY: every loop of the raytracer ends (above); nothing else is
    // left unchecked.
    unsafe { device.create_shader_module_trusted(descriptor, checks) }
}
