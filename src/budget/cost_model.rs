//! The frame budget's cost model: what a frame of each point costs on
//! this machine, learned from the medians of the frames drawn, not
//! assumed.
//!
//! One number follows what a traced pixel of the configuration in force
//! costs (so a costlier scene or a busier machine moves it; within a noise
//! band averaged over evaluations, beyond it taken at once), and the first
//! measurement of each other configuration corrects its cost relative to
//! the rest, which the error table's times only seed. A frame's fixed cost
//! (on a CPU adapter the submission and the wait take milliseconds whatever
//! the pixels) is learned from two scales of one configuration and kept out
//! of the cost per pixel, and so is what a frame traced at a scale other
//! than 1 costs beyond its pixels (its own texture and the filter onto the
//! target: a step at 1 that the pixels alone do not predict), learned where
//! the scale crosses 1.

use std::collections::{BTreeMap, BTreeSet};

use super::errors::ErrorTable;
use super::point::{Config, Point, SCALE_LIMITS, UNSCALED};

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

/// What the frames of each point cost, as learned so far.
#[derive(Debug, Clone)]
pub struct CostModel {
    /// The frame's size before `RENDER_SCALE`, in pixels.
    size: (u32, u32),
    /// What a traced pixel of relative cost 1 costs now, in ms.
    unit: Option<f64>,
    /// Cost per traced pixel of each configuration, relative to the others.
    relative: BTreeMap<Config, f64>,
    /// The configurations whose relative cost was measured here.
    measured: BTreeSet<Config>,
    /// `unit` before a change to an unmeasured configuration, whose first
    /// evaluation then corrects its relative cost.
    unit_before_switch: Option<f64>,
    /// What a frame costs whatever its pixels (submission, waiting),
    /// learned from two evaluations of one configuration at two scales
    /// other than 1; 0 until then.
    fixed_ms: f64,
    fixed_estimates: u32,
    /// What a frame traced at a scale other than 1 costs beyond that and
    /// its pixels (its own texture and the filter onto the target), learned
    /// from an evaluation at 1 and one at another scale of one
    /// configuration; 0 until then. Until the fixed cost is known, such a
    /// pair's difference is taken for this.
    scaled_ms: f64,
    scaled_estimates: u32,
    /// The last evaluation: configuration, scale, median ms.
    last_sample: Option<(Config, f64, f64)>,
}

impl CostModel {
    /// Nothing learned yet for frames of `size`: the relative costs are
    /// `table`'s.
    pub fn new(table: &ErrorTable, size: (u32, u32)) -> Self {
        let relative = table.configs().map(|config| (config, table.relative_cost(config))).collect();
        Self {
            size,
            unit: None,
            relative,
            measured: BTreeSet::new(),
            unit_before_switch: None,
            fixed_ms: 0.0,
            fixed_estimates: 0,
            scaled_ms: 0.0,
            scaled_estimates: 0,
            last_sample: None,
        }
    }

    /// Whether a median has been learned from yet.
    pub fn learned(&self) -> bool {
        self.unit.is_some()
    }

    /// The frame's size, before `RENDER_SCALE`.
    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    /// A new size of the frame, before `RENDER_SCALE`.
    pub fn set_size(&mut self, size: (u32, u32)) {
        self.size = size;
    }

    /// The point in force changes to another configuration: its first
    /// median tells how far off its relative cost was.
    pub fn switching(&mut self) {
        self.unit_before_switch = self.unit;
    }

    pub fn relative_cost(&self, config: Config) -> f64 {
        self.relative.get(&config).copied().unwrap_or(1.0)
    }

    /// Traced pixels of the frame at `scale`.
    pub fn pixels(&self, scale: f64) -> f64 {
        f64::from(self.size.0) * f64::from(self.size.1) * scale * scale
    }

    /// What a frame costs beyond its traced pixels at `scale`.
    pub fn overhead_ms(&self, scale: f64) -> f64 {
        if scale == UNSCALED {
            self.fixed_ms
        } else {
            self.scaled_overhead_ms()
        }
    }

    /// What a frame traced at a scale other than 1 costs beyond its pixels.
    pub fn scaled_overhead_ms(&self) -> f64 {
        self.fixed_ms + self.scaled_ms
    }

    /// The predicted time of a frame of `config` at `scale`, once a median
    /// was learned from.
    pub fn predicted_ms(&self, config: Config, scale: f64) -> Option<f64> {
        Some(self.overhead_ms(scale) + self.unit? * self.relative_cost(config) * self.pixels(scale))
    }

    /// The largest scale other than 1 at which `config` is predicted to
    /// take `target_ms`, within the limits, in hundredths.
    pub fn affordable_scale(&self, config: Config, target_ms: f64) -> f64 {
        let per_scale_squared = self.unit.unwrap_or(0.0) * self.relative_cost(config) * self.pixels(1.0);
        let left = (target_ms - self.scaled_overhead_ms()).max(0.0);
        let scale = (left / per_scale_squared).sqrt();
        ((scale.clamp(SCALE_LIMITS.0, SCALE_LIMITS.1) * 100.0).floor() / 100.0).max(SCALE_LIMITS.0)
    }

    /// Learns from a median frame time of `median_ms` at `point`.
    pub fn learn(&mut self, point: Point, median_ms: f64) {
        let current = point.config;
        self.learn_overheads(point, median_ms);
        let traced_ms = (median_ms - self.overhead_ms(point.scale)).max(0.1 * median_ms);
        let observed = traced_ms / (self.pixels(point.scale) * self.relative_cost(current));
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
    }

    /// Learns what a frame costs beyond its pixels from two evaluations of
    /// one configuration at different scales. Both other than 1: the fixed
    /// cost, the time the line through them gives for no pixels (less the
    /// scaled frames' extra), within what the two allow. One of them at 1:
    /// the scaled frames' extra, what the other took beyond the fixed cost
    /// and the pixels the one at 1 says it traces.
    fn learn_overheads(&mut self, point: Point, median_ms: f64) {
        let sample = (point.config, point.scale, median_ms);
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
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::budget::point::Samples;

    fn table() -> ErrorTable {
        let mut text = format!("# size: 100x100\n{}\n", super::super::errors::HEADER);
        for (samples, ms) in [("1", 1.0), ("grid", 9.0)] {
            for scale in [0.5, 1.0, 2.0] {
                text.push_str(&format!("{samples},3,{scale},0.1,{},0.1,0.1,0.1\n", ms * scale * scale));
            }
        }
        ErrorTable::parse(&text).unwrap()
    }

    /// A frame that costs 2 ms whatever its pixels and 3 ms per 10 000
    /// traced pixels: two medians at scales other than 1 tell both parts,
    /// and the prediction at a third scale is the machine's.
    #[test]
    fn two_scales_tell_the_fixed_cost_and_the_cost_per_pixel() {
        let one = Config { samples: Samples::One, depth: 3 };
        let mut model = CostModel::new(&table(), (100, 100));
        assert_eq!(model.predicted_ms(one, 1.0), None, "nothing is predicted before a median");
        let machine = |scale: f64| 2.0 + 3.0 * scale * scale;
        for scale in [0.5, 1.5, 0.5, 1.5] {
            model.learn(Point { config: one, scale }, machine(scale));
        }
        let predicted = model.predicted_ms(one, 0.8).unwrap();
        assert!((predicted - machine(0.8)).abs() < 0.05, "{predicted} ms at 0.8 for {}", machine(0.8));
        // The table seeds the grid at nine times the cost per pixel.
        let grid = Config { samples: Samples::Grid, depth: 3 };
        let grid_ms = model.predicted_ms(grid, 0.8).unwrap();
        assert!((grid_ms - (2.0 + 27.0 * 0.64)).abs() < 0.5, "{grid_ms}");
    }

    /// The first median of a configuration drawn after a switch corrects
    /// its relative cost, not the cost per pixel of the rest.
    #[test]
    fn a_switch_corrects_the_relative_cost_of_the_new_configuration() {
        let (one, grid) = (Config { samples: Samples::One, depth: 3 }, Config { samples: Samples::Grid, depth: 3 });
        let mut model = CostModel::new(&table(), (100, 100));
        model.learn(Point { config: one, scale: 1.0 }, 4.0);
        model.switching();
        model.learn(Point { config: grid, scale: 1.0 }, 72.0);
        assert!((model.relative_cost(grid) - 18.0).abs() < 1e-9, "{}", model.relative_cost(grid));
        assert_eq!(model.predicted_ms(one, 1.0), Some(4.0));
    }
}
