//! The controller behind `FRAME_BUDGET_MS`: every few frames it takes the
//! median of the frame times it was given, lets the cost model learn from
//! it (`cost_model`: what a traced pixel of each configuration costs now)
//! and the policy choose (`policy`: the point with the lowest error that is
//! predicted to fit, and when to move).

use super::cost_model::CostModel;
use super::errors::ErrorTable;
use super::point::{Point, SCALE_LIMITS};
use super::policy::{Policy, SWITCH_GAIN};
use crate::statistics::median_of;

/// Frames whose median makes one evaluation.
const EVALUATION_FRAMES: usize = 4;
/// Frames not counted after a change (a new texture size, a new pipeline).
const SETTLE_FRAMES: usize = 1;

/// Holds frames to a budget by choosing points of the trade.
#[derive(Debug, Clone)]
pub struct BudgetController {
    table: ErrorTable,
    model: CostModel,
    policy: Policy,
    point: Point,
    times: Vec<f64>,
    settle: usize,
    changes: usize,
}

impl BudgetController {
    /// A controller for `budget_ms` a frame, starting at `start` for frames
    /// of `size`.
    pub fn new(budget_ms: f64, table: &ErrorTable, start: Point, size: (u32, u32)) -> Self {
        let start = Point { scale: start.scale.clamp(SCALE_LIMITS.0, SCALE_LIMITS.1), ..start };
        Self {
            table: table.clone(),
            model: CostModel::new(table, size),
            policy: Policy::new(budget_ms),
            point: start,
            times: Vec::new(),
            settle: SETTLE_FRAMES,
            changes: 0,
        }
    }

    pub fn budget_ms(&self) -> f64 {
        self.policy.budget_ms()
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
    /// more exact than the one in force (at most `SWITCH_GAIN` of its
    /// error, as a change of configuration asks), the one predicted to take
    /// the least time, with its error and that time in ms (by the costs
    /// learned, so `None` before the first evaluation, and where nothing is
    /// more exact). Where a budget is left unspent, this is most likely
    /// why: the next measured step costs more than the budget (a scale
    /// between the table's rows, which the controller also draws, is not
    /// counted here).
    pub fn next_more_exact(&self) -> Option<(Point, f64, f64)> {
        let error = self.error()?;
        self.table
            .rows()
            .filter(|row| row.flip_mean < SWITCH_GAIN * error)
            .filter_map(|row| {
                let point = Point { config: row.config, scale: row.scale };
                Some((point, row.flip_mean, self.model.predicted_ms(row.config, row.scale)?))
            })
            .min_by(|a, b| a.2.total_cmp(&b.2))
    }

    /// Whether a median has been evaluated yet (before, nothing is learned).
    pub fn evaluated(&self) -> bool {
        self.model.learned()
    }

    /// How many times the point changed.
    pub fn changes(&self) -> usize {
        self.changes
    }

    /// The cost model, as learned so far.
    pub fn model(&self) -> &CostModel {
        &self.model
    }

    /// A new size of the frame (a resized window): the times so far belong
    /// to the old one.
    pub fn set_size(&mut self, size: (u32, u32)) {
        if size != self.model.size() {
            self.model.set_size(size);
            self.restart_evaluation();
        }
    }

    /// A new budget; the learned costs stay.
    pub fn set_budget(&mut self, budget_ms: f64) {
        self.policy.set_budget(budget_ms);
    }

    /// Takes the time of the frame just drawn at [`Self::point`]; returns
    /// the point to draw from now on when it changes.
    pub fn frame(&mut self, frame_ms: f64) -> Option<Point> {
        self.policy.frame_drawn();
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
        let median = median_of(&self.times);
        self.times.clear();
        self.model.learn(self.point, median);
        let next = self.policy.decide(&self.model, &self.table, self.point)?;
        if next.config != self.point.config {
            self.model.switching();
        }
        self.point = next;
        self.changes += 1;
        self.restart_evaluation();
        Some(next)
    }

    fn restart_evaluation(&mut self) {
        self.times.clear();
        self.settle = SETTLE_FRAMES;
    }
}
