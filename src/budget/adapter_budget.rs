//! A budget controller whose costs are this adapter's: read from the kept
//! file when it starts ([`KeptCosts`]), else measured by the controller and
//! kept for the next start; the log says which, what it measures and how
//! long that took.

use std::time::Instant;

use super::controller::BudgetController;
use super::errors::ErrorTable;
use super::kept_costs::{CostKey, KeptCosts};
use super::point::Point;

/// The window's and the benchmark's controller, with its costs kept.
#[derive(Debug, Clone)]
pub struct AdapterBudget {
    pub controller: BudgetController,
    kept: KeptCosts,
    key: CostKey,
    /// Since when the costs are being measured.
    measuring_since: Option<Instant>,
}

impl AdapterBudget {
    /// A controller for `budget_ms` a frame for frames of `size` on the
    /// adapter and build of `key`, from the costs `kept` for them or, where
    /// none are, measuring them from `start`.
    pub fn start(
        budget_ms: f64,
        table: &ErrorTable,
        start: Point,
        size: (u32, u32),
        key: CostKey,
        kept: KeptCosts,
    ) -> Self {
        let known = kept.load(&key, size);
        let from_file = known.as_ref().map(|known| known.size);
        let controller = BudgetController::new(budget_ms, table, start, size, known);
        let mut budget = Self { controller, kept, key, measuring_since: None };
        if let (Some((width, height)), None) = (from_file, budget.controller.calibrating()) {
            let path = budget.kept.path(&budget.key).map_or_else(String::new, |path| path.display().to_string());
            log::info!("frame budget: the costs of {} at {width}×{height} read from {path}", budget.key.adapter);
        }
        budget.note_measuring();
        budget
    }

    /// Logs a measurement that starts.
    fn note_measuring(&mut self) {
        let Some((_, points)) = self.controller.calibrating() else { return };
        if self.measuring_since.is_none() {
            self.measuring_since = Some(Instant::now());
            let (width, height) = self.controller.model().map_or((0, 0), |model| model.size());
            let at = if width > 0 { format!(" (kept ones, {width}×{height})") } else { String::new() };
            log::info!(
                "frame budget: measuring what frames cost on {}{at}: {points} points or more, a few frames each",
                self.key.adapter
            );
        }
    }

    /// A new budget: what it newly reaches is measured.
    /// The adapter and build whose costs this budget measures and keeps.
    pub fn key(&self) -> &CostKey {
        &self.key
    }

    pub fn set_budget(&mut self, budget_ms: f64) {
        self.controller.set_budget(budget_ms);
        self.note_measuring();
    }

    /// Hands a frame's time to the controller; the point to draw from now
    /// on when it changes. A measurement that ends is kept.
    pub fn frame(&mut self, frame_ms: f64) -> Option<Point> {
        let point = self.controller.frame(frame_ms);
        if let Some(calibration) = self.controller.take_calibration() {
            let seconds = self.measuring_since.take().map_or(0.0, |since| since.elapsed().as_secs_f64());
            let count = calibration.per_megapixel.len();
            match self.kept.save(&self.key, &calibration) {
                Ok(path) => log::info!(
                    "frame budget: measured {count} configurations in {seconds:.1} s, kept in {}",
                    path.display()
                ),
                Err(error) => log::warn!("frame budget: measured {count} configurations in {seconds:.1} s; {error}"),
            }
        }
        point
    }
}
