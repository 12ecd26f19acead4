//! The frame budget's choice: given what the cost model predicts, the point
//! with the lowest error (from the [`ErrorTable`]) that fits the budget,
//! and when to move to it.
//!
//! Steady by construction, as the dynamic-resolution controllers of game
//! engines are: a dead band around the budget in which nothing changes,
//! decreases at once but increases of the scale amortised over several
//! evaluations, and a change of configuration (which may build a pipeline)
//! only when the better one has been proposed twice in a row, promises
//! clearly less error than the one in force, and the last such change is a
//! while ago, or at once where the one in force went over the budget and
//! another that fits is clearly more exact than it is at a smaller scale.
//! Where more than a fifth of the budget is left, any more exact point
//! predicted to fit is worth the change. It remembers nothing of the
//! conditions (the cost model does, and forgets a transient when it ends),
//! so after one it goes back to what it would choose from a fresh start.

use super::cost_model::CostModel;
use super::errors::ErrorTable;
use super::point::{Config, Point, SCALE_LIMITS, UNSCALED};

/// The share of the budget a new point aims at: head room for noise.
pub const AIM: f64 = 0.92;
/// Above this share of the budget the scale comes down at once.
const OVER: f64 = 1.05;
/// Below this share it goes up, amortised.
const UNDER: f64 = 0.85;
/// Below this share of the budget, any more exact configuration that is
/// predicted to fit is taken (above it, only a clearly more exact one).
const UNSPENT: f64 = 0.8;
/// The most the traced pixels grow in one evaluation.
const MAX_GROWTH: f64 = 1.3;
/// A new configuration must promise at most this share of the error of
/// the one in force at its own best scale.
pub const SWITCH_GAIN: f64 = 0.9;
/// …or at most this share where the budget is left unspent and the new
/// one takes at least [`UNSPENT_GROWTH`] times the time of the one in force.
const UNSPENT_SWITCH_GAIN: f64 = 0.99;
const UNSPENT_GROWTH: f64 = 1.05;
/// Evaluations in a row that must propose the same new configuration.
const SWITCH_PROPOSALS: u32 = 2;
/// Frames between two changes of configuration, at least.
const SWITCH_COOLDOWN: usize = 12;
/// A smaller scale is taken for its error only below this share of the
/// error at the scale in force.
const SCALE_GAIN: f64 = 0.98;
/// A point that went over the budget is not moved up to again for this
/// many evaluations, twice as many each time it goes over again (up to
/// [`MOST_OVER_HOLD`]): where the costs measured say it fits and it does
/// not, the scale would otherwise jump to it and away every evaluation.
const OVER_HOLD: u32 = 15;
const MOST_OVER_HOLD: u32 = 240;
/// Scale changes smaller than this fraction are not made.
const SCALE_DEAD_BAND: f64 = 0.02;

/// What the choice remembers between evaluations.
#[derive(Debug, Clone)]
pub struct Policy {
    budget_ms: f64,
    /// The configuration proposed last, and how many evaluations in a row.
    proposal: Option<(Config, u32)>,
    frames_since_switch: usize,
    /// The last point that went over the budget: evaluations left of its
    /// hold, and the hold's length.
    went_over: Option<(Point, u32, u32)>,
}

/// The best scale of one configuration: where, its predicted time,
/// whether that fits, its error.
#[derive(Debug, Clone, Copy)]
struct Best {
    scale: f64,
    ms: f64,
    fits: bool,
    error: f64,
}

impl Policy {
    pub fn new(budget_ms: f64) -> Self {
        Self { budget_ms, proposal: None, frames_since_switch: SWITCH_COOLDOWN, went_over: None }
    }

    pub fn budget_ms(&self) -> f64 {
        self.budget_ms
    }

    /// A new budget: the proposal so far was for the old one.
    pub fn set_budget(&mut self, budget_ms: f64) {
        self.budget_ms = budget_ms;
        self.proposal = None;
    }

    /// Counts one frame drawn (the cooldown between changes of
    /// configuration is in frames).
    pub fn frame_drawn(&mut self) {
        self.frames_since_switch += 1;
    }

    /// The most exact scale of `config` that is predicted to fit: the
    /// affordable one or a measured one below it (the error need not fall
    /// with the scale: scale 1 is sharper than 1.05, and for antialiased
    /// configurations than any scale short of 2, docs/tradeoff.md).
    fn best_scale(&self, model: &CostModel, table: &ErrorTable, config: Config) -> Best {
        let aim = AIM * self.budget_ms;
        let affordable = model.affordable_scale(config, aim);
        let predicted = |scale: f64| model.predicted_ms(config, scale);
        // Scale 1 draws without the scaled frame's extra cost, so it may fit
        // where the scales just below it do not.
        let unscaled = predicted(UNSCALED) <= aim;
        let error = |scale: f64| table.error(config, scale).unwrap_or(f64::INFINITY);
        let best = table
            .scales(config)
            .filter(|&scale| scale < affordable || (scale == UNSCALED && unscaled))
            .chain([affordable])
            // Of two as exact, the larger: the table claims no more for it,
            // and more traced pixels are never less exact below 1.
            .min_by(|&a, &b| error(a).total_cmp(&error(b)).then(b.total_cmp(&a)))
            .unwrap_or(affordable);
        let ms = predicted(best);
        Best { scale: best, ms, fits: ms <= OVER * self.budget_ms, error: error(best) }
    }

    /// The most exact point predicted to fit, over every configuration, or
    /// where none does the cheapest configuration at the smallest scale.
    fn best(&self, model: &CostModel, table: &ErrorTable) -> Option<(Config, Best)> {
        let candidates: Vec<(Config, Best)> =
            table.configs().map(|config| (config, self.best_scale(model, table, config))).collect();
        candidates
            .iter()
            .filter(|(_, best)| best.fits)
            .min_by(|a, b| a.1.error.total_cmp(&b.1.error))
            .or_else(|| {
                candidates
                    .iter()
                    .min_by(|a, b| model.per_pixel_ms(a.0, UNSCALED).total_cmp(&model.per_pixel_ms(b.0, UNSCALED)))
            })
            .copied()
    }

    /// The point a fresh start chooses: the most exact predicted to fit.
    pub fn choose(&self, model: &CostModel, table: &ErrorTable) -> Option<Point> {
        self.best(model, table).map(|(config, best)| Point { config, scale: best.scale })
    }

    /// The point to move to from `point`, whose frames the model just
    /// learned from; `None` to stay.
    pub fn decide(&mut self, model: &CostModel, table: &ErrorTable, point: Point) -> Option<Point> {
        let current = point.config;
        let (best, chosen) = self.best(model, table)?;
        let own = self.best_scale(model, table, current);

        // What the point in force takes by the costs learned: the fit over
        // the recent evaluations, so that one median of four does not move
        // the scale up and down.
        let smoothed_ms = model.predicted_ms(current, point.scale);
        let over = smoothed_ms > OVER * self.budget_ms;
        self.note_over(point, over);
        // Where the budget is left unspent and the configuration in force
        // cannot grow into it, one that does (it takes more of the
        // budget) and is more exact at all is worth the change; one that
        // takes no more would be a coin toss between two, which the noise
        // would turn back and forth.
        let unspent = smoothed_ms < UNSPENT * self.budget_ms && own.scale <= point.scale * (1.0 + SCALE_DEAD_BAND);
        let spends_it = unspent && chosen.ms > UNSPENT_GROWTH * smoothed_ms;
        let cheaper = model.per_pixel_ms(best, chosen.scale) < model.per_pixel_ms(current, own.scale);
        let clearly_better = chosen.error < SWITCH_GAIN * own.error
            || (spends_it && chosen.error < UNSPENT_SWITCH_GAIN * own.error)
            || (!own.fits && (chosen.fits || cheaper));
        // Over the budget, a configuration that fits and is clearly more
        // exact than the one in force at its smaller scale is a correction,
        // taken at once; an upgrade waits to be proposed again and for the
        // cooldown.
        let correction = over && chosen.fits && chosen.error < SWITCH_GAIN * own.error;
        if best != current && (clearly_better || correction) {
            let count = match self.proposal {
                Some((proposed, count)) if proposed == best => count + 1,
                _ => 1,
            };
            self.proposal = Some((best, count));
            if correction || (count >= SWITCH_PROPOSALS && self.frames_since_switch >= SWITCH_COOLDOWN) {
                self.proposal = None;
                self.frames_since_switch = 0;
                return Some(Point { config: best, scale: chosen.scale });
            }
        } else {
            self.proposal = None;
        }
        self.scale_step(table, point, own, smoothed_ms, over)
    }

    /// Within the configuration: the scale. Down at once when over the
    /// budget or when a smaller scale is more exact; at once to a scale
    /// both more exact and predicted cheaper (1 from just below it, which
    /// pays the scaled frame's filter); else up, amortised, only when well
    /// under the budget, straight to the best scale where the scales on
    /// the way are less exact.
    fn scale_step(&self, table: &ErrorTable, point: Point, own: Best, smoothed_ms: f64, over: bool) -> Option<Point> {
        let scale = point.scale;
        let error = |scale: f64| table.error(point.config, scale).unwrap_or(f64::INFINITY);
        let wanted = if over {
            own.scale.min(scale)
        } else if (own.scale < scale && own.error < SCALE_GAIN * error(scale))
            || (own.scale > scale && own.error < error(scale) && own.ms <= smoothed_ms)
        {
            own.scale
        } else if smoothed_ms < UNDER * self.budget_ms && own.scale > scale {
            let step = own.scale.min(scale * MAX_GROWTH.sqrt());
            if error(step) <= error(scale) {
                step
            } else if own.error < error(scale) {
                own.scale
            } else {
                // Never up to a less exact scale (just above 1), which the
                // next evaluation would leave again.
                scale
            }
        } else {
            scale
        };
        let wanted = ((wanted * 100.0).round() / 100.0).clamp(SCALE_LIMITS.0, SCALE_LIMITS.1);
        let wanted = match self.went_over {
            Some((over, left, _))
                if left > 0 && over.config == point.config && wanted >= over.scale && wanted > scale =>
            {
                // Up only as the amortised steps go, and short of the point
                // that went over.
                let below = ((over.scale * (1.0 - SCALE_DEAD_BAND)) * 100.0).floor() / 100.0;
                let step = if smoothed_ms < UNDER * self.budget_ms { scale * MAX_GROWTH.sqrt() } else { scale };
                (((step.min(below)) * 100.0).floor() / 100.0).max(scale)
            }
            _ => wanted,
        };
        ((wanted - scale).abs() > SCALE_DEAD_BAND * scale).then_some(Point { config: point.config, scale: wanted })
    }

    /// Counts down the hold of the point that went over, and starts one
    /// (longer if it is the same point again) when `point` did.
    fn note_over(&mut self, point: Point, over: bool) {
        if let Some((_, left, _)) = self.went_over.as_mut() {
            *left = left.saturating_sub(1);
        }
        if over {
            let hold = match self.went_over {
                Some((last, _, hold)) if last == point => (hold * 2).min(MOST_OVER_HOLD),
                _ => OVER_HOLD,
            };
            self.went_over = Some((point, hold, hold));
        }
    }
}
