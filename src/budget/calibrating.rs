//! Measuring this adapter's costs when the budget starts: the points to
//! draw and what their frames tell ([`Calibration`]).
//!
//! First the cheapest configuration at three scales (1, one below and one
//! above): the line through the two scaled frames gives the cost per
//! traced pixel and what a scaled frame costs beyond it, the frame at 1
//! splits that into the fixed cost and the scaled frame's extra. Then
//! each configuration that could be the budget's choice once, where the
//! table's times say the budget would draw it, else at scale 1 where that
//! fits the measuring cap and else at the largest scale that does; and a
//! configuration measured before (for a smaller budget) again where a
//! larger budget would draw it at a scale [`FAR_SCALE`] from those it was
//! measured at, since its cost per pixel changes with the scale. Only
//! those: a configuration that could not be the choice even if
//! it cost [`UNCERTAINTY`] times less than the table's times say, while
//! the rest cost as much more, is left out (and measured later, when a
//! larger budget makes it a candidate). Each point gets frames to settle
//! (`settling`) and the median of the next few.

use std::collections::BTreeMap;

use super::calibration::{pixels, Calibration};
use super::errors::ErrorTable;
use super::point::{Config, Point, SCALE_LIMITS, UNSCALED};
use super::settling::Settling;
use crate::statistics::median_of;

/// The scales the cheapest configuration is drawn at, after 1.
const OVERHEAD_SCALES: [f64; 2] = [0.5, 1.5];
/// Frames timed at each point, after the settling ones.
const TIMED_FRAMES: usize = 3;
/// How far off the table's times may be on another adapter, either way
/// (on an H100 its relative costs were off by up to 2×: docs/speed.md).
const UNCERTAINTY: f64 = 2.5;
/// A configuration measured at scales all this far from where the budget
/// would draw it is measured there too (a factor of 2.25 in pixels).
const FAR_SCALE: f64 = 1.5;
/// Rounds of measuring the configurations: the second and third measure
/// where the first ones' costs move the budget's scale.
const ROUNDS: usize = 3;
/// The frames measured aim at most at this many budgets…
const CAP_BUDGETS: f64 = 1.5;
/// …or this many frames' overheads where that is more (so that the pixels,
/// not the overhead, make most of what is measured).
const CAP_OVERHEADS: f64 = 4.0;

/// What the frames just drawn tell: nothing yet, the next point, or the
/// costs.
#[derive(Debug, Clone, PartialEq)]
pub enum Step {
    Same,
    Next(Point),
    Done(Calibration),
}

/// A calibration under way.
#[derive(Debug, Clone)]
pub struct Calibrating {
    size: (u32, u32),
    budget_ms: f64,
    table: ErrorTable,
    /// The table's relative costs: which scale each configuration is
    /// measured at, and which the budget reaches.
    prior: BTreeMap<Config, f64>,
    /// The cheapest configuration, which tells the overheads.
    reference: Config,
    /// What is known: the overheads once measured, the configurations
    /// measured so far (a stored calibration's to begin with).
    known: Option<Calibration>,
    /// The points still to draw (the overhead's first, then the rest).
    queue: Vec<Point>,
    /// The overhead points' medians, by scale.
    overhead_medians: Vec<(f64, f64)>,
    drawing: Point,
    frames: Vec<f64>,
    settle: Settling,
    total: usize,
    done: usize,
    /// Rounds of configuration points queued so far.
    rounds: usize,
}

impl Calibrating {
    /// The measurement a budget of `budget_ms` needs for frames of `size`:
    /// `None` when `known` (a kept calibration of this adapter and build)
    /// already covers every configuration it can reach.
    pub fn new(table: &ErrorTable, size: (u32, u32), budget_ms: f64, known: Option<Calibration>) -> Option<Self> {
        let prior: BTreeMap<Config, f64> =
            table.configs().map(|config| (config, table.relative_cost(config))).collect();
        let reference = *prior.iter().min_by(|a, b| a.1.total_cmp(b.1)).map(|(config, _)| config)?;
        let known = known.filter(|known| known.per_megapixel.contains_key(&reference)).map(|known| known.at_size(size));
        let mut calibrating = Self {
            size,
            budget_ms,
            table: table.clone(),
            prior,
            reference,
            known,
            queue: Vec::new(),
            overhead_medians: Vec::new(),
            drawing: Point { config: reference, scale: UNSCALED },
            frames: Vec::new(),
            settle: Settling::after_build(),
            total: 0,
            done: 0,
            rounds: 0,
        };
        if calibrating.known.is_some() {
            calibrating.rounds = 1;
            calibrating.queue = calibrating.configuration_points();
            if calibrating.queue.is_empty() {
                return None;
            }
        } else {
            calibrating.queue =
                [UNSCALED].into_iter().chain(OVERHEAD_SCALES).map(|scale| Point { config: reference, scale }).collect();
        }
        calibrating.total = calibrating.queue.len();
        calibrating.drawing = calibrating.queue.remove(0);
        Some(calibrating)
    }

    /// The point to draw now.
    pub fn point(&self) -> Point {
        self.drawing
    }

    /// Points measured and the points known to be left, for the title.
    pub fn progress(&self) -> (usize, usize) {
        (self.done, self.total)
    }

    /// A new frame size (a resized window): what a traced pixel costs
    /// holds; the overheads are measured again if they were under way.
    pub fn set_size(&mut self, size: (u32, u32)) {
        self.frames.clear();
        self.settle = Settling::after_resize();
        match self.known.as_mut() {
            Some(known) => *known = known.at_size(size),
            None => {
                self.total += self.overhead_medians.len();
                self.overhead_medians.clear();
                self.queue = OVERHEAD_SCALES.iter().map(|&scale| Point { config: self.reference, scale }).collect();
                self.drawing = Point { config: self.reference, scale: UNSCALED };
            }
        }
        self.size = size;
    }

    /// Takes the time of a frame drawn at [`Self::point`] (a time the
    /// controller found finite and positive).
    pub fn frame(&mut self, frame_ms: f64) -> Step {
        if self.settle.settling(frame_ms) {
            return Step::Same;
        }
        self.frames.push(frame_ms);
        if self.frames.len() < TIMED_FRAMES {
            return Step::Same;
        }
        let median = median_of(&self.frames);
        self.frames.clear();
        self.done += 1;
        self.record(self.drawing, median);
        if self.queue.is_empty() {
            if self.known.is_none() {
                self.known = Some(self.overheads());
            }
            // What was measured may move where the budget draws a
            // configuration: measured there too, for a few rounds at most.
            if self.rounds < ROUNDS {
                self.rounds += 1;
                self.queue = self.configuration_points();
                self.total += self.queue.len();
            }
        }
        if self.queue.is_empty() {
            return Step::Done(self.known.clone().expect("the overheads are measured first"));
        }
        let next = self.queue.remove(0);
        self.settle = Settling::after_move(self.drawing, next);
        self.drawing = next;
        Step::Next(self.drawing)
    }

    fn record(&mut self, point: Point, median_ms: f64) {
        let Some(known) = self.known.as_mut() else {
            self.overhead_medians.push((point.scale, median_ms));
            return;
        };
        let overhead = known.overhead_ms(point.scale, self.size);
        // A frame that took less than its overheads measured: its pixels
        // are cheap, not free.
        let traced_ms = (median_ms - overhead).max(0.05 * median_ms);
        let megapixels = pixels(self.size) * point.scale * point.scale / 1.0e6;
        known.measure(point.config, point.scale, traced_ms / megapixels);
    }

    /// The overheads and the reference's cost from its three frames.
    fn overheads(&self) -> Calibration {
        let at = |scale: f64| self.overhead_medians.iter().find(|(s, _)| *s == scale).map_or(0.0, |(_, ms)| *ms);
        let [low, high] = OVERHEAD_SCALES;
        let frame_pixels = pixels(self.size);
        // ms per traced pixel: the slope between the two scaled frames.
        let per_pixel = ((at(high) - at(low)) / (frame_pixels * (high * high - low * low))).max(0.0);
        let scaled_overheads = (at(low) - per_pixel * frame_pixels * low * low).max(0.0);
        let fixed_ms = (at(UNSCALED) - per_pixel * frame_pixels).clamp(0.0, scaled_overheads.max(0.0));
        // Noise can leave the slope at 0: then the frame at 1, all pixels.
        let per_pixel = if per_pixel > 0.0 { per_pixel } else { at(UNSCALED) / frame_pixels };
        Calibration {
            size: self.size,
            fixed_ms,
            scaled_ms: scaled_overheads - fixed_ms,
            // The line through its frames holds at each of their scales.
            per_megapixel: [(
                self.reference,
                self.overhead_medians.iter().map(|(scale, _)| (*scale, per_pixel * 1.0e6)).collect(),
            )]
            .into_iter()
            .collect(),
        }
    }

    /// Each configuration not measured yet that could be the budget's
    /// choice, at the scale it is measured at, by the table's relative
    /// costs against the reference's measured one.
    fn configuration_points(&self) -> Vec<Point> {
        let Some(known) = &self.known else { return Vec::new() };
        let reference_cost = self.prior[&self.reference];
        let unit = known.per_megapixel_at(self.reference, UNSCALED).unwrap_or(0.0) * pixels(self.size) / 1.0e6;
        let overheads = known.fixed_ms + known.scaled_ms;
        // A frame of `config` at `scale`: measured, or the table's times
        // against the reference's, `pessimism` times more for its pixels.
        let frame_ms = |config: Config, scale: f64, pessimism: f64| {
            known.frame_ms(config, scale, self.size).unwrap_or_else(|| {
                known.overhead_ms(scale, self.size)
                    + pessimism * unit * self.prior[&config] / reference_cost * scale * scale
            })
        };
        let best_error = |config: Config, pessimism: f64| {
            self.table
                .scales(config)
                .filter(|&scale| frame_ms(config, scale, pessimism) <= self.budget_ms)
                .filter_map(|scale| self.table.error(config, scale))
                .fold(f64::INFINITY, f64::min)
        };
        // The most exact point sure to fit, whatever the table's times.
        let sure = self.prior.keys().map(|&config| best_error(config, UNCERTAINTY)).fold(f64::INFINITY, f64::min);
        let cap = (CAP_BUDGETS * self.budget_ms).max(CAP_OVERHEADS * overheads);
        let (smallest, _) = *SCALE_LIMITS;
        self.prior
            .keys()
            .filter(|&&config| {
                let hopeful = best_error(config, 1.0 / UNCERTAINTY);
                // Where nothing is sure to fit, whatever can at the
                // smallest scale.
                if sure.is_finite() {
                    hopeful <= sure
                } else {
                    frame_ms(config, smallest, 1.0 / UNCERTAINTY) <= self.budget_ms
                }
            })
            .flat_map(|&config| {
                // At scale 1 where it fits the cap: a frame there pays no
                // filter, so its cost is measured, not what is left after
                // the filter's estimate (an error that grows as 1/scale²
                // from a smaller scale). And where the budget would draw
                // it, where that is far from 1, so that the prediction is
                // best where it matters (an adaptive frame's pixels cost
                // less at larger scales: fewer of them lie on edges).
                let error = |scale: f64| self.table.error(config, scale).unwrap_or(f64::INFINITY);
                let chosen = self
                    .table
                    .scales(config)
                    .filter(|&scale| frame_ms(config, scale, 1.0) <= self.budget_ms)
                    .min_by(|&a, &b| error(a).total_cmp(&error(b)).then(b.total_cmp(&a)));
                // Measured already and out of this budget's reach: nothing.
                if chosen.is_none() && known.per_megapixel.contains_key(&config) {
                    return Vec::new();
                }
                let full_frame_ms = frame_ms(config, UNSCALED, 1.0);
                let base = match chosen {
                    _ if full_frame_ms <= cap => UNSCALED,
                    Some(scale) => scale,
                    None => {
                        let scale = ((cap - overheads).max(0.0) / (full_frame_ms - known.fixed_ms)).sqrt();
                        ((scale * 100.0).floor() / 100.0).clamp(smallest, 0.99)
                    }
                };
                let far = |a: f64, b: f64| (a / b).max(b / a) > FAR_SCALE;
                let mut scales = vec![base];
                scales.extend(chosen.filter(|&scale| far(scale, base)));
                scales
                    .into_iter()
                    .filter(|&scale| known.measured_scales(config).all(|measured| far(scale, measured)))
                    .map(|scale| Point { config, scale })
                    .collect::<Vec<_>>()
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::budget::point::Samples;

    /// Three configurations, the table's times 1, 9 and 1000 per pixel.
    fn table() -> ErrorTable {
        let mut text = format!("# size: 100x100\n{}\n", super::super::errors::HEADER);
        for (samples, ms) in [("1", 1.0), ("grid", 9.0), ("even8", 1000.0)] {
            for scale in [0.5, 1.0, 2.0] {
                text.push_str(&format!("{samples},3,{scale},0.1,{},0.1,0.1,0.1\n", ms * scale * scale));
            }
        }
        ErrorTable::parse(&text).unwrap()
    }

    /// Runs a calibration on a machine; the points drawn and the result.
    fn run(mut calibrating: Calibrating, machine: impl Fn(Point) -> f64) -> (Vec<Point>, Calibration) {
        let mut drawn = vec![calibrating.point()];
        for _ in 0..1000 {
            match calibrating.frame(machine(calibrating.point())) {
                Step::Same => {}
                Step::Next(point) => drawn.push(point),
                Step::Done(calibration) => return (drawn, calibration),
            }
        }
        panic!("no end: {drawn:?}");
    }

    /// 2 ms a frame, 1 ms more scaled, and per 10 000 traced pixels 1 ms
    /// (1 spp) and 20 ms (the grid: not the table's 9); the 8×8 grid
    /// (predicted 65.5 ms at the smallest scale) is out of a 10 ms
    /// budget's reach.
    #[test]
    fn the_overheads_and_each_reachable_configuration_are_measured() {
        let (one, grid) = (Config { samples: Samples::One, depth: 3 }, Config { samples: Samples::Grid, depth: 3 });
        let machine = |point: Point| {
            let per_pixel = if point.config == one { 1.0 } else { 20.0 };
            2.0 + if point.scale == 1.0 { 0.0 } else { 1.0 } + per_pixel * point.scale * point.scale
        };
        let calibrating = Calibrating::new(&table(), (100, 100), 10.0, None).unwrap();
        assert_eq!(calibrating.point(), Point { config: one, scale: 1.0 });
        let (drawn, calibration) = run(calibrating, machine);
        assert!((calibration.fixed_ms - 2.0).abs() < 1e-9, "{calibration:?}");
        assert!((calibration.scaled_ms - 1.0).abs() < 1e-9, "{calibration:?}");
        let measured: Vec<Config> = calibration.per_megapixel.keys().copied().collect();
        assert_eq!(measured, [one, grid], "the 8×8 grid is out of reach");
        let grid_ms = calibration.frame_ms(grid, 0.6, (100, 100)).unwrap();
        assert!((grid_ms - machine(Point { config: grid, scale: 0.6 })).abs() < 1e-9);
        // The grid at 1 (within the cap of 1.5 budgets) and where the budget
        // would draw it: the table says 11 ms at 1, over the budget, and
        // 5.25 at 0.5.
        assert_eq!(drawn[3..], [Point { config: grid, scale: 1.0 }, Point { config: grid, scale: 0.5 }], "{drawn:?}");
    }

    /// A configuration that could not be chosen (less exact than one sure
    /// to fit at every scale it could afford) is not measured.
    #[test]
    fn a_configuration_that_cannot_be_chosen_is_not_measured() {
        let mut text = format!("# size: 100x100\n{}\n", super::super::errors::HEADER);
        for (samples, ms, flip) in [("1", 1.0, 0.1), ("grid", 9.0, 0.2), ("even2", 4.0, 0.05)] {
            for scale in [0.5, 1.0, 2.0] {
                text.push_str(&format!("{samples},3,{scale},{flip},{},0.1,0.1,0.1\n", ms * scale * scale));
            }
        }
        let table = ErrorTable::parse(&text).unwrap();
        let machine = |point: Point| 2.0 + point.scale * point.scale;
        let (_, calibration) = run(Calibrating::new(&table, (100, 100), 10.0, None).unwrap(), machine);
        let measured: Vec<Samples> = calibration.per_megapixel.keys().map(|config| config.samples).collect();
        assert_eq!(measured, [Samples::One, Samples::Even(2)], "the grid is less exact than 1 spp, which fits");
    }

    /// A kept calibration that covers what the budget reaches needs no
    /// measuring; a larger budget measures only what it adds.
    #[test]
    fn a_kept_calibration_is_extended_not_measured_again() {
        let machine = |point: Point| 2.0 + 1.0 * point.scale * point.scale;
        let (_, small) = run(Calibrating::new(&table(), (100, 100), 10.0, None).unwrap(), machine);
        assert!(Calibrating::new(&table(), (100, 100), 10.0, Some(small.clone())).is_none());
        let larger = Calibrating::new(&table(), (100, 100), 1000.0, Some(small.clone())).unwrap();
        let (drawn, extended) = run(larger, machine);
        let even8 = Config { samples: Samples::Even(8), depth: 3 };
        assert!(drawn.iter().all(|point| point.config == even8), "only the 8×8 grid is new: {drawn:?}");
        assert_eq!(extended.per_megapixel.len(), 3);
        assert_eq!(extended.fixed_ms, small.fixed_ms);
    }

    /// A configuration whose pixels cost less the more there are (edges
    /// grow with the side, the rest with the area, as adaptive frames do)
    /// is measured again where a larger budget draws it, and predicted
    /// there from that measurement, not from the smaller budget's.
    #[test]
    fn a_larger_budget_measures_again_at_the_scale_it_draws() {
        let grid = Config { samples: Samples::Grid, depth: 3 };
        // 2 ms a frame, 1 ms more scaled; the grid 10 ms per scale² for
        // its interior and 10 ms per scale for its edges; 1 spp 1 per scale².
        let machine = |point: Point| {
            let scaled = if point.scale == 1.0 { 0.0 } else { 1.0 };
            let pixels_ms = if point.config == grid {
                10.0 * point.scale * point.scale + 10.0 * point.scale
            } else {
                point.scale * point.scale
            };
            2.0 + scaled + pixels_ms
        };
        let (_, small) = run(Calibrating::new(&table(), (100, 100), 25.0, None).unwrap(), machine);
        assert_eq!(small.measured_scales(grid).collect::<Vec<_>>(), [1.0], "the grid at 1 for 25 ms");
        // At 1 the grid costs 20 ms a scale², so 80 at 2: a 70 ms budget
        // would not reach 2 by that, but 2 costs 63 ms.
        let larger = Calibrating::new(&table(), (100, 100), 90.0, Some(small.clone())).unwrap();
        let (drawn, extended) = run(larger, machine);
        assert!(drawn.iter().any(|point| point.config == grid && point.scale == 2.0), "{drawn:?}");
        let at_two = extended.frame_ms(grid, 2.0, (100, 100)).unwrap();
        assert!((at_two - machine(Point { config: grid, scale: 2.0 })).abs() < 1e-9, "{at_two}");
        let at_one = extended.frame_ms(grid, 1.0, (100, 100)).unwrap();
        assert!((at_one - machine(Point { config: grid, scale: 1.0 })).abs() < 1e-9, "{at_one}");
        // Between the two, exact: area and edges.
        let between = extended.frame_ms(grid, 1.5, (100, 100)).unwrap();
        let truth = machine(Point { config: grid, scale: 1.5 });
        assert!((between - truth).abs() < 1e-9, "{between} against {truth}");
        assert!(Calibrating::new(&table(), (100, 100), 90.0, Some(extended)).is_none(), "nothing left to measure");
    }
}
