//! The frame budget and the options panel in the real window, under Xvfb
//! with lavapipe at 1000×563: the budget holds its frames near the budget
//! and T switches it; the panel costs the cheapest frame little; after the
//! panel was open for a while the budget comes back to the point it held.
//!
//! Timed, so each needs the machine to itself: beside the other tests on
//! two cores the title swung from 34 to 78 ms. `scripts/test.sh` runs them
//! alone after the rest (`cargo test --test suite -- --ignored`).

use crate::common::scratch_dir;
use crate::xvfb::*;
use std::time::{Duration, Instant};

const SIZE: &str = "1000x563";

/// The title's median frame times, read every half second for `seconds`.
fn title_times(xvfb: &Xvfb, window: &str, seconds: u64) -> Vec<f64> {
    let end = Instant::now() + Duration::from_secs(seconds);
    let mut times = Vec::new();
    while Instant::now() < end {
        std::thread::sleep(Duration::from_millis(500));
        times.extend(title_frame_ms(xvfb, window));
    }
    times
}

/// The table's error of the budget's point, as the title shows it (`budget
/// 33 ms: 1 spp, DEPTH 12 at scale 1.00, FLIP 0.0148`).
fn title_error(xvfb: &Xvfb, window: &str) -> Option<f64> {
    let title = xvfb.xdotool(&["getwindowname", window]);
    let (_, after) = title.split_once(", FLIP ")?;
    after.split(' ').next()?.parse().ok()
}

/// Waits until the budget of `budget_ms` runs on measured costs: its
/// title names a point, not the measuring.
fn wait_for_budget(xvfb: &Xvfb, window: &str, budget_ms: u32) {
    let running = format!("budget {budget_ms} ms: ");
    wait_until(Duration::from_secs(120), "the budget to measure this adapter's costs", || {
        let title = xvfb.xdotool(&["getwindowname", window]);
        title.contains(&running) && !title.contains("measuring")
    });
}

/// The window at [`SIZE`] under a budget of `budget_ms`, logging its
/// moves, once it runs on the costs it measured and has had ten seconds
/// to settle.
fn settled_under_budget(xvfb: &Xvfb, dir: &std::path::Path, budget_ms: u32) -> Demo {
    let log = [("RUST_LOG", "spheres=info")];
    let budget = format!("FRAME_BUDGET_MS={budget_ms}");
    let demo = Demo::launch(xvfb, &["--size", SIZE, "--set", &budget], dir, &log);
    wait_for_budget(xvfb, &demo.window, budget_ms);
    std::thread::sleep(Duration::from_secs(10));
    demo
}

/// What the log's last move (before `until`, where given) says a larger
/// budget would buy next: its predicted ms (`None` where nothing is more
/// exact).
fn logged_next_ms(stderr: &str, budget_ms: u32, until: Option<&str>) -> Option<f64> {
    let before = until.and_then(|until| stderr.split(until).next()).unwrap_or(stderr);
    let last = before.lines().rfind(|line| line.contains(&format!("frame budget {budget_ms} ms: ")))?;
    let (_, next) = last.split_once("next more exact: ")?;
    next.rsplit_once(" at about ")?.1.trim_end_matches(" ms").parse().ok()
}

/// A budget held: the title's median `held` at most 15 % over the budget,
/// and at most 20 % under it unless the log's next more exact point (by
/// `logged_next_ms`) is predicted not to fit.
fn assert_held(held: f64, budget_ms: u32, times: &[f64], stderr: &str, until: Option<&str>) {
    let budget = f64::from(budget_ms);
    assert!(held <= 1.15 * budget, "{held:.1} ms against a {budget_ms} ms budget: {times:?}; the log: {stderr}");
    if held < 0.8 * budget {
        let next = logged_next_ms(stderr, budget_ms, until);
        eprintln!("{held:.1} ms held; the next more exact point predicted at {next:?} ms");
        assert!(
            next.is_none_or(|ms| ms > spheres::budget::AIM * budget),
            "{held:.1} ms held under {budget_ms} ms while a more exact point was predicted at {next:?} ms: {stderr}"
        );
    }
}

/// At 1000×563 under a 20 ms budget the title's median after ten seconds
/// of settling lies within +15 % of it and within −20 %, or, where it holds
/// more than a fifth unspent, the log's next more exact point is predicted
/// not to fit (a hole in the front: on lavapipe at this size one sample a
/// pixel at scale 1 takes 13 to 27 ms depending on the machine's speed, and
/// the next scale up pays the scaled frame's filter, about 8 ms). T
/// switches the budget off (the seed's frame again) and on.
#[test]
#[ignore = "timed: needs the machine to itself; scripts/test.sh runs it alone after the rest"]
fn the_window_holds_a_frame_budget_and_t_switches_it() {
    let xvfb = Xvfb::start();
    let scratch = scratch_dir("window-budget");
    let mut demo = settled_under_budget(&xvfb, scratch.path(), 20);
    let window = demo.window.clone();
    let titles = title_times(&xvfb, &window, 6);
    let held = median_of(titles.clone());
    eprintln!("under a 20 ms budget the title's median: {held:.1} ms ({titles:?})");
    demo.press(&xvfb, "t");
    wait_until(Duration::from_secs(20), "the budget to go", || {
        !xvfb.xdotool(&["getwindowname", &window]).contains("budget 20 ms")
    });
    assert!(xvfb.xdotool(&["getwindowname", &window]).contains("AA on · DEPTH 3 ·"), "the seed's frame again");
    demo.press(&xvfb, "t");
    wait_for_budget(&xvfb, &window, 20);
    let stderr = demo.quit(&xvfb);
    // The moves up to T's restart.
    assert_held(held, 20, &titles, &stderr, Some("read from"));
    assert!(stderr.contains("frame budget 20 ms: "), "the controller's moves are logged: {stderr}");
    assert!(
        stderr.contains("frame budget: measuring what frames cost on llvmpipe")
            && stderr.contains("configurations in")
            && stderr.contains("kept in"),
        "the log says when it measures, how long it took and where it kept the costs: {stderr}"
    );
    // T started the budget again: its costs came from the kept file.
    assert!(stderr.contains("read from"), "{stderr}");
}

/// The cheapest frame (one sample a pixel, DEPTH 1, scale 0.25) with the
/// panel open and with the help overlay open takes at most 5 ms more (the
/// title's median), in phases taken in turns so that a machine whose speed
/// drifts weighs on both alike.
#[test]
#[ignore = "timed: needs the machine to itself; scripts/test.sh runs it alone after the rest"]
fn the_panel_and_the_help_cost_the_cheapest_frame_little() {
    let xvfb = Xvfb::start();
    let scratch = scratch_dir("window-panel-cost");
    let cheapest =
        ["--size", SIZE, "--set", "ANTIALIASING_ENABLED=false", "--set", "DEPTH=1", "--set", "RENDER_SCALE=0.25"];
    let mut demo = Demo::launch(&xvfb, &cheapest, scratch.path(), &[]);
    let window = demo.window.clone();
    let (mut closed, mut panel, mut help) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..2 {
        // The title's median covers the last frames: a second to forget
        // the phase before.
        std::thread::sleep(Duration::from_secs(1));
        closed.extend(title_times(&xvfb, &window, 3));
        for (key, times) in [("p", &mut panel), ("h", &mut help)] {
            demo.press(&xvfb, key);
            std::thread::sleep(Duration::from_secs(1));
            times.extend(title_times(&xvfb, &window, 3));
            demo.press(&xvfb, key);
        }
    }
    demo.quit(&xvfb);
    let (closed, panel, help) = (median_of(closed), median_of(panel), median_of(help));
    eprintln!("the cheapest frame: {closed:.1} ms, with the panel {panel:.1} ms, with the help {help:.1} ms");
    assert!(panel <= closed + 5.0, "the panel adds {:.1} ms to {closed:.1}", panel - closed);
    assert!(help <= closed + 5.0, "the help adds {:.1} ms to {closed:.1}", help - closed);
}

/// Under a 33 ms budget, the panel open for ten seconds (the budget steps
/// down while it costs more) and closed again: twenty seconds later the
/// point's error is at most 1.15× the one held before, and the title's
/// median within +15 % of the budget and within −20 %, or, where more than
/// a fifth is left, the log's next more exact point is predicted not to fit
/// (on lavapipe one sample at scale 1 takes 26 to 28 ms here, and the next
/// more exact point pays the scaled frame's filter).
#[test]
#[ignore = "timed: needs the machine to itself; scripts/test.sh runs it alone after the rest"]
fn after_the_panel_closes_the_budget_comes_back() {
    let xvfb = Xvfb::start();
    let scratch = scratch_dir("window-budget-panel");
    let mut demo = settled_under_budget(&xvfb, scratch.path(), 33);
    let window = demo.window.clone();
    let before = title_error(&xvfb, &window).expect("the title names the point's error");
    let held_before = median_of(title_times(&xvfb, &window, 5));
    demo.press(&xvfb, "p");
    std::thread::sleep(Duration::from_secs(10));
    demo.press(&xvfb, "p");
    std::thread::sleep(Duration::from_secs(20));
    let times = title_times(&xvfb, &window, 5);
    let after = title_error(&xvfb, &window).expect("the title names the point's error");
    let stderr = demo.quit(&xvfb);
    let held = median_of(times.clone());
    let next = logged_next_ms(&stderr, 33, None);
    eprintln!(
        "before the panel: FLIP {before} at {held_before:.1} ms; 20 s after it: FLIP {after} at {held:.1} ms \
         (next more exact predicted at {next:?} ms)"
    );
    assert!(after <= 1.15 * before, "FLIP {after} after the panel against {before} before it");
    assert_held(held, 33, &times, &stderr, None);
}
