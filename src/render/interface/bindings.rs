//! Every binding of bind group 0, declared once: its slot, the shader's
//! variable, its type and format, and what it binds. From these values
//! come the bind group layouts (this file is the one that makes
//! `BindGroupLayoutEntry`s), the shader's declarations (appended to the
//! WGSL when a module is assembled, see [`declarations`]) and the page's
//! layouts (`site.json`, [`Binding::page_entry`]); so the host, the shader
//! and the page cannot disagree on a slot or a format.
//!
//! The declarations are appended rather than written in the WGSL because
//! one of them changes with the target: the compute entry points write the
//! frame as a storage texture of the target's own format (8-bit or 32-bit
//! floats), and a storage texture's format is part of its type. Appended
//! after the code, they leave the line numbers of a `--shader` file as the
//! user wrote them.

use super::formats::{webgpu_name, FRAME_FORMAT, PROBE_FORMAT};
use super::frame::FrameUniforms;

/// What a binding binds: the resources a tracer's passes share.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Resource {
    /// The frame's uniform block ([`FrameUniforms`]), written before every
    /// frame.
    FrameUniforms,
    /// What the tracing passes write: the target itself, or a texture of
    /// the tracer's own that a copy pass then puts onto the target.
    Output,
    /// Adaptive antialiasing's probes ([`PROBE_FORMAT`]), at the traced size.
    Probes,
    /// The fragment form's marks (`MARK_FORMAT`), at the traced size.
    Marks,
    /// The compute form's list of pixels for the full path, with the
    /// indirect dispatch's arguments in its header.
    FullPathList,
    /// The caller's target, as the copy pass's compute form writes it.
    Target,
    /// The copy pass's block: the target's size.
    CopyUniforms,
    /// A host's own block (the Shadertoy host's inputs).
    HostUniforms,
}

/// The type of a binding, as WGSL declares it and wgpu lays it out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BindingKind {
    /// A uniform block of `bytes` bytes, of the WGSL struct `wgsl_type`.
    Uniform { wgsl_type: &'static str, bytes: u64 },
    /// A 2D storage texture of `format`.
    StorageTexture { format: wgpu::TextureFormat, access: wgpu::StorageTextureAccess },
    /// A 2D texture read by loads: f32 texels (not filtered), or depth.
    Texture { depth: bool },
    /// A storage buffer of the WGSL struct `wgsl_type`, at least `min_bytes`.
    StorageBuffer { wgsl_type: &'static str, read_only: bool, min_bytes: u64 },
}

/// The stage of the passes a layout is made for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// A full-screen triangle: the vertex stage, then a fragment entry.
    Fragment,
    Compute,
}

/// One resource of bind group 0.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Binding {
    pub slot: u32,
    /// The `var` at `@binding(slot)` in the shader.
    pub variable: &'static str,
    pub kind: BindingKind,
    pub resource: Resource,
    /// Whether the vertex stage of a full-screen pass reads it too.
    pub read_by_vertex: bool,
}

/// The frame's uniforms, read by every pass of the raytracer (and by its
/// vertex stage, which computes the frame's camera once per vertex).
pub const FRAME_UNIFORMS: Binding = Binding {
    slot: 0,
    variable: "frame",
    kind: BindingKind::Uniform { wgsl_type: "FrameUniforms", bytes: std::mem::size_of::<FrameUniforms>() as u64 },
    resource: Resource::FrameUniforms,
    read_by_vertex: true,
};

/// What the compute entry points write: the frame, as a storage texture of
/// `format` (one of `COMPUTE_WRITES`). The raytracer is assembled with the
/// one of the target it draws.
pub const fn compute_target(format: wgpu::TextureFormat) -> Binding {
    Binding {
        slot: 1,
        variable: "compute_target",
        kind: BindingKind::StorageTexture { format, access: wgpu::StorageTextureAccess::WriteOnly },
        resource: Resource::Output,
        read_by_vertex: false,
    }
}

/// The compute target of an 8-bit frame: the declaration the page and
/// `spheres shader` show.
pub const COMPUTE_TARGET: Binding = compute_target(FRAME_FORMAT);

/// Adaptive antialiasing's probes as the resolve reads them, at the same
/// pixels or their neighbours: a read-only storage texture, whose loads
/// lavapipe makes with fewer instructions than a sampled texture's
/// (docs/adaptive.md).
pub const PROBES: Binding = Binding {
    slot: 2,
    variable: "probes",
    kind: BindingKind::StorageTexture { format: PROBE_FORMAT, access: wgpu::StorageTextureAccess::ReadOnly },
    resource: Resource::Probes,
    read_by_vertex: false,
};

/// The probes as the compute form's probe pass writes them.
pub const PROBE_TARGET: Binding = Binding {
    slot: 3,
    variable: "probe_target",
    kind: BindingKind::StorageTexture { format: PROBE_FORMAT, access: wgpu::StorageTextureAccess::WriteOnly },
    resource: Resource::Probes,
    read_by_vertex: false,
};

/// The full-path list's header as every frame starts it: the indirect
/// dispatch's (x, y, z) and the count, as `FullPathList` in the shader;
/// then one word per listed pixel. x is the workgroups of a row (the
/// listing adds rows as the list grows): 256 of 64 invocations, so that a
/// row costs little when few pixels are listed, and 65535 rows hold far
/// more pixels than any frame has.
pub const LIST_HEADER: [u32; 4] = [256, 0, 1, 0];
pub const LIST_HEADER_BYTES: u64 = std::mem::size_of::<[u32; 4]>() as u64;

/// The compute form's list of pixels for the full path, as its listing
/// writes it (and raises the indirect dispatch's rows).
pub const FULL_PATH_LIST: Binding = Binding {
    slot: 4,
    variable: "full_path",
    kind: BindingKind::StorageBuffer { wgsl_type: "FullPathList", read_only: false, min_bytes: LIST_HEADER_BYTES + 4 },
    resource: Resource::FullPathList,
    read_by_vertex: false,
};

/// The same list as the compute form's full path reads it: read-only,
/// since wgpu lets a dispatch read its indirect arguments only from a
/// buffer that it does not also write.
pub const LISTED_PIXELS: Binding = Binding {
    slot: 5,
    variable: "listed",
    kind: BindingKind::StorageBuffer { wgsl_type: "ListedPixels", read_only: true, min_bytes: LIST_HEADER_BYTES + 4 },
    resource: Resource::FullPathList,
    read_by_vertex: false,
};

/// The fragment form's marks as its full path reads them, where they also
/// pass its depth test.
pub const MARKS: Binding = Binding {
    slot: 6,
    variable: "marks",
    kind: BindingKind::Texture { depth: true },
    resource: Resource::Marks,
    read_by_vertex: false,
};

/// The raytracer's bindings, its compute entry points writing `output`.
pub const fn raytracer_bindings(output: wgpu::TextureFormat) -> [Binding; 7] {
    [FRAME_UNIFORMS, compute_target(output), PROBES, PROBE_TARGET, FULL_PATH_LIST, LISTED_PIXELS, MARKS]
}

/// The frame the copy pass reads (`shaders/copy.wgsl`): the tracer's own
/// texture, 8-bit or 32-bit floats, read by loads.
pub const TRACED: Binding = Binding {
    slot: 0,
    variable: "traced",
    kind: BindingKind::Texture { depth: false },
    resource: Resource::Output,
    read_by_vertex: false,
};

/// The copy pass's block: the target's size and padding.
pub const COPY_UNIFORMS: Binding = Binding {
    slot: 1,
    variable: "copy",
    kind: BindingKind::Uniform { wgsl_type: "CopyUniforms", bytes: 16 },
    resource: Resource::CopyUniforms,
    read_by_vertex: false,
};

/// The target as the copy's compute form writes it: a storage texture of
/// the target's own format (one of `COMPUTE_WRITES`).
pub const fn copy_target(format: wgpu::TextureFormat) -> Binding {
    Binding {
        slot: 2,
        variable: "copy_target",
        kind: BindingKind::StorageTexture { format, access: wgpu::StorageTextureAccess::WriteOnly },
        resource: Resource::Target,
        read_by_vertex: false,
    }
}

/// The copy's compute target of an 8-bit frame.
pub const COPY_TARGET: Binding = copy_target(FRAME_FORMAT);

/// The copy pass's bindings, its compute form writing `target`.
pub const fn copy_bindings(target: wgpu::TextureFormat) -> [Binding; 3] {
    [TRACED, COPY_UNIFORMS, copy_target(target)]
}

impl Binding {
    /// This binding for an output of `output`'s format onto a target of
    /// `target`'s: a storage texture of either takes its format; every
    /// other binding stays as it is.
    pub fn for_formats(self, output: wgpu::TextureFormat, target: wgpu::TextureFormat) -> Self {
        match (self.kind, self.resource) {
            (BindingKind::StorageTexture { access, .. }, Resource::Output) => {
                Self { kind: BindingKind::StorageTexture { format: output, access }, ..self }
            }
            (BindingKind::StorageTexture { access, .. }, Resource::Target) => {
                Self { kind: BindingKind::StorageTexture { format: target, access }, ..self }
            }
            _ => self,
        }
    }

    /// The bytes of a uniform block (0 for any other binding).
    pub const fn uniform_bytes(&self) -> u64 {
        match self.kind {
            BindingKind::Uniform { bytes, .. } => bytes,
            _ => 0,
        }
    }

    /// The WGSL line that declares it.
    pub fn declaration(&self) -> String {
        let at = format!("@group(0) @binding({})", self.slot);
        let variable = self.variable;
        match self.kind {
            BindingKind::Uniform { wgsl_type, .. } => format!("{at} var<uniform> {variable}: {wgsl_type};"),
            BindingKind::StorageTexture { format, access } => {
                let access = match access {
                    wgpu::StorageTextureAccess::ReadOnly => "read",
                    wgpu::StorageTextureAccess::WriteOnly => "write",
                    _ => "read_write",
                };
                format!("{at} var {variable}: texture_storage_2d<{}, {access}>;", webgpu_name(format))
            }
            BindingKind::Texture { depth: true } => format!("{at} var {variable}: texture_depth_2d;"),
            BindingKind::Texture { depth: false } => format!("{at} var {variable}: texture_2d<f32>;"),
            BindingKind::StorageBuffer { wgsl_type, read_only, .. } => {
                let access = if read_only { "read" } else { "read_write" };
                format!("{at} var<storage, {access}> {variable}: {wgsl_type};")
            }
        }
    }

    /// Its layout entry in a pipeline of `stage`.
    pub fn layout_entry(&self, stage: Stage) -> wgpu::BindGroupLayoutEntry {
        let visibility = match stage {
            Stage::Compute => wgpu::ShaderStages::COMPUTE,
            Stage::Fragment if self.read_by_vertex => wgpu::ShaderStages::VERTEX_FRAGMENT,
            Stage::Fragment => wgpu::ShaderStages::FRAGMENT,
        };
        let ty = match self.kind {
            BindingKind::Uniform { bytes, .. } => wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: wgpu::BufferSize::new(bytes),
            },
            BindingKind::StorageTexture { format, access } => {
                wgpu::BindingType::StorageTexture { access, format, view_dimension: wgpu::TextureViewDimension::D2 }
            }
            BindingKind::Texture { depth } => wgpu::BindingType::Texture {
                sample_type: if depth {
                    wgpu::TextureSampleType::Depth
                } else {
                    wgpu::TextureSampleType::Float { filterable: false }
                },
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
            BindingKind::StorageBuffer { read_only, min_bytes, .. } => wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Storage { read_only },
                has_dynamic_offset: false,
                min_binding_size: wgpu::BufferSize::new(min_bytes),
            },
        };
        wgpu::BindGroupLayoutEntry { binding: self.slot, visibility, ty, count: None }
    }

    /// Its layout entry as WebGPU's `GPUBindGroupLayoutEntry` in a
    /// fragment pass, for the page (which draws fragment passes only).
    pub fn page_entry(&self) -> serde_json::Value {
        let visibility: Vec<&str> = if self.read_by_vertex { vec!["vertex", "fragment"] } else { vec!["fragment"] };
        let mut entry =
            serde_json::json!({ "binding": self.slot, "variable": self.variable, "visibility": visibility });
        let (key, layout) = match self.kind {
            BindingKind::Uniform { bytes, .. } => {
                ("buffer", serde_json::json!({ "type": "uniform", "minBindingSize": bytes }))
            }
            BindingKind::StorageTexture { format, access } => (
                "storageTexture",
                serde_json::json!({
                    "access": match access {
                        wgpu::StorageTextureAccess::ReadOnly => "read-only",
                        wgpu::StorageTextureAccess::WriteOnly => "write-only",
                        _ => "read-write",
                    },
                    "format": webgpu_name(format),
                    "viewDimension": "2d",
                }),
            ),
            BindingKind::Texture { depth } => (
                "texture",
                serde_json::json!({ "sampleType": if depth { "depth" } else { "unfilterable-float" }, "viewDimension": "2d" }),
            ),
            BindingKind::StorageBuffer { read_only, min_bytes, .. } => (
                "buffer",
                serde_json::json!({ "type": if read_only { "read-only-storage" } else { "storage" }, "minBindingSize": min_bytes }),
            ),
        };
        entry[key] = layout;
        entry
    }
}

/// The block appended to a module's code: a comment that says where it
/// comes from, then one declaration per binding.
pub fn declarations(bindings: &[Binding]) -> String {
    let mut text = String::from(
        "\n// The bindings, as the host declares them (src/render/interface/bindings.rs), appended to the code.\n",
    );
    for binding in bindings {
        text.push_str(&binding.declaration());
        text.push('\n');
    }
    text
}
