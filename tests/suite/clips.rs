//! `spheres record` into clips, end to end through the binary: GIF decoded
//! here, MP4 and WebM through ffprobe and ffmpeg, raw frames on a pipe, and
//! the failures a user meets (a missing folder, no ffmpeg, Ctrl+C).

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use crate::common::{gpu, scratch_dir};
use spheres::config::Options;
use spheres::output::PALETTE_MEAN_ERROR_BOUND;
use spheres::render::OffscreenRenderer;

fn spheres_command() -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_spheres"));
    command.env("XDG_RUNTIME_DIR", std::env::var("XDG_RUNTIME_DIR").unwrap_or_else(|_| "/tmp".into()));
    command
}

fn record(dir: &Path, args: &[&str]) -> Output {
    spheres_command().arg("record").args(args).current_dir(dir).output().expect("the spheres binary runs")
}

/// The files in `dir`, hidden partial ones included.
fn files(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|entry| entry.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// The frame `spheres render --time 0 --size 96x54` draws.
fn first_frame() -> image::RgbaImage {
    let gpu = gpu();
    OffscreenRenderer::new(&gpu, &Options::default(), (96, 54)).unwrap().render(&gpu, 0.0, [0.0; 4]).unwrap()
}

fn largest_difference(a: &[u8], b: &[u8]) -> u8 {
    a.chunks_exact(4).zip(b.chunks_exact(4)).flat_map(|(p, q)| (0..3).map(move |c| p[c].abs_diff(q[c]))).max().unwrap()
}

fn mean_difference(a: &[u8], b: &[u8]) -> f64 {
    let total: u64 = a
        .chunks_exact(4)
        .zip(b.chunks_exact(4))
        .flat_map(|(p, q)| (0..3).map(move |c| u64::from(p[c].abs_diff(q[c]))))
        .sum();
    total as f64 / (a.len() / 4 * 3) as f64
}

/// Peak signal-to-noise ratio over RGB, in dB.
fn psnr(a: &[u8], b: &[u8]) -> f64 {
    let squares: f64 = a
        .chunks_exact(4)
        .zip(b.chunks_exact(4))
        .flat_map(|(p, q)| (0..3).map(move |c| (f64::from(p[c]) - f64::from(q[c])).powi(2)))
        .sum();
    let mse = squares / (a.len() / 4 * 3) as f64;
    10.0 * (255.0 * 255.0 / mse.max(1e-9)).log10()
}

#[test]
fn a_looped_gif_holds_one_period_and_its_first_frame_is_render_at_time_zero() {
    let scratch = scratch_dir("gif");
    let dir = scratch.path();
    let output = record(dir, &["--loop", "--fps", "10", "--size", "96x54", "--out", "clip.gif"]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert_eq!(files(dir), ["clip.gif"], "no partial file is left");
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options.read_info(std::fs::File::open(dir.join("clip.gif")).unwrap()).unwrap();
    assert_eq!((decoder.width(), decoder.height()), (96, 54));
    let mut frames = Vec::new();
    while let Some(frame) = decoder.read_next_frame().unwrap() {
        assert_eq!((frame.width, frame.height, frame.delay), (96, 54, 10), "whole frames, a tenth of a second each");
        frames.push(frame.buffer.to_vec());
    }
    // 2π seconds at 10 frames a second: round(62.83) = 63 frames.
    assert_eq!(frames.len(), 63);
    let expected = first_frame();
    let worst = largest_difference(&frames[0], expected.as_raw());
    let mean = mean_difference(&frames[0], expected.as_raw());
    eprintln!(
        "GIF's first frame against render --time 0: largest difference {worst} levels, mean {mean:.2}, PSNR {:.1} dB",
        psnr(&frames[0], expected.as_raw())
    );
    assert!(mean <= PALETTE_MEAN_ERROR_BOUND, "mean difference {mean}, more than the palette's bound");
    assert!(psnr(&frames[0], expected.as_raw()) >= 32.0);
    let text = String::from_utf8_lossy(&std::fs::read(dir.join("clip.gif")).unwrap()).into_owned();
    assert!(
        text.contains("spheres record --from=0 --loop --fps 10 --size 96x54"),
        "the comment says how to make it again"
    );
}

/// ffprobe's frame count and size of the first video stream.
fn probe(path: &Path) -> (u32, u32, u32) {
    let output = Command::new("ffprobe")
        .args(["-v", "error", "-count_frames", "-select_streams", "v:0"])
        .args(["-show_entries", "stream=nb_read_frames,width,height", "-of", "csv=p=0"])
        .arg(path)
        .output()
        .expect("ffprobe runs (scripts/test.sh installs ffmpeg)");
    let text = String::from_utf8_lossy(&output.stdout);
    let values: Vec<u32> = text.trim().split(',').map(|value| value.parse().unwrap()).collect();
    (values[0], values[1], values[2])
}

/// The first frame of a video, decoded to RGBA by ffmpeg.
fn decoded_first_frame(path: &Path) -> Vec<u8> {
    let output = Command::new("ffmpeg")
        .args(["-v", "error", "-i"])
        .arg(path)
        .args(["-frames:v", "1", "-f", "rawvideo", "-pix_fmt", "rgba", "-"])
        .output()
        .expect("ffmpeg runs");
    assert!(output.status.success(), "{}", stderr(&output));
    output.stdout
}

#[test]
fn looped_videos_hold_one_period_and_start_at_time_zero() {
    let scratch = scratch_dir("video");
    let dir = scratch.path();
    let expected = first_frame();
    for name in ["clip.mp4", "clip.webm"] {
        let output = record(dir, &["--loop", "--fps", "10", "--size", "96x54", "--out", name]);
        assert!(output.status.success(), "{name}: {}", stderr(&output));
        assert_eq!(probe(&dir.join(name)), (96, 54, 63), "{name}: width, height and frames");
        let frame = decoded_first_frame(&dir.join(name));
        assert_eq!(frame.len(), 96 * 54 * 4);
        let mean = mean_difference(&frame, expected.as_raw());
        let psnr = psnr(&frame, expected.as_raw());
        eprintln!("{name}'s first frame against render --time 0: mean difference {mean:.2} levels, PSNR {psnr:.1} dB");
        // 4:2:0 colour (at 96×54 a sphere's edge is a few chroma samples)
        // and the codec's quantisation: close, not exact.
        assert!(psnr >= 30.0, "{name}: PSNR {psnr} dB");
        let comment = Command::new("ffprobe")
            .args(["-v", "error", "-show_entries", "format_tags=comment", "-of", "csv=p=0"])
            .arg(dir.join(name))
            .output()
            .unwrap();
        assert!(String::from_utf8_lossy(&comment.stdout).contains("spheres record --from=0 --loop"), "{name}");
    }
    assert_eq!(files(dir), ["clip.mp4", "clip.webm"], "no partial file is left");
}

#[test]
fn the_loop_closes_on_its_first_frame() {
    use spheres::commands::record::{RecordRequest, Span};
    let request = RecordRequest {
        options: Options::default(),
        shader: spheres::render::WgslSource::embedded(),
        from: 0.5,
        span: Span::OnePeriod,
        fps: 10,
        size: (96, 54),
        mouse: [0.0; 4],
        out: PathBuf::from("-"),
        crf: None,
    };
    let (count, step) = request.frames().unwrap();
    assert_eq!(count, 63);
    // The frame after the last is the first one again, one period later.
    let after_last = request.frame_time(count, step);
    assert!((after_last - (0.5 + std::f64::consts::TAU)).abs() < 1e-12, "{after_last}");
    let gpu = gpu();
    let mut renderer = OffscreenRenderer::new(&gpu, &Options::default(), (96, 54)).unwrap();
    let first = renderer.render(&gpu, request.frame_time(0, step), [0.0; 4]).unwrap();
    let closing = renderer.render(&gpu, after_last, [0.0; 4]).unwrap();
    let last = renderer.render(&gpu, request.frame_time(count - 1, step), [0.0; 4]).unwrap();
    assert_eq!(largest_difference(first.as_raw(), closing.as_raw()), 0, "the clip repeats without a seam");
    assert_ne!(first, last, "and without a repeated frame");
}

#[test]
fn raw_frames_go_to_stdout_and_a_closed_pipe_ends_quietly() {
    let scratch = scratch_dir("raw");
    let dir = scratch.path();
    let output = record(dir, &["--from", "0", "--to", "0.3", "--fps", "10", "--size", "32x18", "--out", "-"]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert_eq!(output.stdout.len(), 3 * 32 * 18 * 4, "exactly three frames of RGBA");
    assert!(files(dir).is_empty());
    // A reader that takes 100 bytes and goes away.
    let mut child = spheres_command()
        .args(["record", "--from", "0", "--to", "20", "--fps", "30", "--size", "32x18", "--out", "-"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = vec![0u8; 100];
    std::io::Read::read_exact(child.stdout.as_mut().unwrap(), &mut first).unwrap();
    drop(child.stdout.take());
    let output = child.wait_with_output().unwrap();
    assert!(output.status.success(), "a closed pipe is a normal end: {:?} {}", output.status, stderr(&output));
    assert!(!stderr(&output).contains("panicked"), "{}", stderr(&output));
}

#[test]
fn a_clip_into_a_missing_folder_is_refused_and_leaves_nothing() {
    let scratch = scratch_dir("missing");
    let dir = scratch.path();
    for name in ["no/such/folder/clip.gif", "no/such/folder/clip.mp4"] {
        let output = record(dir, &["--loop", "--fps", "10", "--size", "32x18", "--out", name]);
        assert_eq!(output.status.code(), Some(1), "{name}");
        let message = stderr(&output);
        assert!(message.contains("no/such/folder") && message.contains("does not exist"), "{message}");
        assert!(!message.contains("panicked"), "{message}");
    }
    assert!(files(dir).is_empty(), "nothing was created: {:?}", files(dir));
    // A folder nobody may write in, even root: /proc.
    let output = record(dir, &["--loop", "--fps", "10", "--size", "32x18", "--out", "/proc/clip.gif"]);
    assert_eq!(output.status.code(), Some(1));
    assert!(stderr(&output).contains("cannot write /proc/"), "{}", stderr(&output));
}

#[test]
fn bad_clip_settings_are_refused_with_the_fix() {
    let scratch = scratch_dir("refusals");
    let dir = scratch.path();
    let cases: [(&[&str], &str); 5] = [
        (&["--loop", "--size", "33x18", "--out", "clip.mp4"], "try 34×18"),
        (&["--loop", "--size", "32x18", "--crf", "99", "--out", "clip.mp4"], "0 (lossless) to 51"),
        (&["--loop", "--size", "32x18", "--fps", "60", "--out", "clip.gif"], "at most 50 frames per second"),
        (&["--loop", "--size", "32x18", "--out", "clip.avi"], "not a clip format"),
        (&["--loop", "--to", "3", "--out", "clip.gif"], "cannot be used with"),
    ];
    for (args, expected) in cases {
        let output = record(dir, args);
        assert!(!output.status.success(), "{args:?}");
        assert!(stderr(&output).contains(expected), "{args:?}: {}", stderr(&output));
    }
    assert!(files(dir).is_empty(), "{:?}", files(dir));
}

#[test]
fn without_ffmpeg_a_video_names_the_package_and_a_gif_still_works() {
    let scratch = scratch_dir("no-ffmpeg");
    let dir = scratch.path();
    let run = |name: &str| {
        spheres_command()
            .args(["record", "--loop", "--fps", "5", "--size", "32x18", "--out", name])
            .env("PATH", "/nonexistent")
            .current_dir(dir)
            .output()
            .unwrap()
    };
    let video = run("clip.webm");
    assert_eq!(video.status.code(), Some(1));
    assert!(stderr(&video).contains("apt-get install ffmpeg"), "{}", stderr(&video));
    assert!(run("clip.gif").status.success());
    assert_eq!(files(dir), ["clip.gif"]);
}

#[test]
fn ctrl_c_stops_the_recording_and_leaves_no_partial_clip() {
    let scratch = scratch_dir("interrupt");
    let dir = scratch.path();
    let mut child = spheres_command()
        .args(["record", "--loop", "--fps", "30", "--size", "320x180", "--out", "clip.mp4"])
        .current_dir(dir)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait until ffmpeg has started on the partial file.
    let started = std::time::Instant::now();
    while !files(dir).iter().any(|name| name.contains(".partial-")) {
        assert!(started.elapsed().as_secs() < 60, "no partial file appeared");
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    // SIGINT, as the terminal sends it on Ctrl+C.
    unsafe { libc::kill(child.id() as i32, libc::SIGINT) };
    let status = child.wait().unwrap();
    let mut message = String::new();
    std::io::Read::read_to_string(child.stderr.as_mut().unwrap(), &mut message).unwrap();
    assert_eq!(status.code(), Some(130), "{message}");
    assert!(message.contains("stopped by Ctrl+C") && message.contains("removed"), "{message}");
    assert!(files(dir).is_empty(), "nothing is left: {:?}", files(dir));
}
