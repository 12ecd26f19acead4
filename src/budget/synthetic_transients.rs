//! The controller through transients on a synthetic machine shaped like
//! lavapipe at 1000×563 with the shipped table: the options panel opened
//! for a while (a step up of every frame's time, and back down), a busy
//! machine for a few seconds (a spike), and the window resized and back.
//! After each it must come back, within seconds, to what a fresh start
//! chooses under the same conditions, and leave no more than a fifth of
//! the budget unspent where a more exact point is predicted to fit.

use super::controller::BudgetController;
use super::errors::ErrorTable;
use super::point::{Config, Point, Samples};

/// The window's size in the transient cases.
pub const SIZE: (u32, u32) = (1000, 563);

/// What a frame at `point` of `size` takes on a machine shaped like
/// lavapipe: 2.5 ms a frame and 8 ms more scaled, one sample a pixel at
/// `DEPTH` 16 and scale 1 at 1000×563 in 30 ms, each configuration dearer
/// or cheaper than the table says by up to a fifth.
pub fn lavapipe_like(point: Point, size: (u32, u32)) -> f64 {
    let table = ErrorTable::shipped();
    let one_16 = table.relative_cost(Config { samples: Samples::One, depth: 16 });
    let off = 1.0 + 0.2 * (f64::from(point.config.depth) * 0.7).sin();
    let pixels = f64::from(size.0) * f64::from(size.1) * point.scale * point.scale;
    let extra = if point.scale == 1.0 { 0.0 } else { 8.0 };
    2.5 + extra + 27.5 * table.relative_cost(point.config) / one_16 * off * pixels / (1000.0 * 563.0)
}

/// A deterministic scatter (xorshift), log-uniform within a factor of
/// e^±`spread`.
pub fn scatter(spread: f64) -> impl FnMut() -> f64 {
    let mut state = 0x9e37_79b9_7f4a_7c15_u64;
    move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        let unit = (state >> 11) as f64 / (1u64 << 53) as f64;
        (spread * (2.0 * unit - 1.0)).exp()
    }
}

const BUDGET_MS: f64 = 33.0;

/// What happens to the machine for a while.
#[derive(Debug, Clone, Copy)]
enum Transient {
    /// The panel drawn over each frame: this many ms more.
    Panel(f64),
    /// A busy machine: every frame this many times slower.
    Busy(f64),
    /// The window at another size.
    Resized((u32, u32)),
}

/// The machine's frame at `point` during `transient` (if any), scattered.
fn frame(point: Point, transient: Option<Transient>, noise: &mut impl FnMut() -> f64) -> f64 {
    let ms = match transient {
        None => lavapipe_like(point, SIZE),
        Some(Transient::Panel(extra)) => lavapipe_like(point, SIZE) + extra,
        Some(Transient::Busy(factor)) => factor * lavapipe_like(point, SIZE),
        Some(Transient::Resized(size)) => lavapipe_like(point, size),
    };
    ms * noise()
}

/// Runs `frames` frames; the points drawn and their times.
fn run(
    controller: &mut BudgetController,
    frames: usize,
    transient: Option<Transient>,
    noise: &mut impl FnMut() -> f64,
) -> Vec<(Point, f64)> {
    let size = match transient {
        Some(Transient::Resized(size)) => size,
        _ => SIZE,
    };
    controller.set_size(size);
    (0..frames)
        .map(|_| {
            let point = controller.point();
            let ms = frame(point, transient, noise);
            controller.frame(ms);
            (point, ms)
        })
        .collect()
}

fn start() -> Point {
    Point { config: Config { samples: Samples::Grid, depth: 3 }, scale: 1.0 }
}

/// The table's error of `point`.
fn error(point: Point) -> f64 {
    ErrorTable::shipped().error(point.config, point.scale).expect("a point of the table")
}

/// The point a fresh start settles on, and its frames' median.
fn fresh() -> (Point, f64) {
    let mut controller = BudgetController::new(BUDGET_MS, ErrorTable::shipped(), start(), SIZE, None);
    let mut noise = scatter(0.1);
    run(&mut controller, 600, None, &mut noise);
    let tail = run(&mut controller, 100, None, &mut noise);
    (controller.point(), crate::statistics::median_of(&tail.iter().map(|(_, ms)| *ms).collect::<Vec<_>>()))
}

/// Each transient for ten seconds of frames, then five seconds as
/// before: the point's error is within 1.15× of a fresh start's, and the
/// frames' median within the budget and no more than a tenth under the
/// fresh start's (unless the point is more exact). (Here a fresh start leaves a quarter of the budget, as on
/// lavapipe at 1000×563: the next more exact point, past the scaled
/// frame's 8 ms, does not fit.)
#[test]
fn after_a_transient_it_comes_back_to_what_a_fresh_start_chooses() {
    let (fresh_point, fresh_ms) = fresh();
    for transient in [Transient::Panel(15.0), Transient::Busy(2.5), Transient::Resized((1600, 900))] {
        let mut noise = scatter(0.1);
        let mut controller = BudgetController::new(BUDGET_MS, ErrorTable::shipped(), start(), SIZE, None);
        run(&mut controller, 600, None, &mut noise);
        let before = controller.point();
        let during = run(&mut controller, 300, Some(transient), &mut noise);
        let held: Vec<f64> = during[200..].iter().map(|(_, ms)| *ms).collect();
        let held_ms = crate::statistics::median_of(&held);
        assert!(held_ms <= 1.1 * BUDGET_MS, "{transient:?}: {held_ms} ms while it lasts, at {:?}", controller.point());
        let after = run(&mut controller, 150, None, &mut noise);
        let tail: Vec<f64> = after[100..].iter().map(|(_, ms)| *ms).collect();
        let (point, ms) = (controller.point(), crate::statistics::median_of(&tail));
        let describe =
            || format!("{transient:?}: before {before:?}, after {point:?} at {ms} ms, fresh {fresh_point:?}");
        assert!(error(point) <= 1.15 * error(fresh_point), "{}", describe());
        // As much of the budget as a fresh start spends, unless more
        // exactly for less.
        let spent = ms >= 0.9 * fresh_ms || error(point) <= error(fresh_point);
        assert!(spent && ms <= 1.05 * BUDGET_MS, "{}", describe());
    }
}

/// Where the frames leave more than a fifth of the budget, nothing more
/// exact is predicted to fit.
#[test]
fn no_fifth_of_the_budget_is_left_while_a_more_exact_point_fits() {
    for budget_ms in [12.0, 20.0, 33.0, 60.0, 120.0] {
        let mut noise = scatter(0.05);
        let mut controller = BudgetController::new(budget_ms, ErrorTable::shipped(), start(), SIZE, None);
        run(&mut controller, 600, None, &mut noise);
        let tail = run(&mut controller, 100, None, &mut noise);
        let ms = crate::statistics::median_of(&tail.iter().map(|(_, ms)| *ms).collect::<Vec<_>>());
        if ms < 0.8 * budget_ms {
            let model = controller.model().unwrap();
            let table = ErrorTable::shipped();
            let fitting = table.rows().find(|row| {
                row.flip_mean < 0.99 * error(controller.point())
                    && model.predicted_ms(row.config, row.scale) <= super::policy::AIM * budget_ms
            });
            assert!(fitting.is_none(), "{budget_ms} ms budget: {ms} ms at {:?}, {fitting:?} fits", controller.point());
        }
    }
}

/// Where the measured costs say a frame at scale 1 is cheaper than it is
/// (here every traced pixel measured at half its cost and the scaled
/// frame's filter dearer by what that leaves out at scale 0.6: what a
/// filter's cost misjudged from three short frames does, as it did once in
/// the window on lavapipe), the point that went over is not taken again
/// and again: without the hold the scale jumped between 1 and a small one
/// every evaluation.
#[test]
fn a_scale_that_went_over_is_not_taken_again_and_again() {
    use super::calibration::Calibration;
    let mut measuring = BudgetController::new(20.0, ErrorTable::shipped(), start(), SIZE, None);
    while measuring.calibrating().is_some() {
        measuring.frame(lavapipe_like(measuring.point(), SIZE));
    }
    let honest = measuring.model().expect("measured").calibration().clone();
    let one_8 = Config { samples: Samples::One, depth: 8 };
    let full_ms = honest.frame_ms(one_8, 1.0, SIZE).unwrap() - honest.fixed_ms;
    let mut misjudged = Calibration { scaled_ms: honest.scaled_ms + 0.5 * 0.36 * full_ms, ..honest.clone() };
    for costs in misjudged.per_megapixel.values_mut() {
        costs.iter_mut().for_each(|(_, cost)| *cost *= 0.5);
    }
    let mut controller = BudgetController::new(20.0, ErrorTable::shipped(), start(), SIZE, Some(misjudged));
    let mut noise = scatter(0.05);
    let mut points = Vec::new();
    for _ in 0..900 {
        let point = controller.point();
        points.push(point);
        controller.frame(lavapipe_like(point, SIZE) * noise());
    }
    let tail = &points[600..];
    let over = tail.iter().filter(|point| lavapipe_like(**point, SIZE) > 1.05 * 20.0).count();
    let moves = tail.windows(2).filter(|pair| pair[0] != pair[1]).count();
    assert!(over <= 15 && moves <= 6, "{over} frames over, {moves} moves in the last 300: {tail:?}");
}
