//! A soak: thousands of offscreen frames on one renderer, with memory use
//! flat once warm.

use spheres::config::Options;
use spheres::render::OffscreenRenderer;

/// Resident memory of this process in KiB, from /proc.
fn resident_kib() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").expect("/proc/self/status (Linux)");
    status
        .lines()
        .find_map(|line| line.strip_prefix("VmRSS:"))
        .and_then(|value| value.trim().trim_end_matches("kB").trim().parse().ok())
        .expect("a VmRSS line")
}

#[test]
fn three_thousand_frames_with_flat_memory() {
    let gpu = crate::common::gpu();
    let options = Options { antialiasing_enabled: false, ..Options::default() };
    let mut renderer = OffscreenRenderer::new(&gpu, &options, (32, 18)).unwrap();
    let mut checksum = 0u64;
    let mut render = |index: u32| {
        let image =
            renderer.render(&gpu, f64::from(index) / 60.0, [f32::from(index as u16 % 500), 0.0, 0.0, 0.0]).unwrap();
        checksum = checksum.wrapping_add(image.as_raw().iter().map(|&byte| u64::from(byte)).sum::<u64>());
    };
    // Warm up: allocators, driver caches and wgpu's pools settle.
    for index in 0..300 {
        render(index);
    }
    let warm = resident_kib();
    for index in 300..3300 {
        render(index);
    }
    let after = resident_kib();
    assert!(gpu.take_errors().is_empty());
    assert!(checksum > 0, "frames were rendered");
    let growth = after.saturating_sub(warm);
    eprintln!("resident memory: {warm} KiB after 300 frames, {after} KiB after 3300 (growth {growth} KiB)");
    // 3000 frames that each leaked even one 2 KiB frame buffer would add 6 MiB.
    assert!(growth < 4096, "memory grew by {growth} KiB over 3000 frames");
}
