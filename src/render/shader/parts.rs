//! Where the WGSL lives: the raytracer's parts, compiled into the binary
//! and concatenated in the order of one table, and the built-in shaders
//! beside it (the vector form of the full path, the copy pass).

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
        &[$(ShaderPart { name: $name, code: include_str!(concat!("../../../shaders/raytracer/", $name, ".wgsl")) }),*]
    };
}

/// The raytracer's parts in the order they are concatenated: its interface
/// (options, uniforms), what the scene is made of, how a ray is traced, the
/// grid's entry points, then adaptive antialiasing's samples, probe,
/// exchanges and passes. WGSL resolves names across the whole module, so the order is the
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
    "adaptive_samples",
    "adaptive_probes",
    "quad_exchange",
    "adaptive_resolve",
    "adaptive_compute",
];

/// The raytracer's parts, concatenated: the code a `--shader` file
/// replaces (the host appends the bindings' declarations to either).
pub fn raytracer_code() -> &'static str {
    static ASSEMBLED: OnceLock<String> = OnceLock::new();
    ASSEMBLED.get_or_init(|| concatenate(RAYTRACER_PARTS.iter().map(|part| part.code)))
}

/// Parts' texts as one: each ends its last line, so they follow one
/// another line for line.
pub fn concatenate<'a>(parts: impl IntoIterator<Item = &'a str>) -> String {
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
/// [`raytracer_code`] comes from, and the line's number in that part.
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

/// Adaptive antialiasing's full path shared by a whole SIMD vector through
/// subgroup operations, appended to the raytracer where the adapter suits
/// it (`FullPathSharing`): a module that uses them is refused on a device
/// without them, so the raytracer itself stays free of them.
pub const FULL_PATH_VECTOR_PATH: &str = "shaders/full_path_vector.wgsl";
pub const FULL_PATH_VECTOR_WGSL: &str = include_str!("../../../shaders/full_path_vector.wgsl");

/// The pass that copies a traced frame onto a target of another format or
/// size.
pub const COPY_PATH: &str = "shaders/copy.wgsl";
pub const COPY_WGSL: &str = include_str!("../../../shaders/copy.wgsl");
