//! What a decision may spend, and the measured costs that say which horizon fits.
//!
//! A wall-clock budget (`controller.decision_budget_us`, the FMU's `decision_budget`) makes the
//! planner anytime: it starts from the better of the warm start and the actor's own plan and
//! stops before a phase would overrun the budget ([`crate::control::SolveLimits`]); with emotion
//! modulation the horizon the emotion asks for is capped by what fits, from decision times
//! modelled as a + b·H and learned as decisions are made. Results then depend on the machine's
//! speed. An iteration budget (`max_iterations_per_decision`) does the same deterministically.

use crate::control::ilqr::Spread;
use serde::{Deserialize, Serialize};

/// The budget of one decision (nothing limited by default).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct DecisionBudget {
    /// Wall-clock seconds per decision.
    pub seconds: Option<f64>,
    /// iLQR iterations per decision (0: evaluate the warm start and the actor's plan only).
    pub max_iterations: Option<usize>,
}

impl DecisionBudget {
    pub fn is_active(&self) -> bool {
        self.seconds.is_some() || self.max_iterations.is_some()
    }
}

/// Decision time ≈ a + b·H: a from model-free decisions, b per horizon step from planned ones
/// (exponential averages, newest weight 1/8). Timing only, never saved.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DecisionCosts {
    base: Option<f64>,
    per_step: Option<f64>,
    /// The anytime start (rolling out and pricing the candidates), seconds per step, by
    /// candidate count (1 or 2), predicted cautiously (mean + 2 deviations).
    start_per_step: [Option<Spread>; 2],
}

const NEWEST_WEIGHT: f64 = 0.125;

fn average(slot: &mut Option<f64>, v: f64) {
    *slot = Some(match *slot {
        None => v,
        Some(old) => old + NEWEST_WEIGHT * (v - old),
    });
}

impl DecisionCosts {
    pub fn observe(&mut self, horizon: usize, seconds: f64) {
        if horizon == 0 {
            average(&mut self.base, seconds);
        } else {
            let per = (seconds - self.base.unwrap_or(0.0)).max(0.0) / horizon as f64;
            average(&mut self.per_step, per);
        }
    }

    pub fn observe_start(&mut self, horizon: usize, candidates: usize, seconds: f64) {
        let slot = &mut self.start_per_step[candidates.clamp(1, 2) - 1];
        Spread::update(slot, seconds / horizon.max(1) as f64);
    }

    /// The start was skipped for the budget: shrink its estimate by 1% so that a stale one is
    /// retried eventually.
    pub fn skipped_start(&mut self, candidates: usize) {
        if let Some(v) = self.start_per_step[candidates.clamp(1, 2) - 1].as_mut() {
            v.shrink();
        }
    }

    /// Predicted seconds of the anytime start (0 until measured).
    pub fn predicted_start(&self, horizon: usize, candidates: usize) -> f64 {
        self.start_per_step[candidates.clamp(1, 2) - 1].map_or(0.0, |s| s.cautious())
            * horizon as f64
    }

    /// The longest horizon ≤ `h_max` whose predicted decision time fits `budget` seconds
    /// (`h_max` until a planned decision has been measured; 0 if not even one step fits).
    pub fn longest_fitting(&self, budget: f64, h_max: usize) -> usize {
        match self.per_step {
            None => h_max,
            Some(b) if b <= 0.0 => h_max,
            Some(b) => {
                let room = budget - self.base.unwrap_or(0.0);
                ((room / b).floor().max(0.0) as usize).min(h_max)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_horizon_cap_follows_the_measured_costs() {
        let mut c = DecisionCosts::default();
        assert_eq!(c.longest_fitting(1e-3, 6), 6, "unmeasured: no cap");
        c.observe(0, 2e-5);
        c.observe(4, 2e-5 + 4.0 * 1.5e-4);
        // (1e-3 − 2e-5) / 1.5e-4 = 6.53 → 6; with 5e-4: 3.2 → 3.
        assert_eq!(c.longest_fitting(1e-3, 25), 6);
        assert_eq!(c.longest_fitting(5e-4, 25), 3);
        assert_eq!(c.longest_fitting(1e-5, 25), 0);
        assert_eq!(c.longest_fitting(1.0, 4), 4, "never beyond H_max");
    }
}
