//! A shader the renderer can build from: the built-in raytracer or a file
//! the user names with `--shader` (its code as `spheres shader` prints it,
//! or a variant of it), checked by naga before anything builds it, and the
//! modules assembled from it: its code, then for the lavapipe form of
//! adaptive antialiasing the vector full path, then the declarations of
//! the bindings (`interface::bindings`) for the format its compute entry
//! points write.
//!
//! A [`WgslSource`] can only be made through a check, so every one the
//! renderer gets has passed it. naga's diagnostics of the built-in shader
//! name the part and the line in it; those of a file, its own lines.

use std::sync::OnceLock;

use super::parts::{
    part_of_line, raytracer_code, COPY_PATH, COPY_WGSL, FULL_PATH_VECTOR_PATH, FULL_PATH_VECTOR_WGSL, RAYTRACER_PATH,
};
use crate::render::forms::pass::{ModuleKind, VERTEX_ENTRY};
use crate::render::forms::tracing::Tracing;
use crate::render::interface::bindings::{copy_bindings, declarations, raytracer_bindings, Binding};
use crate::render::interface::formats::FRAME_FORMAT;

/// The pipeline constant the host sets by the adapter rather than by the
/// options: 1 on a CPU adapter such as lavapipe, whose SIMD favours other
/// code than a GPU does (see `CPU_ADAPTER` in the shader).
pub const CPU_ADAPTER: &str = "CPU_ADAPTER";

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
    #[error(
        "{path}: the shader declares its own bindings (`@binding(` on line {line}); the host appends every \
         binding's declaration itself (`spheres shader` lists them at its end): remove them"
    )]
    DeclaresBindings { path: String, line: usize },
    /// The functions that [`FULL_PATH_VECTOR_WGSL`] uses are missing or differ.
    #[error(
        "{path}: {FULL_PATH_VECTOR_PATH} does not fit the shader, which it is appended to on CPU adapters: {reason}"
    )]
    VectorFullPathMisfit { path: String, reason: String },
    /// naga accepted it, wgpu did not.
    #[error("{path}: wgpu refused the shader: {message}")]
    Refused { path: String, message: String },
}

/// The `@workgroup_size` (x, y) of each compute entry point, by name.
pub type Workgroups = Vec<(String, (u32, u32))>;

/// WGSL source that passed [`WgslSource::check`], with the name its
/// diagnostics use.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct WgslSource {
    path: String,
    code: String,
    /// `@workgroup_size` (x, y) of each compute entry point, read once
    /// from the module the check parsed: the dispatches cover the frame
    /// with whatever tiles the shader declares.
    workgroups: Workgroups,
}

impl WgslSource {
    /// The shader compiled into the binary (the tests check it).
    pub fn embedded() -> Self {
        // Parsed once per process (the tests validate it), not per tracer.
        static WORKGROUPS: OnceLock<Workgroups> = OnceLock::new();
        let workgroups = WORKGROUPS.get_or_init(|| {
            let code = assembled(raytracer_code(), ModuleKind::Raytracer, FRAME_FORMAT);
            workgroups_of(&naga::front::wgsl::parse_str(&code).expect("the built-in shader parses"))
        });
        Self { path: RAYTRACER_PATH.to_string(), code: raytracer_code().to_string(), workgroups: workgroups.clone() }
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
        let mut source = Self { path: path.to_string(), code, workgroups: Vec::new() };
        source.workgroups = source.check()?;
        Ok(source)
    }

    /// The file's path, or [`RAYTRACER_PATH`] for the built-in shader.
    pub fn path(&self) -> &str {
        &self.path
    }

    /// The code as written: without what the host appends.
    pub fn code(&self) -> &str {
        &self.code
    }

    /// Whether this is the shader compiled into the binary.
    pub fn is_embedded(&self) -> bool {
        self.path == RAYTRACER_PATH && self.code == raytracer_code()
    }

    /// The `@workgroup_size` (x and y; z is 1) of the compute entry point
    /// `entry`, which the check found.
    pub fn workgroup_size(&self, entry: &str) -> (u32, u32) {
        self.workgroups.iter().find(|(name, _)| name == entry).map_or((1, 1), |(_, size)| *size)
    }

    /// The code of module `kind`, its compute entry points writing
    /// `output` (the raytracer's frame, the copy's target): for the
    /// raytracer, this source's.
    pub fn module_code(&self, kind: ModuleKind, output: wgpu::TextureFormat) -> String {
        assembled(&self.code, kind, output)
    }

    /// The module `kind` for `device` (see [`Self::module_code`]). The
    /// built-in shaders are compiled without the counter naga adds to every
    /// loop, since each of their loops ends (see [`create_trusted_module`]);
    /// a `--shader` file keeps every runtime check.
    pub fn create_module(
        &self,
        device: &wgpu::Device,
        kind: ModuleKind,
        output: wgpu::TextureFormat,
    ) -> wgpu::ShaderModule {
        let code = self.module_code(kind, output);
        let label = match kind {
            ModuleKind::Copy => COPY_PATH,
            ModuleKind::Raytracer | ModuleKind::RaytracerWithVectorFullPath => &self.path,
        };
        if kind == ModuleKind::Copy || self.is_embedded() {
            create_trusted_module(device, label, &code)
        } else {
            let descriptor =
                wgpu::ShaderModuleDescriptor { label: Some(label), source: wgpu::ShaderSource::Wgsl(code.into()) };
            device.create_shader_module(descriptor)
        }
    }

    /// The code as `spheres shader` prints it: the source, then the
    /// declarations the host appends, as comments, so that the printed
    /// file is a `--shader` file as it is.
    pub fn listing(&self) -> String {
        let appended = declarations(&raytracer_bindings(FRAME_FORMAT));
        let commented: Vec<String> =
            appended.lines().filter(|line| !line.is_empty()).map(|line| format!("// {line}")).collect();
        format!("{}\n{}\n", self.code.trim_end(), commented.join("\n"))
    }

    /// Parses and validates the module with naga, as wgpu will, and checks
    /// that it has the raytracer's entry points and options; returns the
    /// compute entry points' workgroup sizes, read from the same parse.
    pub fn check(&self) -> Result<Workgroups, ShaderError> {
        let declares = |line: &str| line.split("//").next().is_some_and(|code| code.contains("@binding("));
        if let Some(index) = self.code.lines().position(declares) {
            return Err(ShaderError::DeclaresBindings { path: self.path.clone(), line: index + 1 });
        }
        let own_lines = self.code.lines().count() as u32;
        // Where the adapter suits it, the vector form of the full path is
        // appended and uses the raytracer's functions. The appendix only
        // adds an entry point, so where the whole validates the shader does
        // too and one parse serves both; where it does not, the shader alone
        // tells whether the fault is its own or the appendix's misfit.
        let with_vector = self.module_code(ModuleKind::RaytracerWithVectorFullPath, FRAME_FORMAT);
        let label = format!("{} + {FULL_PATH_VECTOR_PATH}", self.path);
        let (module, misfit) = match validated_module(&with_vector, &label, own_lines) {
            Ok(module) => (module, None),
            Err(reason) => {
                let alone = self.module_code(ModuleKind::Raytracer, FRAME_FORMAT);
                (validated_module(&alone, &self.path, own_lines).map_err(ShaderError::Invalid)?, Some(reason))
            }
        };
        // (Where the appendix misfits, its entry point is not looked for:
        // the misfit is the error.)
        let entries = Tracing::ALL
            .iter()
            .flat_map(|tracing| tracing.passes())
            .filter(|pass| misfit.is_none() || pass.module != ModuleKind::RaytracerWithVectorFullPath)
            .flat_map(|pass| pass.entry.names())
            .chain([VERTEX_ENTRY]);
        for entry in entries {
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
            None => Ok(workgroups_of(&module)),
        }
    }
}

/// The code of module `kind` from the raytracer's `code`, its compute entry
/// points writing `output`.
fn assembled(code: &str, kind: ModuleKind, output: wgpu::TextureFormat) -> String {
    let bindings: Vec<Binding> = match kind {
        ModuleKind::Copy => copy_bindings(output).to_vec(),
        ModuleKind::Raytracer | ModuleKind::RaytracerWithVectorFullPath => raytracer_bindings(output).to_vec(),
    };
    let (code, appendix) = match kind {
        ModuleKind::Copy => (COPY_WGSL, ""),
        ModuleKind::Raytracer => (code, ""),
        ModuleKind::RaytracerWithVectorFullPath => (code, FULL_PATH_VECTOR_WGSL),
    };
    let appendix = if appendix.is_empty() { String::new() } else { format!("\n{appendix}") };
    format!("{code}{appendix}{}", declarations(&bindings))
}

/// The `@workgroup_size` (x and y) of the copy shader's compute entry point
/// `entry`, read from the shader once per process.
pub fn copy_workgroup_size(entry: &str) -> (u32, u32) {
    static WORKGROUPS: OnceLock<Workgroups> = OnceLock::new();
    let workgroups = WORKGROUPS.get_or_init(|| {
        let code = assembled("", ModuleKind::Copy, FRAME_FORMAT);
        workgroups_of(&naga::front::wgsl::parse_str(&code).expect("the copy shader parses (a test checks it)"))
    });
    workgroups.iter().find(|(name, _)| name == entry).map_or((1, 1), |(_, size)| *size)
}

/// The x and y of every compute entry point's `@workgroup_size` in `module`.
fn workgroups_of(module: &naga::Module) -> Workgroups {
    module
        .entry_points
        .iter()
        .filter(|point| point.stage == naga::ShaderStage::Compute)
        .map(|point| (point.name.clone(), (point.workgroup_size[0], point.workgroup_size[1])))
        .collect()
}

/// `code` parsed and validated by naga, as wgpu will, or naga's diagnostic
/// with file (`label`), line and column; for the built-in shader (`label`
/// [`RAYTRACER_PATH`]) with the part's file and its line instead. Lines
/// past the source's own `own_lines` are what the host appended.
fn validated_module(code: &str, label: &str, own_lines: u32) -> Result<naga::Module, String> {
    // naga's diagnostics start with "error: ", which the callers add themselves.
    let diagnostic = |text: String, location: Option<naga::SourceLocation>, message: String| {
        let appended = location.is_some_and(|at| at.line_number > own_lines);
        match location.filter(|_| label.starts_with(RAYTRACER_PATH)).and_then(|at| in_part(code, at, &message)) {
            Some(in_part) => in_part,
            None if appended => format!(
                "{label}: in what the host appends to the shader (the vector full path or the bindings' \
                 declarations, which need its structs): {message}"
            ),
            None => text.trim_start_matches("error: ").to_string(),
        }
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
/// caret under the span. None where the line lies past the parts (what the
/// host appends).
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
/// and draw conclusions from it. The built-in shaders' loops all end:
/// each runs over a constant range, up to `DEPTH` bounces, or over the
/// bits of a mask it clears one by one. The counters cost lavapipe a few
/// per cent of a frame (docs/speed.md). Bounds checks stay.
fn create_trusted_module(device: &wgpu::Device, label: &str, code: &str) -> wgpu::ShaderModule {
    let checks = wgpu::ShaderRuntimeChecks { force_loop_bounding: false, ..wgpu::ShaderRuntimeChecks::checked() };
    let descriptor = wgpu::ShaderModuleDescriptor { label: Some(label), source: wgpu::ShaderSource::Wgsl(code.into()) };
    // SAFETY: every loop of the built-in shaders ends (above); nothing else
    // is left unchecked.
    unsafe { device.create_shader_module_trusted(descriptor, checks) }
}
