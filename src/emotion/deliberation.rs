//! The value of deliberation (limbic's wiring, `emotion.deliberation_every`): now and then the
//! controller plans at H_max from the habit's own rollout and asks what that plan is worth
//! against the habit. The prediction errors and the episodic signal judge the habit only
//! against its own history, so a habit that is consistently poor reads as calm; this probe is
//! what compares it with what planning would do (the metareasoning idea of a value of
//! computation, READING-NOTES §10 on AOP).

use serde::{Deserialize, Serialize};

/// What a probe measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DeliberationMeasure {
    /// What the plan gains in the model, ΔJ = J(habit) − J(plan), against the running mean of
    /// |J(habit)| ([`cost_value`]).
    #[default]
    Cost,
    /// How far planning moves the action taken now from the habit's, as a share of the action
    /// box ([`action_value`]): a habit whose action planning would keep needs no planning
    /// here, whatever the costs' scale.
    Action,
}

/// A probe's outcome: the costs of the habit's rollout and of the plan found from it, and how
/// far the plan moved the first action (share of the box, in [0, 1]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Probe {
    pub habit_cost: f64,
    pub plan_cost: f64,
    pub action_shift: f64,
}

/// The `cost` measure in [0, 1): tanh(ΔJ / (scale · |J|‾)), with ΔJ = J(habit) − J(plan) (a
/// plan never costs more than its start, but a budget-stopped one may not have gained: then 0)
/// and |J|‾ the running mean magnitude of the habit's cost.
pub fn cost_value(habit_cost: f64, plan_cost: f64, scale: f64, mean_cost: f64) -> f64 {
    let gain = (habit_cost - plan_cost).max(0.0);
    (gain / (scale * mean_cost).max(1e-12)).tanh()
}

/// The `action` measure in [0, 1): tanh(shift / scale), the shift being a share of the box.
pub fn action_value(action_shift: f64, scale: f64) -> f64 {
    (action_shift.max(0.0) / scale.max(1e-12)).tanh()
}
