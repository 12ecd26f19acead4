//! The config file and `--set`: defaults, overrides, and every kind of bad
//! input refused with a message that names where, which key and why.

use spheres::config::{self, ConfigBuilder, Options, Reach, OPTION_SPECS};

fn from_toml(text: &str) -> Result<Options, config::ConfigError> {
    let mut builder = ConfigBuilder::new();
    builder.apply_toml("test.toml", text)?;
    builder.finish()
}

fn error_of(text: &str) -> config::ConfigError {
    from_toml(text).expect_err("the config should be refused")
}

#[test]
fn an_empty_file_gives_the_original_defaults() {
    let options = from_toml("").unwrap();
    assert_eq!(options, Options::default());
    assert!(options.antialiasing_enabled);
    assert_eq!(options.depth, 3);
    assert_eq!(options.start_fov, 90.0);
    assert_eq!(options.variance_fov, 20.0);
    assert_eq!(options.camera_height, 2.0);
    assert_eq!(options.radius_of_camera_orbit, 5.0);
    assert_eq!(options.jump_height, 2.0);
}

#[test]
fn the_spec_defaults_are_the_struct_defaults() {
    let mut text = String::new();
    for spec in OPTION_SPECS {
        text.push_str(&format!("{} = {}\n", spec.key, spec.default));
    }
    assert_eq!(from_toml(&text).unwrap(), Options::default());
}

#[test]
fn the_shipped_example_is_current_and_gives_the_defaults() {
    let shipped = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/spheres.example.toml")).unwrap();
    assert_eq!(
        shipped,
        config::example_config(),
        "regenerate with: cargo run -- example-config > spheres.example.toml"
    );
    assert_eq!(from_toml(&shipped).unwrap(), Options::default());
}

#[test]
fn the_file_sets_every_key() {
    let options = from_toml(
        "ANTIALIASING_ENABLED = false\nDEPTH = 8\nSTART_FOV = 70\nVARIANCE_FOV = 5.5\n\
         CAMERA_HEIGHT = 1.5\nRADIUS_OF_CAMERA_ORBIT = 3\nJUMP_HEIGHT = 0.5\n\
         WALL_RADIUS = 1e6\nSAMPLE_GRID = 4\nANTIALIASING_MODE = \"adaptive\"\nANTIALIASING_THRESHOLD = 2.5\n\
         ANTIALIASING_DEBUG = true\nINTERSECTION = \"textbook\"\nMOUSE_MODE = \"original\"\nRENDER_SCALE = 0.5\n\
         PRESENT_MODE = \"mailbox\"\nMAX_FPS = 30\nFULLSCREEN = true\nFRAME_BUDGET_MS = 40\nPASS = \"compute\"\n",
    )
    .unwrap();
    assert_eq!(
        options,
        Options {
            antialiasing_enabled: false,
            depth: 8,
            start_fov: 70.0,
            variance_fov: 5.5,
            camera_height: 1.5,
            radius_of_camera_orbit: 3.0,
            jump_height: 0.5,
            wall_radius: 1e6,
            sample_grid: 4,
            antialiasing_mode: config::AntialiasingMode::Adaptive,
            antialiasing_threshold: 2.5,
            antialiasing_debug: true,
            intersection: config::Intersection::Textbook,
            shadow_rays_test_walls: false,
            mouse_mode: spheres::config::MouseMode::Original,
            render_scale: 0.5,
            present_mode: config::PresentMode::Mailbox,
            max_fps: 30.0,
            fullscreen: true,
            frame_budget_ms: 40.0,
            pass: config::TracePass::Compute,
        }
    );
}

#[test]
fn set_overrides_the_file_in_order() {
    let mut builder = ConfigBuilder::new();
    builder.apply_toml("test.toml", "DEPTH = 5\nANTIALIASING_ENABLED = true\n").unwrap();
    builder.apply_override("ANTIALIASING_ENABLED=false").unwrap();
    builder.apply_override("DEPTH=2").unwrap();
    builder.apply_override(" DEPTH = 7 ").unwrap();
    let options = builder.finish().unwrap();
    assert!(!options.antialiasing_enabled);
    assert_eq!(options.depth, 7);
}

#[test]
fn a_syntax_error_names_file_and_line() {
    let error = error_of("DEPTH = 3\nSTART_FOV = = 4\n");
    assert!(error.location.to_string().starts_with("test.toml:2:"), "{error}");
    assert!(error.message.contains("not valid TOML"), "{error}");
}

#[test]
fn an_unknown_key_is_named_with_a_suggestion() {
    let error = error_of("DEPTH = 3\nDEPHT = 4\n");
    assert_eq!(error.key.as_deref(), Some("DEPHT"));
    assert!(error.location.to_string().starts_with("test.toml:2:"), "{error}");
    assert!(error.message.contains("did you mean DEPTH?"), "{error}");
    assert!(error.message.contains("ANTIALIASING_ENABLED"), "lists the known keys: {error}");
}

#[test]
fn a_table_is_an_unknown_key() {
    let error = error_of("[camera]\nheight = 2\n");
    assert_eq!(error.key.as_deref(), Some("camera"));
    assert!(error.location.to_string().starts_with("test.toml:1:"), "{error}");
}

#[test]
fn a_wrong_type_is_named_with_the_expected_one() {
    let error = error_of("\nANTIALIASING_ENABLED = \"yes\"\n");
    assert!(error.location.to_string().starts_with("test.toml:2:"), "{error}");
    assert!(error.message.contains("ANTIALIASING_ENABLED = \"yes\""), "{error}");
    assert!(error.message.contains("true or false"), "{error}");
    let error = error_of("DEPTH = 2.5\n");
    assert!(error.message.contains("whole number from 1 to 16"), "{error}");
}

#[test]
fn out_of_range_values_name_key_value_and_range() {
    for (text, range) in [
        ("DEPTH = 0", "from 1 to 16"),
        ("DEPTH = 17", "from 1 to 16"),
        ("START_FOV = 200", "from 1.0 to 179.0"),
        ("START_FOV = 0", "from 1.0 to 179.0"),
        ("VARIANCE_FOV = -1", "from 0.0 to 89.0"),
        ("CAMERA_HEIGHT = 5", "from 0.05 to 4.95"),
        ("RADIUS_OF_CAMERA_ORBIT = 6", "from 0.0 to 5.0"),
        ("JUMP_HEIGHT = 4", "from 0.0 to 3.0"),
        ("START_FOV = nan", "from 1.0 to 179.0"),
        ("JUMP_HEIGHT = inf", "from 0.0 to 3.0"),
        ("WALL_RADIUS = 10", "from 100.0 to 100000000.0"),
        ("SAMPLE_GRID = 17", "from 0 to 16"),
    ] {
        let error = error_of(&format!("# comment\n{text}\n"));
        let key = text.split(' ').next().unwrap();
        assert_eq!(error.key.as_deref(), Some(key), "{error}");
        assert!(error.location.to_string().starts_with("test.toml:2:"), "{error}");
        assert!(error.message.contains(text), "names key and value: {error}");
        assert!(error.message.contains("out of range") && error.message.contains(range), "{error}");
    }
}

#[test]
fn intersection_takes_one_of_two_names() {
    let error = error_of("INTERSECTION = \"exact\"\n");
    assert!(error.message.contains("INTERSECTION = \"exact\" is not one of the choices"), "{error}");
    assert!(error.message.contains("\"robust\", \"textbook\""), "{error}");
    let error = error_of("INTERSECTION = 1\n");
    assert!(error.message.contains("wrong type"), "{error}");
    let mut builder = ConfigBuilder::new();
    builder.apply_override("INTERSECTION=textbook").unwrap();
    assert_eq!(builder.finish().unwrap().intersection, config::Intersection::Textbook);
}

#[test]
fn a_field_of_view_that_swings_out_of_range_is_refused() {
    let error = error_of("START_FOV = 170\n");
    assert!(error.message.contains("START_FOV = 170.0"), "{error}");
    assert!(error.message.contains("VARIANCE_FOV = 20.0 (default)"), "{error}");
    assert!(error.message.contains("190"), "says how far it swings: {error}");
    assert!(error.location.to_string().contains("test.toml line 1"), "{error}");
    assert!(from_toml("START_FOV = 170\nVARIANCE_FOV = 9\n").is_ok());
}

#[test]
fn bad_overrides_are_refused_with_the_argument_quoted() {
    let mut builder = ConfigBuilder::new();
    let error = builder.apply_override("DEPTH").unwrap_err();
    assert!(error.message.contains("KEY=VALUE"), "{error}");
    let error = builder.apply_override("DEPTH=abc").unwrap_err();
    assert_eq!(error.location.to_string(), "--set DEPTH=abc");
    assert!(error.message.contains("DEPTH = \"abc\" has the wrong type"), "{error}");
    let error = builder.apply_override("DEPTH=3..4").unwrap_err();
    assert!(error.message.contains("cannot read `3..4`"), "{error}");
    let error = builder.apply_override("DEPTH=0").unwrap_err();
    assert_eq!(error.message, error_of("DEPTH = 0\n").message, "the file's message, after the argument");
    let error = builder.apply_override("FOV=90").unwrap_err();
    assert!(error.message.contains("unknown key `FOV`"), "{error}");
}

#[test]
fn a_missing_config_file_is_an_error_naming_it() {
    let error = config::load(Some(std::path::Path::new("/nonexistent/spheres.toml")), &[]).unwrap_err();
    assert_eq!(error.location.to_string(), "/nonexistent/spheres.toml");
    assert!(error.message.contains("cannot read"), "{error}");
}

#[test]
fn pipeline_constants_carry_every_discrete_value() {
    let options = Options { antialiasing_enabled: false, depth: 6, jump_height: 1.25, ..Options::default() };
    let constants = options.pipeline_constants();
    assert!(constants.contains(&("ANTIALIASING_ENABLED", 0.0)));
    assert!(constants.contains(&("DEPTH", 6.0)));
    // A continuous key reaches the shader through the uniforms instead.
    assert!(!constants.iter().any(|(name, _)| *name == "JUMP_HEIGHT"));
    assert_eq!(spheres::render::LiveUniforms::of(&options).jump_height, 1.25);
    // Every config key that reaches the shader as a constant (not the
    // host's, nor the uniforms'), plus the test-only SHADOW_RAYS_TEST_WALLS.
    let mut names: Vec<&str> = constants.iter().map(|(name, _)| *name).collect();
    let mut expected: Vec<&str> = OPTION_SPECS
        .iter()
        .filter(|spec| spec.reach == Reach::Constant)
        .map(|spec| spec.key)
        .chain(["SHADOW_RAYS_TEST_WALLS"])
        .collect();
    names.sort_unstable();
    expected.sort_unstable();
    assert_eq!(names, expected);
    let uniform: Vec<&str> =
        OPTION_SPECS.iter().filter(|spec| spec.reach == Reach::Uniform).map(|spec| spec.key).collect();
    assert_eq!(
        uniform,
        [
            "START_FOV",
            "VARIANCE_FOV",
            "CAMERA_HEIGHT",
            "RADIUS_OF_CAMERA_ORBIT",
            "JUMP_HEIGHT",
            "ANTIALIASING_THRESHOLD"
        ],
        "the continuous keys but WALL_RADIUS are uniforms (docs/speed.md, \"Live options\")"
    );
}
