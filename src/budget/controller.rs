//! The controller behind `FRAME_BUDGET_MS`: it first measures what frames
//! cost on this adapter where it has no kept measurement
//! (`calibrating`), then every few frames takes the median of the frame
//! times it was given, lets the cost model learn from it (`cost_model`:
//! what each point costs now) and the policy choose (`policy`: the point
//! with the lowest error that is predicted to fit, and when to move).

use super::calibrating::{Calibrating, Step};
use super::calibration::Calibration;
use super::cost_model::CostModel;
use super::errors::ErrorTable;
use super::point::{Point, SCALE_LIMITS};
use super::policy::{Policy, SWITCH_GAIN};
use super::settling::Settling;
use crate::statistics::median_of;

/// Frames whose median makes one evaluation.
const EVALUATION_FRAMES: usize = 4;

/// Holds frames to a budget by choosing points of the trade.
#[derive(Debug, Clone)]
pub struct BudgetController {
    table: ErrorTable,
    size: (u32, u32),
    /// Once the adapter's costs are known.
    model: Option<CostModel>,
    /// While they are measured (at the start, or for what a larger budget
    /// reaches).
    calibrating: Option<Calibrating>,
    /// A measurement finished and not yet taken to be kept.
    finished: Option<Calibration>,
    policy: Policy,
    point: Point,
    times: Vec<f64>,
    settle: Settling,
    changes: usize,
}

impl BudgetController {
    /// A controller for `budget_ms` a frame for frames of `size`: with
    /// `known` costs of this adapter (kept from an earlier start) it
    /// starts at the point they choose, else it first measures them,
    /// starting from `start`.
    pub fn new(budget_ms: f64, table: &ErrorTable, start: Point, size: (u32, u32), known: Option<Calibration>) -> Self {
        let start = Point { scale: start.scale.clamp(SCALE_LIMITS.0, SCALE_LIMITS.1), ..start };
        let mut controller = Self {
            table: table.clone(),
            size,
            model: None,
            calibrating: None,
            finished: None,
            policy: Policy::new(budget_ms),
            point: start,
            times: Vec::new(),
            settle: Settling::after_build(),
            changes: 0,
        };
        match Calibrating::new(table, size, budget_ms, known.clone()) {
            Some(calibrating) => {
                controller.point = calibrating.point();
                controller.calibrating = Some(calibrating);
            }
            None => {
                let known = known.expect("nothing to measure only where costs are known");
                controller.start_running(CostModel::new(known, table, size));
            }
        }
        controller
    }

    /// Runs on `model` from the point a fresh start chooses.
    fn start_running(&mut self, model: CostModel) {
        if let Some(point) = self.policy.choose(&model, &self.table) {
            self.point = point;
        }
        self.model = Some(model);
        self.restart_evaluation(Settling::after_build());
    }

    pub fn budget_ms(&self) -> f64 {
        self.policy.budget_ms()
    }

    /// The point in force.
    pub fn point(&self) -> Point {
        self.point
    }

    /// While the adapter's costs are measured: points measured and known
    /// to be left.
    pub fn calibrating(&self) -> Option<(usize, usize)> {
        self.calibrating.as_ref().map(Calibrating::progress)
    }

    /// A measurement of this adapter's costs just finished: to keep.
    pub fn take_calibration(&mut self) -> Option<Calibration> {
        self.finished.take()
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
        let model = self.model.as_ref().filter(|_| self.evaluated())?;
        self.table
            .rows()
            .filter(|row| row.flip_mean < SWITCH_GAIN * error)
            .map(|row| {
                let point = Point { config: row.config, scale: row.scale };
                (point, row.flip_mean, model.predicted_ms(row.config, row.scale))
            })
            .min_by(|a, b| a.2.total_cmp(&b.2))
    }

    /// Whether a median has been evaluated yet (before, nothing is learned).
    pub fn evaluated(&self) -> bool {
        self.model.as_ref().is_some_and(CostModel::learned)
    }

    /// How many times the point changed, measuring left out.
    pub fn changes(&self) -> usize {
        self.changes
    }

    /// The cost model, once the costs are measured.
    pub fn model(&self) -> Option<&CostModel> {
        self.model.as_ref()
    }

    /// A new size of the frame (a resized window): the times so far belong
    /// to the old one.
    pub fn set_size(&mut self, size: (u32, u32)) {
        if size != self.size {
            self.size = size;
            if let Some(model) = self.model.as_mut() {
                model.set_size(size);
            }
            if let Some(calibrating) = self.calibrating.as_mut() {
                calibrating.set_size(size);
                self.point = calibrating.point();
            }
            self.restart_evaluation(Settling::after_resize());
        }
    }

    /// A new budget; the learned costs stay, and what it newly reaches is
    /// measured.
    pub fn set_budget(&mut self, budget_ms: f64) {
        self.policy.set_budget(budget_ms);
        if let (Some(model), None) = (&self.model, &self.calibrating) {
            let known = Some(model.calibration().clone());
            self.calibrating = Calibrating::new(&self.table, self.size, budget_ms, known);
            if let Some(calibrating) = &self.calibrating {
                self.point = calibrating.point();
                self.restart_evaluation(Settling::after_build());
            }
        }
    }

    /// Takes the time of the frame just drawn at [`Self::point`]; returns
    /// the point to draw from now on when it changes.
    pub fn frame(&mut self, frame_ms: f64) -> Option<Point> {
        self.policy.frame_drawn();
        if !frame_ms.is_finite() || frame_ms <= 0.0 {
            return None;
        }
        if let Some(calibrating) = self.calibrating.as_mut() {
            return match calibrating.frame(frame_ms) {
                Step::Same => None,
                Step::Next(point) => {
                    self.point = point;
                    Some(point)
                }
                Step::Done(calibration) => {
                    self.calibrating = None;
                    self.finished = Some(calibration.clone());
                    match self.model.take() {
                        Some(mut model) => {
                            model.set_calibration(calibration, &self.table);
                            self.start_running(model);
                        }
                        None => self.start_running(CostModel::new(calibration, &self.table, self.size)),
                    }
                    Some(self.point)
                }
            };
        }
        if self.settle.settling(frame_ms) {
            return None;
        }
        self.times.push(frame_ms);
        if self.times.len() < EVALUATION_FRAMES {
            return None;
        }
        let median = median_of(&self.times);
        self.times.clear();
        let model = self.model.as_mut()?;
        model.learn(self.point, median);
        let next = self.policy.decide(model, &self.table, self.point)?;
        if next.config != self.point.config {
            model.switching(next.config);
        }
        let settle = Settling::after_move(self.point, next);
        self.point = next;
        self.changes += 1;
        self.restart_evaluation(settle);
        Some(next)
    }

    /// Starts evaluating again, after `settle`.
    fn restart_evaluation(&mut self, settle: Settling) {
        self.times.clear();
        self.settle = settle;
    }
}
