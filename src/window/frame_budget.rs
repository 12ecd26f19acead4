//! The frame budget in the window: the controller's life (started, retuned
//! or ended as `FRAME_BUDGET_MS` changes, restarted from a point the user
//! set), the frames it is handed, and its state in words for the title and
//! the panel.

use crate::budget::{AdapterBudget, BudgetController, CostKey, ErrorTable, KeptCosts, Point};
use crate::config::{Options, PresentMode};

/// The budget T switches on when none was set: a 60 Hz display's frame.
const DEFAULT_BUDGET_MS: f64 = 1000.0 / 60.0;

/// The window's budget: its controller while `FRAME_BUDGET_MS` is above 0.
pub struct WindowBudget {
    controller: Option<AdapterBudget>,
    /// The budget the T key switches back on: the last one in force.
    to_restore: f64,
}

impl WindowBudget {
    pub fn new() -> Self {
        Self { controller: None, to_restore: DEFAULT_BUDGET_MS }
    }

    /// The options drawn: `asked` at the point the budget chose while one
    /// runs.
    pub fn drawn(&self, asked: &Options) -> Options {
        match &self.controller {
            Some(budget) => budget.controller.point().apply(asked),
            None => *asked,
        }
    }

    /// `FRAME_BUDGET_MS` of `asked` for frames of `size`: starts, retunes or
    /// ends the controller. A point the user set while it runs (DEPTH,
    /// antialiasing, the scale), `point_changed`, is where it starts again
    /// from. `key` names the adapter and shader whose costs it uses: where
    /// it differs from the running controller's (a reloaded shader file),
    /// the budget starts again on the costs kept for it, or measures them,
    /// so that the old shader's costs neither steer the new one nor are
    /// kept under the old one's name with the new one's frames in them.
    /// Returns whether a new controller started.
    pub fn update(&mut self, asked: &Options, point_changed: bool, size: (u32, u32), key: CostKey) -> bool {
        let budget_ms = asked.frame_budget_ms;
        if budget_ms <= 0.0 {
            self.controller = None;
            return false;
        }
        self.to_restore = budget_ms;
        match self.controller.as_mut() {
            Some(budget) if !point_changed && *budget.key() == key => {
                budget.set_budget(budget_ms);
                false
            }
            _ => {
                let table = ErrorTable::shipped();
                let kept = KeptCosts::from_environment();
                self.controller = Some(AdapterBudget::start(budget_ms, table, Point::of(asked), size, key, kept));
                true
            }
        }
    }

    /// The `FRAME_BUDGET_MS` the T key sets from `current`: off, or the
    /// last budget on.
    pub fn toggled(&self, current: f64) -> f64 {
        if current > 0.0 {
            0.0
        } else {
            self.to_restore
        }
    }

    /// Hands the interval since the last frame, of `size`, to the
    /// controller; the point to draw from now on where it moves.
    pub fn frame(&mut self, frame_ms: f64, size: (u32, u32)) -> Option<Point> {
        let budget = self.controller.as_mut()?;
        budget.controller.set_size(size);
        let point = budget.frame(frame_ms)?;
        let controller = &budget.controller;
        if controller.calibrating().is_none() {
            // With what a larger budget would buy, so that a budget left
            // unspent says why in the log too.
            let next = next_more_exact(controller).map_or_else(String::new, |next| format!("; {next}"));
            log::info!("frame budget {} ms: {}{next}", controller.budget_ms(), point.describe());
        }
        Some(point)
    }

    /// The budget in force in words, for the title and the panel.
    pub fn text(&self) -> Option<String> {
        let controller = &self.controller.as_ref()?.controller;
        if let Some((done, total)) = controller.calibrating() {
            return Some(format!(
                "budget {} ms: measuring this adapter's costs ({done} of {total})",
                controller.budget_ms()
            ));
        }
        let error = controller.error().map_or_else(|| "error unknown".to_string(), |error| format!("FLIP {error:.4}"));
        Some(format!("budget {} ms: {}, {error}", controller.budget_ms(), controller.point().describe()))
    }

    /// What a larger budget would buy next, in words: why a budget may be
    /// left unspent.
    pub fn next_text(&self) -> Option<String> {
        next_more_exact(&self.controller.as_ref()?.controller)
    }
}

/// `controller`'s next more exact point in words.
fn next_more_exact(controller: &BudgetController) -> Option<String> {
    let (point, error, predicted_ms) = controller.next_more_exact()?;
    Some(format!("next more exact: {} (FLIP {error:.4}) at about {predicted_ms:.1} ms", point.describe()))
}

/// Why the frame interval cannot show a budget's cost, if it cannot: under
/// vsync (or MAX_FPS) frames come no faster than the display's refresh
/// (`refresh_ms`, where known) or the cap let them.
pub fn budget_note(asked: &Options, refresh_ms: Option<f64>) -> Option<String> {
    let budget_ms = asked.frame_budget_ms;
    let refresh_ms = refresh_ms.filter(|_| asked.present_mode == PresentMode::Vsync);
    let cap_ms = (asked.max_fps > 0.0).then(|| 1000.0 / asked.max_fps);
    let floor_ms = refresh_ms.into_iter().chain(cap_ms).fold(0.0, f64::max);
    (budget_ms < 0.95 * floor_ms).then(|| {
        format!(
            "FRAME_BUDGET_MS = {budget_ms} is below the {floor_ms:.1} ms that vsync or MAX_FPS hold each frame to, \
             so the frame times cannot show what a frame costs: set PRESENT_MODE = \"immediate\" and MAX_FPS = 0, \
             or a budget of at least {floor_ms:.1}"
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_new_shader_starts_the_budget_again_and_the_same_one_retunes_it() {
        let asked = Options { frame_budget_ms: 20.0, ..Options::default() };
        let (size, old, new) =
            ((320, 180), CostKey::new("an adapter", "old shader"), CostKey::new("an adapter", "new"));
        let mut budget = WindowBudget::new();
        assert!(budget.update(&asked, false, size, old.clone()), "the first update starts it");
        let retuned = Options { frame_budget_ms: 25.0, ..asked };
        assert!(!budget.update(&retuned, false, size, old), "a new budget for the same shader retunes it");
        assert!(budget.update(&retuned, false, size, new.clone()), "a reloaded shader starts it again");
        assert_eq!(budget.controller.as_ref().map(|budget| budget.key()), Some(&new));
        assert!(!budget.update(&Options { frame_budget_ms: 0.0, ..asked }, false, size, new), "0 ends it");
        assert!(budget.controller.is_none());
    }
}
