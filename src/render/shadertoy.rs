//! A Shadertoy-style host on wgpu: runs a GLSL `mainImage` shader the way
//! Shadertoy and the seed's WebGL2 page do, one full-screen pass with
//! `iResolution`, `iTime` and `iMouse`.
//!
//! It exists as the yardstick of `spheres bench`: the original shader
//! (`bench --glsl FILE`) or its algorithm restated in GLSL
//! (`shaders/original.glsl`, `bench --entry glsl`), compiled by naga's GLSL
//! front end and drawn through the same wgpu device, target and timestamps
//! as the port, so that they can be timed side by side.

use std::borrow::Cow;

use bytemuck::{Pod, Zeroable};

use super::interface::bindings::{Binding, BindingKind, Resource, Stage};
use super::interface::frame::LiveUniforms;
use super::passes::full_screen::{begin_full_screen, full_screen_pipeline};
use super::passes::tracer::{PassTimestamps, Recording, Tracer};
use crate::config::Options;

/// The original's algorithm in GLSL, embedded at build time.
pub const ORIGINAL_GLSL: &str = include_str!("../../shaders/original.glsl");

/// Shadertoy's uniforms, the host's one binding.
const SHADERTOY_INPUTS: Binding = Binding {
    slot: 0,
    variable: "ShadertoyInputs",
    kind: BindingKind::Uniform { wgsl_type: "ShadertoyInputs", bytes: std::mem::size_of::<ShadertoyInputs>() as u64 },
    resource: Resource::HostUniforms,
    read_by_vertex: false,
};

/// What the host puts before the user's shader: Shadertoy's uniforms and
/// the colour output.
fn fragment_prelude() -> String {
    format!(
        "#version 450
layout(set = 0, binding = {}) uniform {} {{
    vec3 iResolution;
    float iTime;
    vec4 iMouse;
}};
layout(location = 0) out vec4 shadertoyColour;
",
        SHADERTOY_INPUTS.slot, SHADERTOY_INPUTS.variable
    )
}

/// What the host puts after it. wgpu's fragment position has its origin at
/// the top-left corner; Shadertoy's `fragCoord` at the bottom-left.
const FRAGMENT_EPILOGUE: &str = "
void main() {
    mainImage(shadertoyColour, vec2(gl_FragCoord.x, iResolution.y - gl_FragCoord.y));
}
";

/// One triangle over the whole target, from the vertex index alone.
const VERTEX_GLSL: &str = "#version 450
void main() {
    vec2 corner = vec2(float((gl_VertexIndex << 1) & 2), float(gl_VertexIndex & 2));
    gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
}
";

/// Shadertoy's uniform block in std140 layout: `iResolution` (a vec3) and
/// `iTime` share the first 16 bytes.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
struct ShadertoyInputs {
    resolution: [f32; 3],
    time: f32,
    mouse: [f32; 4],
}

/// A compiled Shadertoy shader for one target format.
pub struct ShadertoyHost {
    pipeline: wgpu::RenderPipeline,
    uniforms: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
}

/// A GLSL shader naga refused, with its diagnostic (source lines included).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct GlslError(pub String);

impl ShadertoyHost {
    /// Compiles the original's GLSL with the two options it takes from the
    /// config, `ANTIALIASING_ENABLED` and `DEPTH`, as preprocessor defines;
    /// the others keep the seed's values there.
    pub fn original(device: &wgpu::Device, target_format: wgpu::TextureFormat, options: &Options) -> Self {
        Self::with_options(device, target_format, ORIGINAL_GLSL, options)
            .expect("shaders/original.glsl compiles (the tests check it)")
    }

    /// Compiles a Shadertoy shader of this scene with the two options such a
    /// shader takes as preprocessor defines: `ANTIALIASING_ENABLED` (0 or 1)
    /// and `DEPTH` (the original shader's own, see `bench --glsl`).
    pub fn with_options(
        device: &wgpu::Device,
        target_format: wgpu::TextureFormat,
        mainimage_source: &str,
        options: &Options,
    ) -> Result<Self, GlslError> {
        let antialiasing = if options.antialiasing_enabled { "1" } else { "0" };
        let depth = options.depth.to_string();
        let defines = [("ANTIALIASING_ENABLED", antialiasing), ("DEPTH", depth.as_str())];
        Self::new(device, target_format, mainimage_source, &defines)
    }

    /// Compiles a Shadertoy shader (a GLSL file that defines `mainImage`).
    /// naga checks it first, so a shader it cannot take comes back as its
    /// diagnostic instead of a wgpu validation panic.
    pub fn new(
        device: &wgpu::Device,
        target_format: wgpu::TextureFormat,
        mainimage_source: &str,
        defines: &[(&str, &str)],
    ) -> Result<Self, GlslError> {
        let fragment_source = format!("{}{mainimage_source}{FRAGMENT_EPILOGUE}", fragment_prelude());
        check_glsl(&fragment_source, naga::ShaderStage::Fragment, defines)?;
        let vertex = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("shadertoy host vertex"),
            source: wgpu::ShaderSource::Glsl {
                shader: Cow::Borrowed(VERTEX_GLSL),
                stage: naga::ShaderStage::Vertex,
                defines: &[],
            },
        });
        let fragment = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("shadertoy mainImage"),
            source: wgpu::ShaderSource::Glsl {
                shader: Cow::Owned(fragment_source),
                stage: naga::ShaderStage::Fragment,
                defines,
            },
        });
        let label = Some("shadertoy inputs");
        let entries = [SHADERTOY_INPUTS.layout_entry(Stage::Fragment)];
        let bind_layout =
            device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label, entries: &entries });
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label,
            size: SHADERTOY_INPUTS.uniform_bytes(),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label,
            layout: &bind_layout,
            entries: &[wgpu::BindGroupEntry { binding: SHADERTOY_INPUTS.slot, resource: uniforms.as_entire_binding() }],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label,
            bind_group_layouts: &[Some(&bind_layout)],
            immediate_size: 0,
        });
        let stages = ((&vertex, "main"), (&fragment, "main"));
        let pipeline = full_screen_pipeline(device, &layout, stages, &[], target_format, None);
        Ok(Self { pipeline, uniforms, bind_group })
    }
}

impl Tracer for ShadertoyHost {
    /// The GLSL shader has its options as `#define`s, fixed when it is
    /// built (`with_options`): there are no live ones to take.
    fn set_live(&mut self, _live: &LiveUniforms) {}

    /// Like Shadertoy, the host hands the shader the raw time as an f32 (no
    /// reduction) and the mouse as given.
    fn encode(&mut self, frame: Recording<'_, '_>) {
        let Recording { queue, encoder, target, inputs, timestamps } = frame;
        let uniforms = ShadertoyInputs {
            resolution: [inputs.size.0 as f32, inputs.size.1 as f32, 1.0],
            time: inputs.time as f32,
            mouse: inputs.mouse,
        };
        queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&uniforms));
        let mut pass = begin_full_screen(encoder, target, None, timestamps.map(PassTimestamps::render_pass));
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.draw(0..3, 0..1);
    }
}

/// Parses and validates GLSL with naga, as wgpu will, and returns naga's
/// diagnostic (source lines included) when it fails.
fn check_glsl(source: &str, stage: naga::ShaderStage, defines: &[(&str, &str)]) -> Result<(), GlslError> {
    let mut options = naga::front::glsl::Options::from(stage);
    options.defines = defines.iter().map(|(key, value)| (key.to_string(), value.to_string())).collect();
    let module = naga::front::glsl::Frontend::default()
        .parse(&options, source)
        .map_err(|errors| GlslError(errors.emit_to_string(source)))?;
    naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::all())
        .validate(&module)
        .map_err(|error| GlslError(error.emit_to_string(source)))?;
    Ok(())
}
