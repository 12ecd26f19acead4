//! The `spheres` binary as a user runs it: help, offscreen renders with
//! provenance, and clear refusals of bad input.

use crate::common::scratch_dir;
use std::process::{Command, Output};

fn spheres(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_spheres"))
        .args(args)
        .env("XDG_RUNTIME_DIR", std::env::var("XDG_RUNTIME_DIR").unwrap_or_else(|_| "/tmp".into()))
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .current_dir(std::env::temp_dir())
        .output()
        .expect("the spheres binary runs")
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

#[test]
fn every_command_has_help() {
    for args in [
        &["--help"][..],
        &["render", "--help"],
        &["window", "--help"],
        &["bench", "--help"],
        &["record", "--help"],
        &["serve", "--help"],
        &["export-web", "--help"],
        &["example-config", "--help"],
    ] {
        let output = spheres(args);
        assert!(output.status.success(), "{args:?}: {}", stderr(&output));
        let text = String::from_utf8_lossy(&output.stdout);
        assert!(text.contains("Usage:"), "{args:?}: {text}");
    }
    let text = String::from_utf8_lossy(&spheres(&["render", "--help"]).stdout).into_owned();
    assert!(text.contains("ANTIALIASING_ENABLED") && text.contains("--set"), "{text}");
}

#[test]
fn render_writes_a_png_that_says_how_to_render_it_again() {
    let scratch = scratch_dir("render");
    let dir = scratch.path();
    let first = dir.join("first.png");
    let output = spheres(&[
        "render",
        "--time",
        "2.5",
        "--mouse",
        "-120,40",
        "--size",
        "64x36",
        "--set",
        "DEPTH=2",
        "--out",
        first.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let image = image::open(&first).unwrap().to_rgba8();
    assert_eq!(image.dimensions(), (64, 36));

    let chunks = spheres::output::read_png_text(&first).unwrap();
    let get = |key: &str| chunks.iter().find(|(k, _)| k == key).map(|(_, v)| v.clone()).unwrap_or_default();
    assert_eq!(get("spheres.time"), "2.5");
    assert_eq!(get("spheres.mouse"), "-120,40,0,0", "a negative x (left of the window) is taken");
    assert_eq!(get("spheres.size"), "64x36");
    assert_eq!(get("spheres.DEPTH"), "2");
    assert!(get("spheres.adapter").contains("Vulkan"), "adapter: {}", get("spheres.adapter"));
    assert!(get("Software").starts_with("spheres "));

    // The recorded command, run again, gives the same pixels.
    let command = get("spheres.command");
    let second = dir.join("second.png");
    let mut args: Vec<String> = command.split_whitespace().skip(1).map(str::to_string).collect();
    args.extend(["--out".to_string(), second.to_str().unwrap().to_string()]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let output = spheres(&args);
    assert!(output.status.success(), "{command}: {}", stderr(&output));
    assert_eq!(image::open(&second).unwrap().to_rgba8(), image, "re-rendering from the provenance chunk");
}

#[test]
fn a_bad_config_is_refused_with_its_location_and_no_panic() {
    let scratch = scratch_dir("config");
    let dir = scratch.path();
    let config = dir.join("bad.toml");
    let refused = |setting: &str| spheres::config::refusal_of(setting).expect("a refused value");
    for (text, expected) in [
        ("DEPTH = 0\n", format!("bad.toml:1:1: {}", refused("DEPTH=0"))),
        ("\nSTART_FOV = 200\n", format!("bad.toml:2:1: {}", refused("START_FOV=200"))),
        ("DEPTH = [\n", "not valid TOML".to_string()),
        ("COLOUR = 1\n", format!("bad.toml:1:1: {}", refused("COLOUR=1"))),
        ("DEPTH = \"3\"\n", "wrong type".to_string()),
    ] {
        std::fs::write(&config, text).unwrap();
        for command in ["render", "window"] {
            let mut args = vec![command, "--config", config.to_str().unwrap()];
            if command == "render" {
                args.extend(["--out", "unused.png"]);
            }
            let output = spheres(&args);
            let message = stderr(&output);
            assert_eq!(output.status.code(), Some(1), "{command} with {text:?}: {message}");
            assert!(message.contains(&expected), "{command} with {text:?}: {message}");
            assert!(!message.contains("panicked"), "{message}");
        }
    }
}

#[test]
fn bad_arguments_are_refused_with_advice() {
    let refused = format!("--set DEPTH=99: {}", spheres::config::refusal_of("DEPTH=99").unwrap());
    for (args, expected) in [
        (&["render", "--size", "0x10", "--out", "x.png"][..], "has no area"),
        (&["render", "--size", "big", "--out", "x.png"], "WIDTHxHEIGHT"),
        (&["render", "--mouse", "1", "--out", "x.png"], "X,Y"),
        (&["render", "--time", "nan", "--out", "x.png"], "not a time"),
        (&["render", "--set", "DEPTH=99", "--out", "x.png"], refused.as_str()),
        (&["render", "--size", "100000x10", "--out", "x.png"], "width and height must each be from 1 to"),
    ] {
        let output = spheres(args);
        let message = stderr(&output);
        assert!(!output.status.success(), "{args:?} should fail");
        assert!(message.contains(expected), "{args:?}: {message}");
        assert!(!message.contains("panicked"), "{message}");
    }
}

#[test]
fn a_write_that_fails_is_reported() {
    let output = spheres(&["render", "--size", "8x8", "--out", "/nonexistent-dir/frame.png"]);
    let message = stderr(&output);
    assert_eq!(output.status.code(), Some(1), "{message}");
    assert!(message.contains("/nonexistent-dir/frame.png"), "{message}");
}

#[test]
fn the_window_without_a_display_points_to_render() {
    let output = spheres(&[]);
    let message = stderr(&output);
    assert_eq!(output.status.code(), Some(1), "{message}");
    assert!(message.contains("no display") && message.contains("spheres render"), "{message}");
}

#[test]
fn bench_times_the_port_and_the_original_glsl_side_by_side() {
    let output = spheres(&["bench", "--size", "32x18", "--frames", "3", "--entry", "fragment", "--entry", "glsl"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = String::from_utf8_lossy(&output.stdout).into_owned();
    let ratio_line =
        text.lines().find(|line| line.starts_with("ratio Glsl/Fragment: ")).unwrap_or_else(|| panic!("{text}"));
    let ratio: f64 = ratio_line.trim_start_matches("ratio Glsl/Fragment: ").parse().unwrap();
    assert!(ratio > 0.0 && ratio.is_finite(), "{text}");
    assert!(text.contains("fragment: median_ms: ") && text.contains("glsl:    median_ms: "), "{text}");
    assert!(
        text.lines().last().unwrap().starts_with("median_ms_per_frame: "),
        "the last line stays for scripts: {text}"
    );
}

#[test]
fn serve_prints_its_address_and_answers_with_the_exported_files() {
    use std::io::{BufRead, BufReader, Read, Write};
    let mut child = Command::new(env!("CARGO_BIN_EXE_spheres"))
        .args(["serve", "--port", "0"])
        .stdout(std::process::Stdio::piped())
        .spawn()
        .expect("spheres serve starts");
    let mut first_line = String::new();
    let mut output = BufReader::new(child.stdout.take().unwrap());
    output.read_line(&mut first_line).unwrap();
    let get = |url: &str, path: &str| {
        let address = url.trim_start_matches("http://").split('/').next().unwrap().to_string();
        let mut stream = std::net::TcpStream::connect(address).expect("the server accepts connections");
        write!(stream, "GET {path} HTTP/1.0\r\n\r\n").unwrap();
        let mut answer = Vec::new();
        stream.read_to_end(&mut answer).unwrap();
        answer
    };
    let url =
        first_line.trim().strip_prefix("serving ").unwrap_or_else(|| panic!("first line: {first_line}")).to_string();
    let page = String::from_utf8(get(&url, "/?DEPTH=5")).unwrap();
    let description = String::from_utf8(get(&url, "/site.json")).unwrap();
    child.kill().ok();
    child.wait().ok();
    assert!(url.starts_with("http://127.0.0.1:") && url.ends_with('/'), "{url}");
    assert!(page.starts_with("HTTP/1.0 200") && page.contains("spheres.js"), "{page}");
    assert!(description.contains("\"key\":\"DEPTH\"") && description.contains("a whole number from 1 to 16"));
}

#[test]
fn serve_and_export_web_refuse_a_root_that_is_no_checkout() {
    for command in [&["serve", "--port", "0"][..], &["export-web", "/tmp/never-written"]] {
        let output = spheres(&[command, &["--root", "/nonexistent"]].concat());
        let message = stderr(&output);
        assert_eq!(output.status.code(), Some(1), "{message}");
        assert!(message.contains("web/index.html") && message.contains("--root"), "{message}");
    }
    assert!(!std::path::Path::new("/tmp/never-written").exists());
}

#[test]
fn export_web_writes_the_site_says_how_to_host_it_and_keeps_other_files() {
    let scratch = scratch_dir("export-web");
    let dir = scratch.path();
    let site = dir.join("the site");
    let output = spheres(&["export-web", site.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&output.stdout).into_owned();
    assert!(output.status.success(), "{}", stderr(&output));
    // The printed command pastes as it is, the folder's space quoted.
    let command = format!("python3 -m http.server -d '{}' 8000", site.display());
    assert!(text.contains(&command) && text.contains("in all"), "{text}");
    let mut written: Vec<String> =
        std::fs::read_dir(&site).unwrap().map(|entry| entry.unwrap().file_name().to_string_lossy().into()).collect();
    written.sort();
    let mut expected: Vec<String> = spheres::web::site_file_names().iter().map(|name| name.to_string()).collect();
    expected.sort();
    assert_eq!(written, expected);
    // A folder of someone else's files is not written into.
    let other = dir.join("other");
    std::fs::create_dir_all(&other).unwrap();
    std::fs::write(other.join("index.html"), "mine").unwrap();
    std::fs::write(other.join("notes.txt"), "mine").unwrap();
    let output = spheres(&["export-web", other.to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(1));
    assert!(stderr(&output).contains("notes.txt"), "{}", stderr(&output));
    assert_eq!(std::fs::read_to_string(other.join("index.html")).unwrap(), "mine");
}

/// `cargo install` into a fresh root, then the installed binary run from
/// another folder with the checkout out of its reach (a private mount
/// namespace with an empty folder over it, where the test may make one):
/// `serve` and `export-web` still serve and write the whole page, from
/// the copies built into the binary.
#[test]
fn an_installed_binary_serves_and_exports_the_page_away_from_the_checkout() {
    let scratch = scratch_dir("install");
    let dir = scratch.path();
    let checkout = env!("CARGO_MANIFEST_DIR");
    // The test build's own target folder, so that nothing is compiled again.
    let target = std::path::Path::new(env!("CARGO_BIN_EXE_spheres")).parent().unwrap().parent().unwrap();
    let installed = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
        .args(["install", "--path", checkout, "--debug", "--offline", "--locked", "--quiet", "--root"])
        .arg(dir.join("root"))
        .arg("--target-dir")
        .arg(target)
        .output()
        .expect("cargo runs");
    assert!(installed.status.success(), "cargo install: {}", String::from_utf8_lossy(&installed.stderr));
    let binary = dir.join("root/bin/spheres");
    let elsewhere = dir.join("elsewhere");
    std::fs::create_dir_all(&elsewhere).unwrap();
    // serve answers one request for the page and one for the shader, then
    // the shell stops it; export-web writes the site.
    let script = r#"
        set -e
        "$1" export-web site > export.txt
        "$1" serve --port 0 > serve.txt & server=$!
        trap 'kill $server 2>/dev/null' EXIT
        for _ in $(seq 50); do grep -q serving serve.txt && break; sleep 0.1; done
        port=$(sed -n 's#serving http://127.0.0.1:\([0-9]*\)/#\1#p' serve.txt)
        python3 -c 'import sys, urllib.request; [sys.stdout.write(str(len(urllib.request.urlopen(f"http://127.0.0.1:{sys.argv[1]}/{name}").read())) + " ") for name in sys.argv[2:]]' "$port" index.html raytracer.wgsl site.json > fetched.txt
    "#;
    let script_file = dir.join("away.sh");
    std::fs::write(&script_file, script).unwrap();
    let hidden = Command::new("unshare")
        .args(["-m", "sh", "-c", "mount -t tmpfs none \"$0\" && test ! -e \"$0/web\" && exec sh \"$1\" \"$2\""])
        .arg(checkout)
        .arg(&script_file)
        .arg(&binary)
        .current_dir(&elsewhere)
        .output();
    let hid_the_checkout = hidden.as_ref().is_ok_and(|output| output.status.success());
    if !hid_the_checkout {
        eprintln!("no private mount namespace here ({hidden:?}); running the installed binary beside the checkout");
        let output = Command::new("sh").arg(&script_file).arg(&binary).current_dir(&elsewhere).output().unwrap();
        assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    }
    let export = std::fs::read_to_string(elsewhere.join("export.txt")).unwrap();
    assert!(export.contains("the copies built into this binary"), "{export}");
    for file in spheres::web::site_files(&spheres::web::SiteSource::Embedded).unwrap() {
        let written = std::fs::read(elsewhere.join("site").join(file.name)).unwrap();
        assert_eq!(written, file.bytes, "{}", file.name);
    }
    let fetched = std::fs::read_to_string(elsewhere.join("fetched.txt")).unwrap();
    let sizes: Vec<usize> = fetched.split_whitespace().map(|size| size.parse().unwrap()).collect();
    assert_eq!(sizes.len(), 3, "{fetched}");
    assert!(sizes.iter().all(|size| *size > 1000), "the page, the shader and site.json: {fetched}");
}

#[test]
fn bench_times_one_configuration_through_each_entry_point() {
    for (entry, name) in [
        ("fragment", "Fragment"),
        ("compute", "Compute"),
        ("adaptive", "Adaptive"),
        ("adaptive-compute", "AdaptiveCompute"),
        ("window", "Window"),
    ] {
        let output = spheres(&["bench", "--size", "32x18", "--frames", "3", "--entry", entry, "--set", "DEPTH=2"]);
        assert!(output.status.success(), "{entry}: {}", stderr(&output));
        let text = String::from_utf8_lossy(&output.stdout).into_owned();
        let last = text.lines().last().unwrap_or_default();
        let value: f64 = last
            .strip_prefix("median_ms_per_frame: ")
            .and_then(|number| number.parse().ok())
            .unwrap_or_else(|| panic!("{entry}: last line is not median_ms_per_frame: {text}"));
        assert!(value > 0.0 && value.is_finite(), "{entry}: {text}");
        assert!(text.contains("DEPTH=2") && text.contains(&format!("entry: {name},")), "{text}");
        assert!(text.contains(&format!("\n{entry}:")), "{entry}: no line of times: {text}");
    }
}

#[test]
fn bench_sweep_writes_table_csv_and_chart() {
    let scratch = scratch_dir("sweep");
    let dir = scratch.path();
    let output = spheres(&[
        "bench",
        "--sweep",
        "--size",
        "16x9",
        "--frames",
        "1",
        "--reference-grid",
        "2",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let table = std::fs::read_to_string(dir.join("results.md")).unwrap();
    assert!(table.contains("| samples per pixel | 64 spp, DEPTH 3 | 16×9 | 64 |"), "{table}");
    assert!(table.contains("★"), "a Pareto front is marked: {table}");
    let csv = std::fs::read_to_string(dir.join("results.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert!(rows[0].starts_with("group,name,width,height,samples_per_pixel"), "{csv}");
    assert_eq!(rows.len() - 1, spheres::measure::sweep::default_cases((16, 9)).len(), "one CSV row per case");
    let chart = image::open(dir.join("tradeoff.png")).unwrap().to_rgb8();
    assert!(chart.width() >= 800 && chart.height() >= 500);

    // --chart-only draws the same chart again from the files, measuring nothing.
    std::fs::remove_file(dir.join("tradeoff.png")).unwrap();
    let output = spheres(&["bench", "--sweep", "--out", dir.to_str().unwrap(), "--chart-only"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let redrawn = image::open(dir.join("tradeoff.png")).unwrap().to_rgb8();
    let drawn = chart.pixels().filter(|pixel| pixel.0 != [255, 255, 255]).count();
    let differing = chart.pixels().zip(redrawn.pixels()).filter(|(a, b)| a != b).count();
    // The CSV keeps times to 4 decimals, coarse for frames of 16×9 pixels:
    // their dots move by a few pixels, and the labels with them.
    assert!(differing * 10 < drawn, "{differing} of the {drawn} drawn pixels differ from the sweep's own chart");
    // Without the results there is nothing to draw from.
    std::fs::remove_dir_all(dir).unwrap();
    let output = spheres(&["bench", "--sweep", "--out", dir.to_str().unwrap(), "--chart-only"]);
    assert!(!output.status.success());
    assert!(
        stderr(&output).contains("results.csv") && stderr(&output).contains("spheres bench --sweep --out DIR"),
        "{}",
        stderr(&output)
    );
}

#[test]
fn record_writes_every_frame_at_a_fixed_step() {
    let scratch = scratch_dir("record");
    let dir = scratch.path();
    let frames = dir.join("frames");
    let output = spheres(&[
        "record",
        "--from",
        "2",
        "--to",
        "2.5",
        "--fps",
        "8",
        "--size",
        "32x18",
        "--out",
        frames.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let mut names: Vec<String> = std::fs::read_dir(&frames)
        .unwrap()
        .map(|entry| entry.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, (0..4).map(|i| format!("frame-{i:06}.png")).collect::<Vec<_>>(), "0.5 s at 8 fps");
    // Frame 3 is at 2 + 3/8 s, and `spheres render` at that time draws it.
    let third = frames.join("frame-000003.png");
    let chunks = spheres::output::read_png_text(&third).unwrap();
    assert!(chunks.iter().any(|(k, v)| k == "spheres.time" && v == "2.375"), "{chunks:?}");
    let single = dir.join("single.png");
    let output = spheres(&["render", "--time", "2.375", "--size", "32x18", "--out", single.to_str().unwrap()]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert_eq!(image::open(&third).unwrap().to_rgba8(), image::open(&single).unwrap().to_rgba8());
    // --to is not included, even where the step does not add up exactly.
    let tenths = dir.join("tenths");
    let output = spheres(&[
        "record",
        "--from",
        "0.1",
        "--to",
        "0.4",
        "--fps",
        "10",
        "--size",
        "8x8",
        "--out",
        tenths.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert_eq!(std::fs::read_dir(&tenths).unwrap().count(), 3, "0.1, 0.2 and 0.3, not 0.4");
    let output = spheres(&["record", "--from", "3", "--to", "1", "--out", frames.to_str().unwrap()]);
    assert!(stderr(&output).contains("must be later"), "{}", stderr(&output));
}

#[test]
fn render_takes_a_shader_file_and_reports_its_errors_with_file_line_and_column() {
    let scratch = scratch_dir("shader");
    let dir = scratch.path();
    // `spheres shader` prints the built-in shader, the starting point of a
    // --shader file.
    let printed = spheres(&["shader"]);
    assert!(printed.status.success(), "{}", stderr(&printed));
    let shipped = String::from_utf8(printed.stdout).unwrap();
    assert_eq!(shipped, spheres::render::WgslSource::embedded().listing());
    let background = "const BACKGROUND_COLOUR: vec3<f32> = vec3<f32>(0.2, 0.2, 0.2);";
    assert!(shipped.contains(background));
    // A variant whose rays all miss is the background colour alone.
    let variant = dir.join("variant.wgsl");
    let no_walls =
        shipped.replace(background, "const BACKGROUND_COLOUR: vec3<f32> = vec3<f32>(1.0, 0.0, 1.0);").replace(
            "fn closest_hit(scene: Scene, origin: vec3<f32>, direction: vec3<f32>) -> Hit {",
            "fn closest_hit(scene: Scene, origin: vec3<f32>, direction: vec3<f32>) -> Hit {\n    return Hit(-1, NO_HIT, scene_sphere(scene, 0u));",
        );
    std::fs::write(&variant, no_walls).unwrap();
    let out = dir.join("variant.png");
    let output =
        spheres(&["render", "--size", "8x8", "--shader", variant.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(output.status.success(), "{}", stderr(&output));
    let image = image::open(&out).unwrap().to_rgba8();
    assert!(image.pixels().all(|pixel| pixel.0 == [255, 0, 255, 255]), "the variant shader was not used");

    let broken = dir.join("broken.wgsl");
    std::fs::write(&broken, shipped.replacen("fn trace(", "fn trace(;", 1)).unwrap();
    let output =
        spheres(&["render", "--size", "8x8", "--shader", broken.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    let message = stderr(&output);
    assert_eq!(output.status.code(), Some(1), "{message}");
    let line = shipped.lines().position(|line| line.starts_with("fn trace(")).unwrap() + 1;
    assert!(message.contains(&format!("broken.wgsl:{line}:10")), "names file, line and column: {message}");
    assert!(message.contains("expected identifier"), "{message}");
}

#[test]
fn no_vulkan_driver_is_one_line_naming_the_package() {
    let output = Command::new(env!("CARGO_BIN_EXE_spheres"))
        .args(["render", "--size", "8x8", "--out", "unused.png"])
        .env("VK_ICD_FILENAMES", "/nonexistent/icd.json")
        .env("VK_DRIVER_FILES", "/nonexistent/icd.json")
        .env("WGPU_BACKEND", "vulkan")
        .env_remove("RUST_LOG")
        .current_dir(std::env::temp_dir())
        .output()
        .unwrap();
    let message = stderr(&output);
    assert_eq!(output.status.code(), Some(1), "{message}");
    assert_eq!(message.trim().lines().count(), 1, "one line: {message}");
    assert!(message.contains("no GPU adapter found") && message.contains("mesa-vulkan-drivers"), "{message}");
}

#[test]
fn the_help_names_the_window_keys_and_the_player_options() {
    let output = spheres(&["--help"]);
    assert!(output.status.success());
    let help = String::from_utf8_lossy(&output.stdout);
    for wanted in ["RENDER_SCALE", "PRESENT_MODE", "MAX_FPS", "ANTIALIASING_MODE", "P options panel", "Left/Right seek"]
    {
        assert!(help.contains(wanted), "--help lacks {wanted}: {help}");
    }
}
