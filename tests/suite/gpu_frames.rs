//! Frames drawn on other adapters, checked here: `scripts/gpu-bench.sh`
//! renders every golden case through the fragment and the compute pass, and
//! three in adaptive mode, on the adapter it runs on; the frames live in
//! `tests/gpu-frames/ADAPTER/NAME__PASS.png`. Each must match its lavapipe
//! golden with lavapipe's thresholds and the f64 reference with its bounds,
//! and each adaptive frame its own adapter's grid frame within the adaptive
//! issue's bounds, as on lavapipe.

use std::path::{Path, PathBuf};

use crate::common::{compare_with_golden, within_adaptive_bounds, LAVAPIPE};
use crate::golden_frames;
use crate::reference_match::check_against_reference;
use spheres::measure::compare;

/// The adapters whose frames are kept, as folder names.
const ADAPTERS: [&str; 2] = ["nvidia-h100", "nvidia-h200"];
const PASSES: [&str; 2] = ["fragment", "compute"];

fn frames_dir(adapter: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests").join("gpu-frames").join(adapter)
}

fn load(adapter: &str, name: &str, pass: &str) -> image::RgbaImage {
    let path = frames_dir(adapter).join(format!("{name}__{pass}.png"));
    image::open(&path)
        .unwrap_or_else(|error| panic!("{}: {error} (scripts/gpu-bench.sh renders it)", path.display()))
        .to_rgba8()
}

#[test]
fn other_adapters_draw_the_golden_frames() {
    for adapter in ADAPTERS {
        for case in golden_frames::cases() {
            for pass in PASSES {
                let name = &case.name;
                let frame = load(adapter, name, pass);
                let label = format!("{adapter}_{name}__{pass}");
                let difference = compare_with_golden(name, &label, &frame, LAVAPIPE);
                eprintln!("{label} against the lavapipe golden: {difference}");
                check_against_reference(&frame, &case.options, case.time, case.mouse_x, &label);
            }
        }
    }
}

#[test]
fn other_adapters_adaptive_frames_match_their_grid() {
    for adapter in ADAPTERS {
        for case in golden_frames::cases().into_iter().filter(|case| case.adaptive_too) {
            let name = &case.name;
            let grid = load(adapter, name, "fragment");
            for pass in PASSES {
                let adapted = load(adapter, &format!("adaptive_{name}"), pass);
                let difference = compare::compare(&grid, &adapted, 2);
                eprintln!("{adapter} adaptive {name} ({pass}) against its grid frame: {difference}");
                assert!(within_adaptive_bounds(&difference), "{adapter} adaptive {name} ({pass}): {difference}");
            }
        }
    }
}
