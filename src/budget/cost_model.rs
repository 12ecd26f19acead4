//! The frame budget's cost model: what a frame of each point costs now,
//! predicted from this adapter's calibration (`calibration`) and the
//! frames drawn since.
//!
//! The calibration says what each configuration costs on a quiet machine.
//! What the frames drawn since say is a live fit of two numbers over it,
//! `drawn ≈ extra + factor × calibrated`: an extra cost a frame (the
//! options panel drawn over it) and a factor (a busier machine, a costlier
//! scene), fitted by least squares over the recent evaluations, the older
//! ones forgotten a little with each new one, and held towards the quiet
//! machine (no extra, factor 1) so that where the evaluations cannot tell
//! the two apart (all at one point), the cheaper a point, the more of what
//! it took beyond its calibration counts as extra. An evaluation far from
//! the prediction (beyond the noise band) is a change of conditions: the
//! evaluations before it are forgotten at once, so the model follows a
//! transient and comes back as soon as it ends. One configuration whose
//! calibration was off (noise of a short measurement) is corrected by its
//! first evaluation after a switch made while the fit was steady.

use std::collections::BTreeMap;

use super::calibration::{pixels, Calibration};
use super::errors::ErrorTable;
use super::point::{Config, Point, SCALE_LIMITS, UNSCALED};

/// Within this factor of the prediction, an evaluation is taken for noise
/// (a median of four frames on lavapipe strays by a tenth or two) and
/// fitted in with the ones before; beyond it, for a change.
const NOISE_BAND: f64 = 1.35;
/// The weight an evaluation keeps with each new one.
const FORGET: f64 = 0.75;
/// The weight of the quiet machine (no extra, factor 1) in the fit, in
/// evaluations.
const QUIET_WEIGHT: f64 = 0.1;
/// A fit is steady after this many evaluations in a row within
/// [`STEADY_BAND`] of its prediction.
const STEADY_EVALUATIONS: u32 = 2;
const STEADY_BAND: f64 = 1.2;
/// A new configuration's first evaluation further than this from its
/// prediction corrects its calibration (a noisy calibration left it off).
const CORRECTION_BAND: f64 = 1.05;
/// The most a configuration's calibration is corrected by at once.
const MOST_CORRECTION: f64 = 2.0;

/// What the frames of each point cost, as measured and learned so far.
#[derive(Debug, Clone)]
pub struct CostModel {
    /// The frame's size before `RENDER_SCALE`, in pixels.
    size: (u32, u32),
    calibration: Calibration,
    /// Per traced pixel, for configurations the calibration did not
    /// measure (out of the budget's reach): the table's relative cost
    /// times the median of measured cost against the table's.
    unmeasured_per_pixel: BTreeMap<Config, f64>,
    fit: LiveFit,
    /// Corrections of single configurations' calibrations.
    corrections: BTreeMap<Config, f64>,
    /// Evaluations in a row within the steady band.
    steady: u32,
    /// The configuration just switched to, until its first evaluation.
    switched: Option<Config>,
    evaluations: usize,
}

/// `drawn ≈ extra_ms + factor × calibrated`, over the recent evaluations.
#[derive(Debug, Clone)]
struct LiveFit {
    extra_ms: f64,
    factor: f64,
    /// Weighted sums over the evaluations: weight, x, x², y, xy.
    sums: [f64; 5],
}

impl LiveFit {
    fn quiet() -> Self {
        Self { extra_ms: 0.0, factor: 1.0, sums: [0.0; 5] }
    }

    fn predict(&self, calibrated_ms: f64) -> f64 {
        self.extra_ms + self.factor * calibrated_ms
    }

    /// Fits in an evaluation of `drawn_ms` at a point calibrated at
    /// `calibrated_ms`; `forget` drops the evaluations before.
    fn learn(&mut self, calibrated_ms: f64, drawn_ms: f64, forget: bool) {
        let decay = if forget { 0.0 } else { FORGET };
        for sum in &mut self.sums {
            *sum *= decay;
        }
        let (x, y) = (calibrated_ms, drawn_ms);
        for (sum, term) in self.sums.iter_mut().zip([1.0, x, x * x, y, x * y]) {
            *sum += term;
        }
        let [w, sx, sxx, sy, sxy] = self.sums;
        // The quiet machine as two more observations: extra 0 (weighed in
        // ms), factor 1 (weighed at this point's calibrated time).
        let quiet_x = QUIET_WEIGHT * x * x;
        let (a, b, c) = (w + QUIET_WEIGHT, sx, sxx + quiet_x);
        let (r1, r2) = (sy, sxy + quiet_x);
        let determinant = a * c - b * b;
        if determinant.abs() < 1e-12 * (a * c).max(1e-300) {
            return;
        }
        let extra = (r1 * c - b * r2) / determinant;
        let factor = (a * r2 - b * r1) / determinant;
        self.factor = factor.clamp(0.05, 50.0);
        // No extra that would make this point's frame cost less than half
        // its measured time.
        self.extra_ms = extra.max(-0.5 * x * self.factor).min(y);
    }
}

impl CostModel {
    /// The model for frames of `size` on the adapter `calibration`
    /// measured; `table` gives the relative costs of what it did not.
    pub fn new(calibration: Calibration, table: &ErrorTable, size: (u32, u32)) -> Self {
        let mut model = Self {
            size,
            calibration,
            unmeasured_per_pixel: BTreeMap::new(),
            fit: LiveFit::quiet(),
            corrections: BTreeMap::new(),
            steady: 0,
            switched: None,
            evaluations: 0,
        };
        model.estimate_unmeasured(table);
        model
    }

    /// A calibration extended to more configurations (a larger budget).
    pub fn set_calibration(&mut self, calibration: Calibration, table: &ErrorTable) {
        self.calibration = calibration;
        self.estimate_unmeasured(table);
    }

    pub fn calibration(&self) -> &Calibration {
        &self.calibration
    }

    fn estimate_unmeasured(&mut self, table: &ErrorTable) {
        let mut ratios: Vec<f64> = self
            .calibration
            .per_megapixel
            .keys()
            .filter_map(|&config| self.calibration.per_megapixel_at(config, UNSCALED).map(|cost| (config, cost)))
            .map(|(config, cost)| cost / 1.0e6 / table.relative_cost(config))
            .collect();
        ratios.sort_by(f64::total_cmp);
        let ratio = ratios.get(ratios.len() / 2).copied().unwrap_or(0.0);
        self.unmeasured_per_pixel = table
            .configs()
            .filter(|config| !self.calibration.per_megapixel.contains_key(config))
            .map(|config| (config, ratio * table.relative_cost(config)))
            .collect();
    }

    /// Whether an evaluation has been learned from yet.
    pub fn learned(&self) -> bool {
        self.evaluations > 0
    }

    /// The frame's size, before `RENDER_SCALE`.
    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    /// A new size of the frame, before `RENDER_SCALE`: no longer steady
    /// (what the next switch finds off may be the size's doing).
    pub fn set_size(&mut self, size: (u32, u32)) {
        self.size = size;
        self.steady = 0;
    }

    /// Whether `config` was measured here (else its cost is the table's
    /// relative one against the measured ones).
    pub fn measured(&self, config: Config) -> bool {
        self.calibration.per_megapixel.contains_key(&config)
    }

    /// What a traced pixel of `config` at `scale` costs on a quiet
    /// machine, in ms.
    pub fn per_pixel_ms(&self, config: Config, scale: f64) -> f64 {
        let correction = self.corrections.get(&config).copied().unwrap_or(1.0);
        match self.calibration.per_megapixel_at(config, scale) {
            Some(cost) => correction * cost / 1.0e6,
            None => self.unmeasured_per_pixel.get(&config).copied().unwrap_or(f64::INFINITY),
        }
    }

    /// Traced pixels of the frame at `scale`.
    pub fn pixels(&self, scale: f64) -> f64 {
        pixels(self.size) * scale * scale
    }

    /// What a frame costs beyond its traced pixels at `scale`, on a quiet
    /// machine.
    pub fn overhead_ms(&self, scale: f64) -> f64 {
        self.calibration.overhead_ms(scale, self.size)
    }

    /// What a frame traced at a scale other than 1 costs beyond its
    /// pixels now.
    pub fn scaled_overhead_ms(&self) -> f64 {
        self.fit.predict(self.overhead_ms(0.5))
    }

    /// The calibrated time of a frame of `config` at `scale`.
    fn calibrated_ms(&self, config: Config, scale: f64) -> f64 {
        self.overhead_ms(scale) + self.per_pixel_ms(config, scale) * self.pixels(scale)
    }

    /// The predicted time of a frame of `config` at `scale` now.
    pub fn predicted_ms(&self, config: Config, scale: f64) -> f64 {
        self.fit.predict(self.calibrated_ms(config, scale))
    }

    /// The largest scale other than 1 at which `config` is predicted to
    /// take `target_ms`, within the limits, in hundredths.
    pub fn affordable_scale(&self, config: Config, target_ms: f64) -> f64 {
        let left = (target_ms - self.scaled_overhead_ms()).max(0.0);
        // The cost per pixel depends on the scale: a few steps from 1 find
        // the scale whose own cost fits.
        let mut scale = UNSCALED;
        for _ in 0..4 {
            let per_scale_squared = self.fit.factor * self.per_pixel_ms(config, scale) * self.pixels(1.0);
            let next = (left / per_scale_squared).sqrt();
            scale = if next.is_finite() { next.clamp(SCALE_LIMITS.0, SCALE_LIMITS.1) } else { SCALE_LIMITS.0 };
        }
        ((scale * 100.0).floor() / 100.0).max(SCALE_LIMITS.0)
    }

    /// The point in force changes to another configuration: its first
    /// evaluation may tell how far off its calibration was.
    pub fn switching(&mut self, to: Config) {
        self.switched = Some(to);
    }

    /// Learns from a median frame time of `median_ms` at `point`.
    pub fn learn(&mut self, point: Point, median_ms: f64) {
        self.evaluations += 1;
        let predicted = self.predicted_ms(point.config, point.scale);
        let off = (median_ms / predicted).max(predicted / median_ms);
        let switched = self.switched.take() == Some(point.config);
        if switched && self.steady >= STEADY_EVALUATIONS && off > CORRECTION_BAND && off < NOISE_BAND * MOST_CORRECTION
        {
            // The conditions held steady up to the switch: what the new
            // configuration's first frames took beyond the prediction is
            // its calibration's error, in its pixels' part.
            let overhead = self.fit.predict(self.overhead_ms(point.scale));
            let pixels_ms = predicted - overhead;
            if pixels_ms > 0.0 {
                let factor = ((median_ms - overhead) / pixels_ms).clamp(1.0 / MOST_CORRECTION, MOST_CORRECTION);
                *self.corrections.entry(point.config).or_insert(1.0) *= factor;
            }
        }
        let calibrated = self.calibrated_ms(point.config, point.scale);
        let predicted = self.fit.predict(calibrated);
        let off = (median_ms / predicted).max(predicted / median_ms);
        self.fit.learn(calibrated, median_ms, off > NOISE_BAND);
        self.steady = if off < STEADY_BAND { self.steady + 1 } else { 0 };
    }

    /// The live fit, for the log: extra ms a frame and the factor.
    pub fn conditions(&self) -> (f64, f64) {
        (self.fit.extra_ms, self.fit.factor)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::budget::point::Samples;

    fn table() -> ErrorTable {
        let mut text = format!("# size: 100x100\n{}\n", super::super::errors::HEADER);
        for (samples, ms) in [("1", 1.0), ("grid", 9.0), ("even8", 64.0)] {
            for scale in [0.5, 1.0, 2.0] {
                text.push_str(&format!("{samples},3,{scale},0.1,{},0.1,0.1,0.1\n", ms * scale * scale));
            }
        }
        ErrorTable::parse(&text).unwrap()
    }

    const ONE: Config = Config { samples: Samples::One, depth: 3 };
    const GRID: Config = Config { samples: Samples::Grid, depth: 3 };

    /// 2 ms a frame, 1 ms more scaled; per 10 000 pixels 3 ms (1 spp) and
    /// 40 ms (the grid).
    fn model() -> CostModel {
        let per_megapixel = [(ONE, vec![(1.0, 300.0)]), (GRID, vec![(1.0, 4000.0)])].into_iter().collect();
        CostModel::new(
            Calibration { size: (100, 100), fixed_ms: 2.0, scaled_ms: 1.0, per_megapixel },
            &table(),
            (100, 100),
        )
    }

    #[test]
    fn the_calibration_predicts_and_the_table_scales_what_it_lacks() {
        let model = model();
        assert!((model.predicted_ms(ONE, 1.0) - 5.0).abs() < 1e-9);
        assert!((model.predicted_ms(GRID, 0.5) - 13.0).abs() < 1e-9);
        // The 8×8 grid: the table's 64 against the median of the measured
        // ratios (3 of 1, 40 of 9: the upper median, 40/9 per 9).
        let even8 = Config { samples: Samples::Even(8), depth: 3 };
        assert!(!model.measured(even8));
        let expected = 2.0 + 64.0 * 40.0 / 9.0;
        assert!((model.predicted_ms(even8, 1.0) - expected).abs() < 1e-6, "{}", model.predicted_ms(even8, 1.0));
    }

    /// The panel opens (20 ms more a frame), the controller goes to a
    /// cheaper point, the panel closes: the model follows each change at
    /// once and ends where it began.
    #[test]
    fn a_transient_is_followed_at_once_and_forgotten_when_it_ends() {
        let mut model = model();
        let machine = |point: Point, extra: f64| extra + model_truth(point);
        let grid = Point { config: GRID, scale: 1.0 };
        for _ in 0..5 {
            model.learn(grid, machine(grid, 0.0));
        }
        model.learn(grid, machine(grid, 20.0));
        assert!((model.predicted_ms(GRID, 1.0) - 62.0).abs() < 1.5, "{}", model.predicted_ms(GRID, 1.0));
        let small = Point { config: GRID, scale: 0.5 };
        for _ in 0..3 {
            model.learn(small, machine(small, 20.0));
        }
        let (extra, _) = model.conditions();
        assert!(extra > 15.0, "a cheap point's excess is mostly extra: {:?}", model.conditions());
        model.learn(small, machine(small, 0.0));
        for (point, truth) in [(grid, 42.0), (small, 13.0)] {
            let predicted = model.predicted_ms(point.config, point.scale);
            assert!((predicted - truth).abs() < 0.05 * truth, "{point:?}: {predicted} for {truth}");
        }
    }

    fn model_truth(point: Point) -> f64 {
        let per_pixel = if point.config == ONE { 3.0 } else { 40.0 };
        2.0 + if point.scale == 1.0 { 0.0 } else { 1.0 } + per_pixel * point.scale * point.scale
    }

    /// A configuration whose calibration was a third too low, switched to
    /// on a steady machine, is corrected by its first evaluation; the rest
    /// keep theirs.
    #[test]
    fn a_switch_on_a_steady_machine_corrects_the_new_configuration() {
        let mut model = model();
        let one = Point { config: ONE, scale: 1.0 };
        for _ in 0..3 {
            model.learn(one, 5.0);
        }
        model.switching(GRID);
        let grid = Point { config: GRID, scale: 1.0 };
        model.learn(grid, 2.0 + 55.0);
        assert!((model.predicted_ms(GRID, 1.0) - 57.0).abs() < 0.5, "{}", model.predicted_ms(GRID, 1.0));
        assert!((model.predicted_ms(ONE, 1.0) - 5.0).abs() < 0.2, "{}", model.predicted_ms(ONE, 1.0));
    }
}
