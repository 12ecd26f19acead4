//! The controller on synthetic machines: frame times made by a formula
//! (a cost per traced pixel per configuration, a fixed cost, a scaled
//! frame's extra, noise, spikes, drift), so that each case says what the
//! controller must do and fails where it does otherwise.

use super::controller::BudgetController;
use super::errors::ErrorTable;
use super::point::{Config, Point, Samples, SCALE_LIMITS};
use super::policy::{AIM, SWITCH_GAIN};

/// A table over three configurations whose error halves with each
/// doubling of the scale, the costlier configurations more exact.
fn table() -> ErrorTable {
    let mut text = format!("# size: 100x100\n{}\n", super::errors::HEADER);
    for (samples, depth, error, ms) in [("1", 1, 0.4, 1.0), ("1", 8, 0.2, 2.0), ("grid", 8, 0.05, 12.0)] {
        for scale in [0.25, 0.5, 1.0, 2.0] {
            let flip = error / scale;
            let line = format!("{samples},{depth},{scale},{flip},{},{flip},{flip},{flip}\n", ms * scale * scale);
            text.push_str(&line);
        }
    }
    ErrorTable::parse(&text).unwrap()
}

fn config(samples: Samples, depth: u32) -> Config {
    Config { samples, depth }
}

/// A synthetic machine: `load` ms per traced pixel of relative cost 1
/// (true costs 1, 3 and 10: not the table's 1, 2 and 12).
fn frame_ms(point: Point, load: f64) -> f64 {
    let cost = match point.config {
        c if c == config(Samples::One, 1) => 1.0,
        c if c == config(Samples::One, 8) => 3.0,
        _ => 10.0,
    };
    load * cost * 100.0 * 100.0 * point.scale * point.scale
}

/// Runs `frames` frames on the synthetic machine; the points drawn.
fn run(controller: &mut BudgetController, frames: usize, load: f64) -> Vec<Point> {
    (0..frames)
        .map(|_| {
            let point = controller.point();
            controller.frame(frame_ms(point, load));
            point
        })
        .collect()
}

#[test]
fn it_settles_within_the_budget_and_then_stays() {
    let start = Point { config: config(Samples::One, 1), scale: 1.0 };
    let mut controller = BudgetController::new(10.0, &table(), start, (100, 100), None);
    run(&mut controller, 120, 0.001);
    let settled = controller.changes();
    let tail = run(&mut controller, 200, 0.001);
    assert_eq!(controller.changes(), settled, "no change once settled: {:?}", controller.point());
    let ms = frame_ms(tail[0], 0.001);
    assert!((8.0..=10.5).contains(&ms), "settled at {ms} ms for a 10 ms budget: {:?}", tail[0]);
    assert!(settled <= 12, "{settled} changes to settle");
}

#[test]
fn a_busier_machine_steps_down_and_a_quieter_one_back_up() {
    let start = Point { config: config(Samples::One, 8), scale: 1.0 };
    let mut controller = BudgetController::new(10.0, &table(), start, (100, 100), None);
    run(&mut controller, 150, 0.001);
    let calm = controller.point();
    let busy = run(&mut controller, 150, 0.004);
    let last = *busy.last().unwrap();
    assert!(frame_ms(last, 0.004) <= 10.5, "held under load: {last:?}");
    assert!(frame_ms(last, 0.001) < frame_ms(calm, 0.001) / 2.0, "stepped down: {calm:?} → {last:?}");
    run(&mut controller, 300, 0.001);
    let back = controller.point();
    assert!(frame_ms(back, 0.001) >= 0.8 * frame_ms(calm, 0.001), "stepped up again: {back:?} after {calm:?}");
}

#[test]
fn a_large_budget_buys_the_most_exact_point_and_a_tiny_one_the_cheapest() {
    let start = Point { config: config(Samples::One, 1), scale: 1.0 };
    let mut rich = BudgetController::new(1.0e6, &table(), start, (100, 100), None);
    run(&mut rich, 200, 0.001);
    assert_eq!(rich.point(), Point { config: config(Samples::Grid, 8), scale: SCALE_LIMITS.1 });
    let mut poor =
        BudgetController::new(1.0e-6, &table(), Point { config: config(Samples::Grid, 8), ..start }, (100, 100), None);
    run(&mut poor, 200, 0.001);
    assert_eq!(poor.point(), Point { config: config(Samples::One, 1), scale: SCALE_LIMITS.0 });
}

/// Where a budget settles short of the most exact point, the next more
/// exact one is predicted not to fit (that is why it was not taken); at
/// the most exact point there is none.
#[test]
fn the_next_more_exact_point_is_what_the_budget_cannot_afford() {
    let start = Point { config: config(Samples::One, 1), scale: 1.0 };
    let mut controller = BudgetController::new(10.0, &table(), start, (100, 100), None);
    assert_eq!(controller.next_more_exact(), None, "nothing learned before the first evaluation");
    run(&mut controller, 200, 0.001);
    let (next, error, predicted_ms) = controller.next_more_exact().expect("the table holds more exact points");
    assert!(error < SWITCH_GAIN * controller.error().unwrap(), "{next:?} at {error} against {:?}", controller.point());
    assert!(predicted_ms > AIM * 10.0, "{next:?} predicted at {predicted_ms} ms would fit the 10 ms budget");
    let mut rich = BudgetController::new(1.0e6, &table(), start, (100, 100), None);
    run(&mut rich, 200, 0.001);
    assert_eq!(rich.next_more_exact(), None, "{:?} is the most exact", rich.point());
}

#[test]
fn noisy_frames_inside_the_dead_band_change_nothing() {
    let start = Point { config: config(Samples::One, 8), scale: 1.0 };
    let mut controller = BudgetController::new(3.2, &table(), start, (100, 100), None);
    run(&mut controller, 2000, 0.0001);
    let (settled, point) = (controller.changes(), controller.point());
    // ±8 % around the settled time stays inside the band.
    for index in 0..400 {
        let noise = [0.92, 1.08, 1.0, 0.95, 1.05][index % 5];
        controller.frame(frame_ms(controller.point(), 0.0001) * noise);
    }
    assert_eq!(controller.changes(), settled, "{point:?} → {:?}", controller.point());
}

/// The grid costs more than the table says (300 ms at scale 1 here,
/// the table's ratios 180): it is measured before it is chosen, so once
/// measured the controller goes straight to a point within the budget
/// and stays, without trying the table's guess.
#[test]
fn a_configuration_dearer_than_the_table_says_is_measured_not_guessed() {
    let dear = |point: Point| {
        let ms = frame_ms(point, 0.001);
        if point.config.samples == Samples::Grid {
            ms * 3.0
        } else {
            ms
        }
    };
    let start = Point { config: config(Samples::One, 8), scale: 1.0 };
    let mut controller = BudgetController::new(250.0, &table(), start, (100, 100), None);
    while controller.calibrating().is_some() {
        controller.frame(dear(controller.point()));
    }
    let measured = controller.model().unwrap().per_pixel_ms(config(Samples::Grid, 8), 1.0);
    assert!((measured - 0.03).abs() < 1e-9, "the grid's 300 ms over 10 000 pixels: {measured}");
    let mut points = Vec::new();
    for _ in 0..400 {
        points.push(controller.point());
        controller.frame(dear(controller.point()));
    }
    assert!(points.iter().all(|point| dear(*point) <= 250.0 * 1.05), "within the budget from the start: {points:?}");
    assert!(controller.changes() <= 2, "{} changes: {points:?}", controller.changes());
}

/// Frames that cost 2.5 ms whatever their pixels (lavapipe's submission
/// and wait) on top of the pixels' cost: the controller learns the
/// fixed part, settles within a budget of 6 ms and stays.
#[test]
fn a_fixed_cost_per_frame_is_learned_and_the_budget_still_held() {
    let with_fixed = |point: Point| 2.5 + frame_ms(point, 0.0002);
    let start = Point { config: config(Samples::Grid, 8), scale: 1.0 };
    let mut controller = BudgetController::new(6.0, &table(), start, (100, 100), None);
    for _ in 0..300 {
        let point = controller.point();
        controller.frame(with_fixed(point));
    }
    let settled = controller.changes();
    let mut times = Vec::new();
    for _ in 0..200 {
        let point = controller.point();
        times.push(with_fixed(point));
        controller.frame(with_fixed(point));
    }
    assert_eq!(controller.changes(), settled, "steady: {:?}", controller.point());
    let ms = times[0];
    assert!((4.8..=6.3).contains(&ms), "{ms} ms for a 6 ms budget at {:?}", controller.point());
    // Frames at 1 and one other scale cannot tell a fixed cost from the
    // extra of scaled frames; what a scaled frame costs beyond its
    // pixels, the two together, is what it learns.
    let learned = controller.model().unwrap().scaled_overhead_ms();
    assert!((learned - 2.5).abs() < 0.3, "learned {learned} ms beyond the pixels of a scaled frame");
}

/// A frame traced at a scale other than 1 costs `extra_ms` more (its
/// own texture and the filter), and the error is lowest at 1 among
/// the scales near it, as in the shipped table: with a large extra
/// the controller keeps scale 1 and does not go back and forth across
/// it; with a small one it settles on a supersampling that fits.
#[test]
fn the_extra_cost_of_a_scaled_frame_is_learned_without_going_back_and_forth() {
    let one = config(Samples::One, 16);
    let mut text = format!("# size: 100x100\n{}\n", super::errors::HEADER);
    let errors = [(0.5, 0.033), (0.95, 0.0177), (1.0, 0.0148), (1.05, 0.016), (1.15, 0.0146)];
    for (scale, flip) in errors.into_iter().chain([(1.3, 0.0131), (1.5, 0.0119), (2.0, 0.0095)]) {
        text.push_str(&format!("1,16,{scale},{flip},{},{flip},{flip},{flip}\n", 30.0 * scale * scale));
    }
    let table = ErrorTable::parse(&text).unwrap();
    for (extra_ms, scaled_fits) in [(25.0, false), (5.0, true)] {
        let machine =
            |point: Point| 2.5 + if point.scale == 1.0 { 0.0 } else { extra_ms } + 30.0 * point.scale * point.scale;
        let start = Point { config: one, scale: 1.0 };
        let mut controller = BudgetController::new(60.0, &table, start, (100, 100), None);
        for _ in 0..200 {
            controller.frame(machine(controller.point()));
        }
        let settled = controller.changes();
        let mut drawn = Vec::new();
        for _ in 0..400 {
            drawn.push(controller.point());
            controller.frame(machine(controller.point()));
        }
        let point = controller.point();
        assert!(
            controller.changes() <= settled + 1,
            "extra {extra_ms} ms: {settled} → {}: {drawn:?}",
            controller.changes()
        );
        assert!(machine(point) <= 63.0, "extra {extra_ms} ms: {point:?} takes {} ms", machine(point));
        if scaled_fits {
            assert!((1.15..=1.3).contains(&point.scale), "extra {extra_ms} ms: {point:?}");
        } else {
            assert_eq!(point.scale, 1.0, "extra {extra_ms} ms: nothing more exact fits");
        }
    }
}

/// The shipped table on a noisy machine shaped like lavapipe at
/// 1000×563 for a 20 ms budget (a fixed and a scaled frame's extra
/// cost, each configuration dearer or cheaper than the table says,
/// frame times scattered by up to 30 % either way, every 23rd frame a
/// spike, the machine's speed drifting):
/// once settled, the configuration changes rarely, and the frames
/// hold the budget.
#[test]
fn on_a_noisy_machine_the_configuration_changes_rarely() {
    let table = ErrorTable::shipped();
    let size = super::synthetic_transients::SIZE;
    let mut noise = super::synthetic_transients::scatter(0.3);
    let start = Point { config: Config { samples: Samples::One, depth: 16 }, scale: 1.0 };
    let machine = |point: Point| super::synthetic_transients::lavapipe_like(point, size);
    let mut controller = BudgetController::new(20.0, table, start, size, None);
    let mut frame = |controller: &mut BudgetController, index: usize| {
        let spike = if index.is_multiple_of(23) { 1.6 } else { 1.0 };
        // The machine's speed drifts by a fifth over ten seconds.
        let drift = 1.0 + 0.2 * (index as f64 * std::f64::consts::TAU / 500.0).sin();
        let ms = machine(controller.point()) * noise() * spike * drift;
        controller.frame(ms);
        ms
    };
    for index in 0..500 {
        frame(&mut controller, index);
    }
    // A minute of 20 ms frames.
    let (mut configs, mut times) = (vec![controller.point().config], Vec::new());
    let settled = controller.changes();
    for index in 500..3500 {
        times.push(frame(&mut controller, index));
        if configs.last() != Some(&controller.point().config) {
            configs.push(controller.point().config);
        }
    }
    // Before the table's errors were interpolated between its scales,
    // DEPTH 4 and 16 took turns every second here, each ahead when
    // the noise put its scale just above 0.7 and the other's below.
    assert!(configs.len() <= 3, "{} configurations in a minute: {configs:?}", configs.len());
    // Following the drift takes a change of scale every second or so
    // (a tenth of the scale each way over five seconds, in steps of 2 %
    // or more); before decisions rested on the averaged cost, one
    // median's noise made 105 changes here.
    let changes = controller.changes() - settled;
    assert!(changes <= 90, "{changes} changes in a minute");
    let median = crate::statistics::median_of(&times);
    // While the machine is fast the frame rests at scale 1 under the
    // budget: the scales just above cost the scaled frame's 3 ms more.
    assert!((15.0..=21.0).contains(&median), "median {median} ms for a 20 ms budget at {:?}", controller.point());
}

#[test]
fn every_point_stays_within_the_limits() {
    for budget in [0.01, 0.5, 3.0, 20.0, 1.0e4] {
        let start = Point { config: config(Samples::Grid, 8), scale: 2.0 };
        let mut controller = BudgetController::new(budget, &table(), start, (100, 100), None);
        for point in run(&mut controller, 200, 0.001) {
            assert!((SCALE_LIMITS.0..=SCALE_LIMITS.1).contains(&point.scale), "{point:?}");
            assert!(table().error(point.config, 1.0).is_some(), "a configuration of the table: {point:?}");
        }
    }
}
