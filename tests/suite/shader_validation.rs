//! Every WGSL file parses and validates with naga, and the Rust side agrees
//! with naga's view of the shader: the uniform block's size and offsets, and
//! the names of the pipeline constants, and which of them the adapter sets.

use std::path::Path;

use spheres::config::Options;
use spheres::render::shader;
use spheres::render::FrameUniforms;

fn parse_and_validate(source: &str, path: &str) -> (naga::Module, naga::valid::ModuleInfo) {
    let module = naga::front::wgsl::parse_str(source)
        .unwrap_or_else(|error| panic!("{path} does not parse:\n{}", error.emit_to_string_with_path(source, path)));
    let info = naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::all())
        .validate(&module)
        .unwrap_or_else(|error| panic!("{path} does not validate:\n{}", error.emit_to_string_with_path(source, path)));
    (module, info)
}

#[test]
fn every_wgsl_file_parses_and_validates() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let mut checked = 0;
    for entry in std::fs::read_dir(&dir).expect("the shaders folder") {
        let path = entry.expect("a directory entry").path();
        if path.extension().is_some_and(|extension| extension == "wgsl") {
            let mut source = std::fs::read_to_string(&path).expect("a readable shader");
            // The vector form of the full path is an appendix to the raytracer,
            // appended as the host appends it (its embedded copy is this file).
            if path.ends_with(shader::FULL_PATH_VECTOR_PATH) {
                assert_eq!(source, shader::FULL_PATH_VECTOR_WGSL, "the embedded appendix is the file on disk");
                source = spheres::render::WgslSource::embedded().code_with_vector_full_path();
            }
            parse_and_validate(&source, &path.display().to_string());
            checked += 1;
        }
    }
    assert!(checked >= 1, "no .wgsl file found in {}", dir.display());
}

#[test]
fn a_shader_the_vector_full_path_does_not_fit_is_refused_with_the_reason() {
    // A variant whose function the vector form calls took another name.
    let code = shader::RAYTRACER_WGSL.replace("others_total(", "others_sum(");
    match spheres::render::WgslSource::from_code("variant.wgsl", code) {
        Err(error @ shader::ShaderError::VectorFullPathMisfit { .. }) => {
            let message = error.to_string();
            assert!(message.contains(shader::FULL_PATH_VECTOR_PATH) && message.contains("others_total"), "{message}");
        }
        other => panic!("expected the misfit to be refused, got {other:?}"),
    }
}

#[test]
fn the_embedded_shader_is_the_file_on_disk() {
    let on_disk = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(shader::RAYTRACER_PATH)).unwrap();
    assert_eq!(on_disk, shader::RAYTRACER_WGSL);
}

#[test]
fn uniform_block_layout_matches_the_rust_struct() {
    let (module, _) = parse_and_validate(shader::RAYTRACER_WGSL, shader::RAYTRACER_PATH);
    let uniform = module
        .global_variables
        .iter()
        .find(|(_, variable)| variable.space == naga::AddressSpace::Uniform)
        .map(|(_, variable)| variable)
        .expect("the shader declares a uniform block");
    let naga::TypeInner::Struct { members, span } = &module.types[uniform.ty].inner else {
        panic!("the uniform block is not a struct");
    };
    assert_eq!(*span as usize, std::mem::size_of::<FrameUniforms>(), "size of FrameUniforms");
    let rust_offsets = [
        ("resolution", std::mem::offset_of!(FrameUniforms, resolution)),
        ("time", std::mem::offset_of!(FrameUniforms, time)),
        ("padding", std::mem::offset_of!(FrameUniforms, padding)),
        ("mouse", std::mem::offset_of!(FrameUniforms, mouse)),
        ("jitter", std::mem::offset_of!(FrameUniforms, jitter)),
        ("padding_end", std::mem::offset_of!(FrameUniforms, padding_end)),
    ];
    let shader_offsets: Vec<(String, usize)> =
        members.iter().map(|member| (member.name.clone().unwrap_or_default(), member.offset as usize)).collect();
    let rust_offsets: Vec<(String, usize)> =
        rust_offsets.iter().map(|(name, offset)| (name.to_string(), *offset)).collect();
    assert_eq!(shader_offsets, rust_offsets, "field names and offsets of FrameUniforms");
}

#[test]
fn every_option_is_a_pipeline_constant_of_the_shader() {
    let (module, _) = parse_and_validate(shader::RAYTRACER_WGSL, shader::RAYTRACER_PATH);
    let mut overrides: Vec<String> = module.overrides.iter().filter_map(|(_, o)| o.name.clone()).collect();
    let gpu = crate::common::gpu();
    let mut constants: Vec<String> =
        shader::pipeline_constants(&Options::default(), &gpu.device).iter().map(|(name, _)| name.to_string()).collect();
    overrides.sort();
    constants.sort();
    assert_eq!(overrides, constants, "the shader's overrides and the constants the host sets");
}

#[test]
fn lavapipe_is_told_it_is_a_cpu_adapter() {
    // The shader takes the code that is faster on CPU SIMD only when told.
    let gpu = crate::common::gpu();
    let constants = shader::pipeline_constants(&Options::default(), &gpu.device);
    let cpu = constants.iter().find(|(name, _)| *name == shader::CPU_ADAPTER).map(|(_, value)| *value);
    let expected = if gpu.adapter.get_info().device_type == wgpu::DeviceType::Cpu { 1.0 } else { 0.0 };
    assert_eq!(cpu, Some(expected), "{}", gpu.adapter_description());
    if gpu.adapter.get_info().name.contains("llvmpipe") {
        assert_eq!(cpu, Some(1.0), "lavapipe is a CPU adapter");
    }
}
