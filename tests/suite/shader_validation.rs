//! Every WGSL file parses and validates with naga, and the Rust side agrees
//! with naga's view of the shader: the uniform block's size and offsets, the
//! live options in it against the option table, the names of the pipeline
//! constants and which of them the adapter sets, and the GPU interface's
//! bindings and formats (`render::interface`).

use std::path::Path;

use spheres::config::{Options, Reach, OPTION_SPECS};
use spheres::render::forms::copy::{COPY, COPY_COMPUTE};
use spheres::render::forms::pass::ModuleKind;
use spheres::render::interface::bindings::{self, Binding, BindingKind};
use spheres::render::interface::formats::{COMPUTE_WRITES, PROBE_FORMAT};
use spheres::render::shader::parts::{self as shader, RAYTRACER_PARTS, RAYTRACER_PATH};
use spheres::render::shader::source::{ShaderError, CPU_ADAPTER};
use spheres::render::{FrameUniforms, LiveUniforms, Tracing, WgslSource, FRAME_FORMAT};

/// The raytracer as the host builds it: its parts, then the bindings'
/// declarations.
fn assembled() -> String {
    WgslSource::embedded().module_code(ModuleKind::Raytracer, FRAME_FORMAT)
}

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
            let on_disk = std::fs::read_to_string(&path).expect("a readable shader");
            // Each is validated as the host assembles it (its embedded copy
            // is this file): the vector form of the full path appended to the
            // raytracer, the copy pass with its bindings.
            let (embedded, kind) = if path.ends_with(shader::FULL_PATH_VECTOR_PATH) {
                (shader::FULL_PATH_VECTOR_WGSL, ModuleKind::RaytracerWithVectorFullPath)
            } else if path.ends_with(shader::COPY_PATH) {
                (shader::COPY_WGSL, ModuleKind::Copy)
            } else {
                panic!("{} is no shader the host builds", path.display())
            };
            assert_eq!(on_disk, embedded, "the embedded copy is the file on disk");
            for output in COMPUTE_WRITES {
                parse_and_validate(&WgslSource::embedded().module_code(kind, output), &path.display().to_string());
            }
            checked += 1;
        }
    }
    assert!(checked >= 1, "no .wgsl file found in {}", dir.display());
}

#[test]
fn a_shader_the_vector_full_path_does_not_fit_is_refused_with_the_reason() {
    // A variant whose function the vector form calls took another name.
    let code = shader::raytracer_code().replace("others_total(", "others_sum(");
    match WgslSource::from_code("variant.wgsl", code) {
        Err(error @ ShaderError::VectorFullPathMisfit { .. }) => {
            let message = error.to_string();
            assert!(message.contains(shader::FULL_PATH_VECTOR_PATH) && message.contains("others_total"), "{message}");
        }
        other => panic!("expected the misfit to be refused, got {other:?}"),
    }
}

#[test]
fn the_embedded_shader_is_the_parts_on_disk_in_the_tables_order() {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join(RAYTRACER_PATH);
    let mut on_disk: Vec<String> = std::fs::read_dir(&folder)
        .expect("the parts' folder")
        .map(|entry| entry.unwrap().file_name().to_string_lossy().trim_end_matches(".wgsl").to_string())
        .collect();
    on_disk.sort();
    let mut listed: Vec<String> = RAYTRACER_PARTS.iter().map(|part| part.name.to_string()).collect();
    listed.sort();
    assert_eq!(on_disk, listed, "every part on disk is in RAYTRACER_PARTS and the other way round");
    let parts: Vec<String> = RAYTRACER_PARTS
        .iter()
        .map(|part| std::fs::read_to_string(folder.join(format!("{}.wgsl", part.name))).unwrap())
        .collect();
    assert_eq!(shader::concatenate(parts.iter().map(String::as_str)), shader::raytracer_code());
    for part in RAYTRACER_PARTS {
        let lines = part.code.lines().count();
        assert!(lines <= 400, "{} has {lines} lines: split it", part.path());
        assert!(part.code.starts_with("//! "), "{} opens with a //! header", part.path());
    }
}

#[test]
fn an_error_in_a_part_is_named_with_the_parts_file_and_line() {
    // A typo in the camera part, as a developer editing it would make: the
    // check names that part and the line in it, not the assembled text's.
    let camera = RAYTRACER_PARTS.iter().find(|part| part.name == "camera").unwrap();
    let (line, text) = camera.code.lines().enumerate().find(|(_, text)| text.contains("let fov =")).unwrap();
    let broken = camera.code.replace("let fov =", "let fov == ");
    let code = shader::concatenate(RAYTRACER_PARTS.iter().map(|part| {
        if part.name == "camera" {
            broken.as_str()
        } else {
            part.code
        }
    }));
    let error = WgslSource::from_code(RAYTRACER_PATH, code).unwrap_err().to_string();
    let expected = format!("shaders/raytracer/camera.wgsl:{}:", line + 1);
    assert!(error.starts_with(&expected), "{error}");
    assert!(error.contains(text.trim_start().split('=').next().unwrap()), "the line is quoted: {error}");
    // A file of one's own keeps naga's own diagnostic with its own lines.
    let own = shader::raytracer_code().replace("let fov =", "let fov == ");
    let error = WgslSource::from_code("variant.wgsl", own).unwrap_err().to_string();
    assert!(error.contains("variant.wgsl:"), "{error}");
}

#[test]
fn uniform_block_layout_matches_the_rust_struct() {
    let (module, _) = parse_and_validate(&assembled(), RAYTRACER_PATH);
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
        ("aspect", std::mem::offset_of!(FrameUniforms, aspect)),
        ("mouse", std::mem::offset_of!(FrameUniforms, mouse)),
        ("jitter", std::mem::offset_of!(FrameUniforms, jitter)),
        ("padding_end", std::mem::offset_of!(FrameUniforms, padding_end)),
        ("options", std::mem::offset_of!(FrameUniforms, options)),
    ];
    let shader_offsets: Vec<(String, usize)> =
        members.iter().map(|member| (member.name.clone().unwrap_or_default(), member.offset as usize)).collect();
    let rust_offsets: Vec<(String, usize)> =
        rust_offsets.iter().map(|(name, offset)| (name.to_string(), *offset)).collect();
    assert_eq!(shader_offsets, rust_offsets, "field names and offsets of FrameUniforms");
}

/// The members of the struct named `name`: their names and offsets, and the
/// struct's size.
fn struct_members(module: &naga::Module, name: &str) -> (Vec<(String, usize)>, usize) {
    let (_, ty) = module.types.iter().find(|(_, ty)| ty.name.as_deref() == Some(name)).expect("the struct");
    let naga::TypeInner::Struct { members, span } = &ty.inner else { panic!("{name} is not a struct") };
    let members = members.iter().map(|member| (member.name.clone().unwrap_or_default(), member.offset as usize));
    (members.collect(), *span as usize)
}

#[test]
fn the_live_options_are_the_tables_uniform_keys_in_order() {
    let (module, _) = parse_and_validate(&assembled(), RAYTRACER_PATH);
    let (members, span) = struct_members(&module, "LiveOptions");
    assert_eq!(span, std::mem::size_of::<LiveUniforms>(), "size of LiveOptions");
    let uniform_keys: Vec<String> =
        OPTION_SPECS.iter().filter(|spec| spec.reach == Reach::Uniform).map(|spec| spec.key.to_lowercase()).collect();
    let named: Vec<String> = members.iter().map(|(name, _)| name.clone()).filter(|name| name != "padding").collect();
    assert_eq!(
        named, uniform_keys,
        "LiveOptions holds the keys that reach the shader as uniforms, in the table's order"
    );
    // Each key lands in its own field of LiveUniforms, at the offset the
    // shader reads: set one key to a value no default has, and exactly that
    // field holds it.
    for (index, spec) in OPTION_SPECS.iter().filter(|spec| spec.reach == Reach::Uniform).enumerate() {
        let spheres::config::ValueKind::Number { min, max } = spec.kind else { panic!("{} is no number", spec.key) };
        let value = min + (max - min) * 0.37;
        let mut builder = spheres::config::ConfigBuilder::new();
        builder.apply_override(&format!("{}={value}", spec.key)).expect("an in-range value");
        let options = builder.finish().expect("valid options");
        let live = LiveUniforms::of(&options);
        let floats: &[f32] = bytemuck::cast_slice(std::slice::from_ref(&live));
        let offset = members.iter().find(|(name, _)| *name == spec.key.to_lowercase()).expect("a member").1;
        assert_eq!(offset, index * 4, "{} at its place", spec.key);
        assert_eq!(floats[index], value as f32, "{} reaches its field", spec.key);
    }
}

/// The declaration of each binding in `module` as naga reads it: its type
/// in the terms of [`BindingKind`].
fn declared_kind(module: &naga::Module, variable: &naga::GlobalVariable) -> BindingKind {
    let struct_name = |ty: naga::Handle<naga::Type>| module.types[ty].name.clone().expect("a named struct");
    let leaked = |name: String| -> &'static str { Box::leak(name.into_boxed_str()) };
    match (&module.types[variable.ty].inner, variable.space) {
        (naga::TypeInner::Struct { span, .. }, naga::AddressSpace::Uniform) => {
            BindingKind::Uniform { wgsl_type: leaked(struct_name(variable.ty)), bytes: u64::from(*span) }
        }
        (naga::TypeInner::Struct { .. }, naga::AddressSpace::Storage { access }) => BindingKind::StorageBuffer {
            wgsl_type: leaked(struct_name(variable.ty)),
            read_only: !access.contains(naga::StorageAccess::STORE),
            min_bytes: 0,
        },
        (naga::TypeInner::Image { class: naga::ImageClass::Storage { format, access }, .. }, _) => {
            let format = match format {
                naga::StorageFormat::Rgba8Unorm => wgpu::TextureFormat::Rgba8Unorm,
                naga::StorageFormat::Rgba32Float => wgpu::TextureFormat::Rgba32Float,
                naga::StorageFormat::Rgba32Uint => wgpu::TextureFormat::Rgba32Uint,
                other => panic!("no binding has the storage format {other:?}"),
            };
            let access = match (access.contains(naga::StorageAccess::LOAD), access.contains(naga::StorageAccess::STORE))
            {
                (true, false) => wgpu::StorageTextureAccess::ReadOnly,
                (false, true) => wgpu::StorageTextureAccess::WriteOnly,
                _ => wgpu::StorageTextureAccess::ReadWrite,
            };
            BindingKind::StorageTexture { format, access }
        }
        (naga::TypeInner::Image { class: naga::ImageClass::Depth { .. }, .. }, _) => {
            BindingKind::Texture { depth: true }
        }
        (naga::TypeInner::Image { class: naga::ImageClass::Sampled { .. }, .. }, _) => {
            BindingKind::Texture { depth: false }
        }
        (other, space) => panic!("no binding is a {other:?} in {space:?}"),
    }
}

/// `module`'s bindings against `expected`: slot, variable and type, each
/// buffer at least as large as the minimum the layout asks for.
fn assert_declared_as(module: &naga::Module, expected: &[Binding], what: &str) {
    let mut declared: Vec<(u32, String, BindingKind)> = module
        .global_variables
        .iter()
        .filter_map(|(_, variable)| {
            let binding = variable.binding.as_ref()?;
            assert_eq!(binding.group, 0, "{what}: everything is in group 0");
            Some((binding.binding, variable.name.clone().expect("a named binding"), declared_kind(module, variable)))
        })
        .collect();
    declared.sort_by_key(|(slot, _, _)| *slot);
    assert_eq!(declared.len(), expected.len(), "{what}: {declared:?}");
    for ((slot, name, kind), binding) in declared.iter().zip(expected) {
        assert_eq!((*slot, name.as_str()), (binding.slot, binding.variable), "{what}");
        match (kind, binding.kind) {
            (
                BindingKind::StorageBuffer { wgsl_type, read_only, .. },
                BindingKind::StorageBuffer { wgsl_type: t, read_only: r, .. },
            ) => {
                assert_eq!((*wgsl_type, *read_only), (t, r), "{what}: {name}")
            }
            (declared, expected) => assert_eq!(*declared, expected, "{what}: {name}"),
        }
    }
}

#[test]
fn the_interfaces_bindings_and_formats_are_the_shaders() {
    // Every module the host assembles declares exactly the bindings of the
    // Rust values, with their types and formats: the raytracer for each
    // format its compute entry points write, and the copy pass.
    for output in COMPUTE_WRITES {
        let code = WgslSource::embedded().module_code(ModuleKind::Raytracer, output);
        let (module, _) = parse_and_validate(&code, RAYTRACER_PATH);
        assert_declared_as(
            &module,
            &bindings::raytracer_bindings(output),
            &format!("the raytracer writing {output:?}"),
        );
    }
    for target in COMPUTE_WRITES {
        let copy = WgslSource::embedded().module_code(ModuleKind::Copy, target);
        let (module, _) = parse_and_validate(&copy, shader::COPY_PATH);
        assert_declared_as(&module, &bindings::copy_bindings(target), &format!("the copy onto {target:?}"));
        for pass in [COPY, COPY_COMPUTE] {
            for entry in pass.entry.names() {
                assert!(module.entry_points.iter().any(|point| point.name == entry), "{entry} in the copy");
            }
        }
    }
    assert_eq!(
        bindings::PROBES.kind,
        BindingKind::StorageTexture { format: PROBE_FORMAT, access: wgpu::StorageTextureAccess::ReadOnly }
    );
    // Every pass of every way of tracing names an entry point of its module,
    // of its stage.
    let (module, _) = parse_and_validate(
        &WgslSource::embedded().module_code(ModuleKind::RaytracerWithVectorFullPath, FRAME_FORMAT),
        RAYTRACER_PATH,
    );
    for pass in Tracing::ALL.iter().flat_map(|tracing| tracing.passes()) {
        let stage = match pass.stage() {
            bindings::Stage::Fragment => naga::ShaderStage::Fragment,
            bindings::Stage::Compute => naga::ShaderStage::Compute,
        };
        for entry in pass.entry.names() {
            assert!(module.entry_points.iter().any(|point| point.name == entry && point.stage == stage), "{entry}");
        }
    }
}

#[test]
fn every_option_is_a_pipeline_constant_of_the_shader() {
    let (module, _) = parse_and_validate(&assembled(), RAYTRACER_PATH);
    let mut overrides: Vec<String> = module.overrides.iter().filter_map(|(_, o)| o.name.clone()).collect();
    let gpu = crate::common::gpu();
    let mut constants: Vec<String> =
        spheres::render::plan::render_plan::pipeline_constants(&Options::default(), &gpu.device)
            .iter()
            .map(|(name, _)| name.to_string())
            .collect();
    overrides.sort();
    constants.sort();
    assert_eq!(overrides, constants, "the shader's overrides and the constants the host sets");
}

#[test]
fn lavapipe_is_told_it_is_a_cpu_adapter() {
    // The shader takes the code that is faster on CPU SIMD only when told.
    let gpu = crate::common::gpu();
    let constants = spheres::render::plan::render_plan::pipeline_constants(&Options::default(), &gpu.device);
    let cpu = constants.iter().find(|(name, _)| *name == CPU_ADAPTER).map(|(_, value)| *value);
    let expected = if gpu.adapter.get_info().device_type == wgpu::DeviceType::Cpu { 1.0 } else { 0.0 };
    assert_eq!(cpu, Some(expected), "{}", gpu.adapter_description());
    if gpu.adapter.get_info().name.contains("llvmpipe") {
        assert_eq!(cpu, Some(1.0), "lavapipe is a CPU adapter");
    }
}
