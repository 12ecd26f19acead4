//! The controller behind `FRAME_BUDGET_MS`: every few frames it takes the
//! median of the frame times it was given, learns what a traced pixel costs
//! now, and moves to the point with the lowest error (from the
//! [`ErrorTable`]) that it predicts to fit the budget.
//!
//! Steady by construction, as the dynamic-resolution controllers of game
//! engines are: a dead band around the budget in which nothing changes,
//! decreases at once but increases of the scale amortised over several
//! evaluations, and a change of configuration (which may build a pipeline)
//! only when the better one has been proposed twice in a row, promises
//! clearly less error than the one in force, and the last such change is a
//! while ago, or at once where the one in force went over the budget and
//! another that fits is clearly more exact than it is at a smaller scale.
//! Costs are learned, not assumed: one number follows what the
//! configuration in force costs per traced pixel (so a costlier scene or a
//! busier machine moves it; within a noise band averaged over evaluations,
//! beyond it taken at once, and the scale's moves rest on the time it
//! predicts, not on the last median), and the first measurement of each other
//! configuration corrects its cost relative to the rest, which the table's
//! times only seed. A frame's fixed cost (on a CPU adapter the submission
//! and the wait take milliseconds whatever the pixels) is learned from two
//! scales of one configuration and kept out of the cost per pixel, and so
//! is what a frame traced at a scale other than 1 costs beyond its pixels
//! (its own texture and the filter onto the target: a step at 1 that the
//! pixels alone do not predict), learned where the scale crosses 1.

use std::collections::{BTreeMap, BTreeSet};

use super::errors::ErrorTable;
use super::point::{Config, Point, SCALE_LIMITS, UNSCALED};

/// Frames whose median makes one evaluation.
const EVALUATION_FRAMES: usize = 4;
/// Frames not counted after a change (a new texture size, a new pipeline).
const SETTLE_FRAMES: usize = 1;
/// The share of the budget a new point aims at: head room for noise.
const AIM: f64 = 0.92;
/// Above this share of the budget the scale comes down at once.
const OVER: f64 = 1.05;
/// Below this share it goes up, amortised.
const UNDER: f64 = 0.85;
/// The most the traced pixels grow in one evaluation.
const MAX_GROWTH: f64 = 1.3;
/// A new configuration must promise at most this share of the error of
/// the one in force at its own best scale.
const SWITCH_GAIN: f64 = 0.9;
/// Evaluations in a row that must propose the same new configuration.
const SWITCH_PROPOSALS: u32 = 2;
/// Frames between two changes of configuration, at least.
const SWITCH_COOLDOWN: usize = 12;
/// A smaller scale is taken for its error only below this share of the
/// error at the scale in force.
const SCALE_GAIN: f64 = 0.98;
/// After a median over the budget, the scale stays under the one that
/// caused it for this many evaluations (then it may try again, in case the
/// machine got faster).
const CEILING_EVALUATIONS: u32 = 15;
/// Two evaluations whose traced pixels differ by at least this factor
/// tell the frame's fixed cost.
const FIXED_COST_PIXEL_RATIO: f64 = 1.5;
/// Within this factor of the cost per pixel learned so far, an
/// evaluation's is taken for noise (a median of four frames on lavapipe
/// strays by a tenth or two) and averaged in with [`SMOOTHING`]; beyond it,
/// for a change (a costlier scene, a busier machine) and taken at once.
const NOISE_BAND: f64 = 1.35;
/// The weight of one evaluation in that average.
const SMOOTHING: f64 = 0.3;
/// Scale changes smaller than this fraction are not made.
const SCALE_DEAD_BAND: f64 = 0.02;

/// Holds frames to a budget by choosing points of the trade.
#[derive(Debug, Clone)]
pub struct BudgetController {
    budget_ms: f64,
    table: ErrorTable,
    point: Point,
    /// The frame's size before `RENDER_SCALE`, in pixels.
    size: (u32, u32),
    times: Vec<f64>,
    settle: usize,
    /// What a traced pixel of relative cost 1 costs now, in ms.
    unit: Option<f64>,
    /// Cost per traced pixel of each configuration, relative to the others.
    relative: BTreeMap<Config, f64>,
    /// The configurations whose relative cost was measured here.
    measured: BTreeSet<Config>,
    /// `unit` before a change to an unmeasured configuration, whose first
    /// evaluation then corrects its relative cost.
    unit_before_switch: Option<f64>,
    proposal: Option<(Config, u32)>,
    frames_since_switch: usize,
    changes: usize,
    /// A scale of the configuration in force whose frames took more than
    /// the budget, and for how many more evaluations it caps increases.
    ceiling: Option<(f64, u32)>,
    /// What a frame costs whatever its pixels (submission, waiting),
    /// learned from two evaluations of one configuration at two scales
    /// other than 1; 0 until then.
    fixed_ms: f64,
    fixed_estimates: u32,
    /// What a frame traced at a scale other than 1 costs beyond that and
    /// its pixels (its own texture and the filter onto the target; on
    /// lavapipe at 1000×563 over 10 ms), learned from an evaluation at 1 and
    /// one at another scale of one configuration; 0 until then. Until the
    /// fixed cost is known, such a pair's difference is taken for this.
    scaled_ms: f64,
    scaled_estimates: u32,
    /// The last evaluation: configuration, scale, median ms.
    last_sample: Option<(Config, f64, f64)>,
}

impl BudgetController {
    /// A controller for `budget_ms` a frame, starting at `start` for frames
    /// of `size`.
    pub fn new(budget_ms: f64, table: &ErrorTable, start: Point, size: (u32, u32)) -> Self {
        let relative = table.configs().map(|config| (config, table.relative_cost(config))).collect();
        let start = Point { scale: start.scale.clamp(SCALE_LIMITS.0, SCALE_LIMITS.1), ..start };
        Self {
            budget_ms,
            table: table.clone(),
            point: start,
            size,
            times: Vec::new(),
            settle: SETTLE_FRAMES,
            unit: None,
            relative,
            measured: BTreeSet::new(),
            unit_before_switch: None,
            proposal: None,
            frames_since_switch: SWITCH_COOLDOWN,
            changes: 0,
            ceiling: None,
            fixed_ms: 0.0,
            fixed_estimates: 0,
            scaled_ms: 0.0,
            scaled_estimates: 0,
            last_sample: None,
        }
    }

    pub fn budget_ms(&self) -> f64 {
        self.budget_ms
    }

    /// The point in force.
    pub fn point(&self) -> Point {
        self.point
    }

    /// The table's error of the point in force (`None` for a configuration
    /// it lacks, such as a start outside its choices).
    pub fn error(&self) -> Option<f64> {
        self.table.error(self.point.config, self.point.scale)
    }

    /// What a larger budget would buy next: of the table's points clearly
    /// more exact than the one in force (at most [`SWITCH_GAIN`] of its
    /// error, as a change of configuration asks), the one predicted to take
    /// the least time, with its error and that time in ms (by the costs
    /// learned, so `None` before the first evaluation, and where nothing is
    /// more exact). Where a budget is left unspent, this is most likely
    /// why: the next measured step costs more than the budget (a scale
    /// between the table's rows, which the controller also draws, is not
    /// counted here).
    pub fn next_more_exact(&self) -> Option<(Point, f64, f64)> {
        let (unit, error) = (self.unit?, self.error()?);
        self.table
            .rows()
            .filter(|row| row.flip_mean < SWITCH_GAIN * error)
            .map(|row| {
                let point = Point { config: row.config, scale: row.scale };
                (point, row.flip_mean, self.predicted_ms(unit, row.config, row.scale))
            })
            .min_by(|a, b| a.2.total_cmp(&b.2))
    }

    /// Whether a median has been evaluated yet (before, nothing is learned).
    pub fn evaluated(&self) -> bool {
        self.unit.is_some()
    }

    /// How many times the point changed.
    pub fn changes(&self) -> usize {
        self.changes
    }

    /// A new size of the frame (a resized window): the times so far belong
    /// to the old one.
    pub fn set_size(&mut self, size: (u32, u32)) {
        if size != self.size {
            self.size = size;
            self.restart_evaluation();
        }
    }

    /// A new budget; the learned costs stay.
    pub fn set_budget(&mut self, budget_ms: f64) {
        self.budget_ms = budget_ms;
        self.proposal = None;
    }

    /// Takes the time of the frame just drawn at [`Self::point`]; returns
    /// the point to draw from now on when it changes.
    pub fn frame(&mut self, frame_ms: f64) -> Option<Point> {
        self.frames_since_switch += 1;
        if self.settle > 0 {
            self.settle -= 1;
            return None;
        }
        if !frame_ms.is_finite() || frame_ms <= 0.0 {
            return None;
        }
        self.times.push(frame_ms);
        if self.times.len() < EVALUATION_FRAMES {
            return None;
        }
        self.times.sort_by(f64::total_cmp);
        let median = self.times[self.times.len() / 2];
        self.times.clear();
        let next = self.evaluate(median)?;
        self.point = next;
        self.changes += 1;
        self.restart_evaluation();
        Some(next)
    }

    fn restart_evaluation(&mut self) {
        self.times.clear();
        self.settle = SETTLE_FRAMES;
    }

    fn relative_cost(&self, config: Config) -> f64 {
        self.relative.get(&config).copied().unwrap_or(1.0)
    }

    /// Traced pixels of the frame at `scale`.
    fn pixels(&self, scale: f64) -> f64 {
        f64::from(self.size.0) * f64::from(self.size.1) * scale * scale
    }

    /// What a frame costs beyond its traced pixels at `scale`.
    fn overhead_ms(&self, scale: f64) -> f64 {
        if scale == UNSCALED {
            self.fixed_ms
        } else {
            self.scaled_overhead_ms()
        }
    }

    /// What a frame traced at a scale other than 1 costs beyond its pixels.
    fn scaled_overhead_ms(&self) -> f64 {
        self.fixed_ms + self.scaled_ms
    }

    /// The predicted time of a frame of `config` at `scale`.
    fn predicted_ms(&self, unit: f64, config: Config, scale: f64) -> f64 {
        self.overhead_ms(scale) + unit * self.relative_cost(config) * self.pixels(scale)
    }

    /// The largest scale other than 1 at which `config` is predicted to take
    /// `AIM` of the budget, within the limits.
    fn affordable_scale(&self, unit: f64, config: Config) -> f64 {
        let per_scale_squared = unit * self.relative_cost(config) * self.pixels(1.0);
        let left = (AIM * self.budget_ms - self.scaled_overhead_ms()).max(0.0);
        let scale = (left / per_scale_squared).sqrt();
        ((scale.clamp(SCALE_LIMITS.0, SCALE_LIMITS.1) * 100.0).floor() / 100.0).max(SCALE_LIMITS.0)
    }

    /// Learns what a frame costs beyond its pixels from two evaluations of
    /// one configuration at different scales. Both other than 1: the fixed
    /// cost, the time the line through them gives for no pixels (less the
    /// scaled frames' extra), within what the two allow. One of them at 1:
    /// the scaled frames' extra, what the other took beyond the fixed cost
    /// and the pixels the one at 1 says it traces.
    fn learn_overheads(&mut self, median_ms: f64) {
        let sample = (self.point.config, self.point.scale, median_ms);
        let Some((config, scale, ms)) = self.last_sample.replace(sample) else { return };
        let (now_scale, now_ms) = (sample.1, sample.2);
        if config != sample.0 || scale == now_scale {
            return;
        }
        // The first estimate as it is, later ones averaged in.
        let averaged = |estimates: u32| if estimates == 0 { 1.0 } else { 0.5 };
        if scale == UNSCALED || now_scale == UNSCALED {
            let (one_ms, (other_ms, other_scale)) =
                if scale == UNSCALED { (ms, (now_ms, now_scale)) } else { (now_ms, (ms, scale)) };
            let per_pixel = (one_ms - self.fixed_ms).max(0.0) / self.pixels(UNSCALED);
            let estimate = other_ms - self.fixed_ms - per_pixel * self.pixels(other_scale);
            let estimate = estimate.clamp(0.0, 0.7 * other_ms);
            self.scaled_ms += averaged(self.scaled_estimates) * (estimate - self.scaled_ms);
            self.scaled_estimates += 1;
            return;
        }
        let (pixels, now_pixels) = (self.pixels(scale), self.pixels(now_scale));
        // More pixels must have taken longer, else the two differ by noise
        // more than by pixels and tell nothing.
        let apart = (now_pixels / pixels).max(pixels / now_pixels) >= FIXED_COST_PIXEL_RATIO;
        let consistent = (now_ms - ms) * (now_pixels - pixels) > 0.0;
        if apart && consistent {
            let estimate = (ms * now_pixels - now_ms * pixels) / (now_pixels - pixels) - self.scaled_ms;
            let estimate = estimate.clamp(0.0, 0.7 * ms.min(now_ms));
            self.fixed_ms += averaged(self.fixed_estimates) * (estimate - self.fixed_ms);
            self.fixed_estimates += 1;
        }
    }

    /// The most exact scale of `config` that is predicted to fit: the
    /// affordable one or a measured one below it (the error need not fall
    /// with the scale: scale 1 is sharper than 1.05, and for antialiased
    /// configurations than any scale short of 2, docs/tradeoff.md). With
    /// whether it fits and its error.
    fn best_scale(&self, unit: f64, config: Config) -> (f64, bool, f64) {
        let affordable = self.affordable_scale(unit, config);
        // Scale 1 draws without the scaled frame's extra cost, so it may fit
        // where the scales just below it do not.
        let unscaled = self.predicted_ms(unit, config, UNSCALED) <= AIM * self.budget_ms;
        let error = |scale: f64| self.table.error(config, scale).unwrap_or(f64::INFINITY);
        let best = self
            .table
            .scales(config)
            .filter(|&scale| scale < affordable || (scale == UNSCALED && unscaled))
            .chain([affordable])
            // Of two as exact, the larger: the table claims no more for it,
            // and more traced pixels are never less exact below 1.
            .min_by(|&a, &b| error(a).total_cmp(&error(b)).then(b.total_cmp(&a)))
            .unwrap_or(affordable);
        (best, self.predicted_ms(unit, config, best) <= OVER * self.budget_ms, error(best))
    }

    /// The point to move to after a median frame time of `median_ms`.
    fn evaluate(&mut self, median_ms: f64) -> Option<Point> {
        let current = self.point.config;
        self.learn_overheads(median_ms);
        let traced_ms = (median_ms - self.overhead_ms(self.point.scale)).max(0.1 * median_ms);
        let observed = traced_ms / (self.pixels(self.point.scale) * self.relative_cost(current));
        let unit = match (self.unit, self.unit_before_switch.take()) {
            // The first frames of a configuration not measured before: what
            // differs from the prediction is its relative cost.
            // The same sampling at other depths is likely off by as much:
            // it is corrected alike until drawn itself.
            (Some(unit), Some(before)) if !self.measured.contains(&current) => {
                let factor = observed / before;
                for (config, cost) in self.relative.iter_mut() {
                    if *config == current || (config.samples == current.samples && !self.measured.contains(config)) {
                        *cost *= factor;
                    }
                }
                unit
            }
            // Within the noise band the same cost measured again: averaged
            // in, so that the scale does not chase the noise of one median.
            (Some(unit), None) if (observed / unit).max(unit / observed) < NOISE_BAND => {
                unit + SMOOTHING * (observed - unit)
            }
            _ => observed,
        };
        self.unit = Some(unit);
        self.measured.insert(current);

        // The best point within the budget, over every configuration.
        let candidates: Vec<(Config, (f64, bool, f64))> =
            self.table.configs().map(|config| (config, self.best_scale(unit, config))).collect();
        let (best, (best_scale, best_fits, best_error)) = candidates
            .iter()
            .filter(|(_, (_, fits, _))| *fits)
            .min_by(|a, b| a.1 .2.total_cmp(&b.1 .2))
            .or_else(|| {
                // Nothing fits: the cheapest configuration at the smallest scale.
                candidates.iter().min_by(|a, b| self.relative_cost(a.0).total_cmp(&self.relative_cost(b.0)))
            })
            .copied()?;
        let (own_scale, own_fits, own_error) = self.best_scale(unit, current);

        // What the point in force takes by the costs learned: the median,
        // averaged with the ones before where they differ by noise alone.
        // Decisions rest on it, so that one median of four does not move
        // the scale up and down.
        let smoothed_ms = self.predicted_ms(unit, current, self.point.scale);
        let over = smoothed_ms > OVER * self.budget_ms;
        if over {
            self.ceiling = Some((self.point.scale, CEILING_EVALUATIONS));
        } else if let Some((scale, left)) = self.ceiling {
            self.ceiling = (left > 1).then_some((scale, left - 1));
        }
        let cheaper = self.relative_cost(best) < self.relative_cost(current);
        let clearly_better = best_error < SWITCH_GAIN * own_error || (!own_fits && (best_fits || cheaper));
        // Over the budget, a configuration that fits and is clearly more
        // exact than the one in force at its smaller scale is a correction,
        // taken at once; an upgrade waits to be proposed again and for the
        // cooldown.
        let correction = over && best_fits && best_error < SWITCH_GAIN * own_error;
        if best != current && (clearly_better || correction) {
            let count = match self.proposal {
                Some((proposed, count)) if proposed == best => count + 1,
                _ => 1,
            };
            self.proposal = Some((best, count));
            if correction || (count >= SWITCH_PROPOSALS && self.frames_since_switch >= SWITCH_COOLDOWN) {
                self.proposal = None;
                self.frames_since_switch = 0;
                self.unit_before_switch = Some(unit);
                self.ceiling = None;
                return Some(Point { config: best, scale: best_scale });
            }
        } else {
            self.proposal = None;
        }

        // Within the configuration: the scale. Down at once when over the
        // budget or when a smaller scale is more exact; up, amortised, only
        // when well under the budget, straight to the best scale where the
        // scales on the way are less exact.
        let scale = self.point.scale;
        let error = |scale: f64| self.table.error(current, scale).unwrap_or(f64::INFINITY);
        let cap = self.ceiling.map_or(SCALE_LIMITS.1, |(ceiling, _)| ceiling * (1.0 - 2.0 * SCALE_DEAD_BAND));
        let wanted = if over {
            own_scale.min(scale)
        } else if own_scale < scale && own_error < SCALE_GAIN * error(scale) {
            own_scale
        } else if smoothed_ms < UNDER * self.budget_ms && own_scale.min(cap) > scale {
            let reachable = own_scale.min(cap);
            let step = reachable.min(scale * MAX_GROWTH.sqrt());
            if error(step) <= error(scale) {
                step
            } else if error(reachable) < error(scale) {
                reachable
            } else {
                // Never up to a less exact scale (just above 1), which the
                // next evaluation would leave again.
                scale
            }
        } else {
            scale
        };
        let wanted = ((wanted * 100.0).round() / 100.0).clamp(SCALE_LIMITS.0, SCALE_LIMITS.1);
        ((wanted - scale).abs() > SCALE_DEAD_BAND * scale).then_some(Point { config: current, scale: wanted })
    }
}

#[cfg(test)]
mod tests {
    use super::super::point::Samples;
    use super::*;

    /// A table over three configurations whose error halves with each
    /// doubling of the scale, the costlier configurations more exact.
    fn table() -> ErrorTable {
        let mut text = format!("# size: 100x100\n{}\n", super::super::errors::HEADER);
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
        let mut controller = BudgetController::new(10.0, &table(), start, (100, 100));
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
        let mut controller = BudgetController::new(10.0, &table(), start, (100, 100));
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
        let mut rich = BudgetController::new(1.0e6, &table(), start, (100, 100));
        run(&mut rich, 200, 0.001);
        assert_eq!(rich.point(), Point { config: config(Samples::Grid, 8), scale: SCALE_LIMITS.1 });
        let mut poor =
            BudgetController::new(1.0e-6, &table(), Point { config: config(Samples::Grid, 8), ..start }, (100, 100));
        run(&mut poor, 200, 0.001);
        assert_eq!(poor.point(), Point { config: config(Samples::One, 1), scale: SCALE_LIMITS.0 });
    }

    /// Where a budget settles short of the most exact point, the next more
    /// exact one is predicted not to fit (that is why it was not taken); at
    /// the most exact point there is none.
    #[test]
    fn the_next_more_exact_point_is_what_the_budget_cannot_afford() {
        let start = Point { config: config(Samples::One, 1), scale: 1.0 };
        let mut controller = BudgetController::new(10.0, &table(), start, (100, 100));
        assert_eq!(controller.next_more_exact(), None, "nothing learned before the first evaluation");
        run(&mut controller, 200, 0.001);
        let (next, error, predicted_ms) = controller.next_more_exact().expect("the table holds more exact points");
        assert!(
            error < SWITCH_GAIN * controller.error().unwrap(),
            "{next:?} at {error} against {:?}",
            controller.point()
        );
        assert!(predicted_ms > AIM * 10.0, "{next:?} predicted at {predicted_ms} ms would fit the 10 ms budget");
        let mut rich = BudgetController::new(1.0e6, &table(), start, (100, 100));
        run(&mut rich, 200, 0.001);
        assert_eq!(rich.next_more_exact(), None, "{:?} is the most exact", rich.point());
    }

    #[test]
    fn noisy_frames_inside_the_dead_band_change_nothing() {
        let start = Point { config: config(Samples::One, 8), scale: 1.0 };
        let mut controller = BudgetController::new(3.2, &table(), start, (100, 100));
        run(&mut controller, 200, 0.0001);
        let (settled, point) = (controller.changes(), controller.point());
        // ±8 % around the settled time stays inside the band.
        for index in 0..400 {
            let noise = [0.92, 1.08, 1.0, 0.95, 1.05][index % 5];
            controller.frame(frame_ms(controller.point(), 0.0001) * noise);
        }
        assert_eq!(controller.changes(), settled, "{point:?} → {:?}", controller.point());
    }

    /// The grid costs more than its prior says (300 ms at scale 1 here,
    /// predicted 180): the controller tries it at the scale the prior
    /// affords, finds it over the budget, corrects its cost and settles
    /// within the budget without going back and forth.
    #[test]
    fn a_configuration_dearer_than_the_table_says_is_corrected_at_once() {
        let dear = |point: Point| {
            let ms = frame_ms(point, 0.001);
            if point.config.samples == Samples::Grid {
                ms * 3.0
            } else {
                ms
            }
        };
        let start = Point { config: config(Samples::One, 8), scale: 1.0 };
        let mut controller = BudgetController::new(250.0, &table(), start, (100, 100));
        let mut configs = Vec::new();
        for _ in 0..400 {
            let point = controller.point();
            if configs.last() != Some(&point.config) {
                configs.push(point.config);
            }
            controller.frame(dear(point));
        }
        assert!(configs.contains(&config(Samples::Grid, 8)), "the prior makes the grid worth a try: {configs:?}");
        assert!(configs.len() <= 3, "no back and forth: {configs:?}");
        assert!(dear(controller.point()) <= 250.0 * 1.05, "settled within the budget: {:?}", controller.point());
    }

    /// Frames that cost 2.5 ms whatever their pixels (lavapipe's submission
    /// and wait) on top of the pixels' cost: the controller learns the
    /// fixed part, settles within a budget of 6 ms and stays.
    #[test]
    fn a_fixed_cost_per_frame_is_learned_and_the_budget_still_held() {
        let with_fixed = |point: Point| 2.5 + frame_ms(point, 0.0002);
        let start = Point { config: config(Samples::Grid, 8), scale: 1.0 };
        let mut controller = BudgetController::new(6.0, &table(), start, (100, 100));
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
        let learned = controller.scaled_overhead_ms();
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
        let mut text = format!("# size: 100x100\n{}\n", super::super::errors::HEADER);
        let errors = [(0.5, 0.033), (0.95, 0.0177), (1.0, 0.0148), (1.05, 0.016), (1.15, 0.0146)];
        for (scale, flip) in errors.into_iter().chain([(1.3, 0.0131), (1.5, 0.0119), (2.0, 0.0095)]) {
            text.push_str(&format!("1,16,{scale},{flip},{},{flip},{flip},{flip}\n", 30.0 * scale * scale));
        }
        let table = ErrorTable::parse(&text).unwrap();
        for (extra_ms, scaled_fits) in [(25.0, false), (5.0, true)] {
            let machine =
                |point: Point| 2.5 + if point.scale == 1.0 { 0.0 } else { extra_ms } + 30.0 * point.scale * point.scale;
            let start = Point { config: one, scale: 1.0 };
            let mut controller = BudgetController::new(60.0, &table, start, (100, 100));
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
        let size = (1000, 563);
        // A deterministic scatter (xorshift), log-uniform within a factor
        // of e^±0.3.
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut noise = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let unit = (state >> 11) as f64 / (1u64 << 53) as f64;
            (0.3 * (2.0 * unit - 1.0)).exp()
        };
        let start = Point { config: Config { samples: Samples::One, depth: 16 }, scale: 1.0 };
        let one_16 = table.relative_cost(start.config);
        let machine = |point: Point| {
            let off = 1.0 + 0.2 * (f64::from(point.config.depth) * 0.7).sin();
            let pixels = f64::from(size.0) * f64::from(size.1) * point.scale * point.scale;
            let extra = if point.scale == 1.0 { 0.0 } else { 3.0 };
            // One sample a pixel at DEPTH 16 and scale 1 takes 30 ms.
            2.5 + extra + 27.5 * table.relative_cost(point.config) / one_16 * off * pixels / (1000.0 * 563.0)
        };
        let mut controller = BudgetController::new(20.0, table, start, size);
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
        times.sort_by(f64::total_cmp);
        let median = times[times.len() / 2];
        // While the machine is fast the frame rests at scale 1 under the
        // budget: the scales just above cost the scaled frame's 3 ms more.
        assert!((15.0..=21.0).contains(&median), "median {median} ms for a 20 ms budget at {:?}", controller.point());
    }

    #[test]
    fn every_point_stays_within_the_limits() {
        for budget in [0.01, 0.5, 3.0, 20.0, 1.0e4] {
            let start = Point { config: config(Samples::Grid, 8), scale: 2.0 };
            let mut controller = BudgetController::new(budget, &table(), start, (100, 100));
            for point in run(&mut controller, 200, 0.001) {
                assert!((SCALE_LIMITS.0..=SCALE_LIMITS.1).contains(&point.scale), "{point:?}");
                assert!(table().error(point.config, 1.0).is_some(), "a configuration of the table: {point:?}");
            }
        }
    }
}
