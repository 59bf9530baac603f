//! What the habit alone would do, priced as a plan is: the probe of the value of deliberation
//! that keeps the warm start (`emotion.deliberation_warm`).
//!
//! A probe compares J(habit) with J(plan). Planned from the habit's own rollout, as the first
//! form of the probe does, the probe's solve throws away the warm start: with two solver
//! iterations per decision a plan is the work of many consecutive decisions, so every probe
//! (one decision in ten) restarts the planner cold, and an emotion that plans on most decisions
//! still plans worse than MB. Priced separately instead, the habit's rollout gives J(habit) at
//! the cost of one rollout, and the probe's solve continues the previous plan as MB's would.

use super::outcomes::AgentError;
use super::planner::{action_shift, planning_dynamics, Models, Planner};

impl Planner {
    /// Whether a warm start is there to keep (a plan whose next controls still apply).
    pub fn has_warm_start(&self) -> bool {
        self.plan_len > 0
    }

    /// End a held plan (`controller.replan_every`) without forgetting the warm start: the next
    /// decision solves, from where the held plan has got to.
    pub fn end_hold(&mut self) {
        self.held.clear();
    }

    /// J(habit): the actor's own `h`-step rollout from x through the planning model, priced as
    /// a solve prices its start (eq 12's running cost, discounted, plus the critic's terminal
    /// value at x_H, eqs 17–19). The habit's first control goes into `habit_action`; the warm
    /// start and the next solve are untouched.
    pub fn price_habit(
        &mut self,
        models: &mut Models<'_>,
        x: &[f64],
        h: usize,
    ) -> Result<f64, AgentError> {
        let hm = h * models.lower.len();
        let plan = &mut self.candidates[..hm];
        let model = planning_dynamics(models.ensemble, models.precision);
        let ac = &mut *models.actor_critic;
        self.ilqr
            .rollout_candidates(model, x, plan, &[0], &mut |s: &[f64], u: &mut [f64]| {
                ac.policy(s, u)
            })?;
        let mut cost = [0.0];
        let (reward, discount) = (models.reward, models.discount);
        let (ilqr, plan) = (&mut self.ilqr, &self.candidates[..hm]);
        self.horizon_value.with(
            models.critic_terminal,
            models.actor_critic,
            (models.lower, models.upper),
            |terminal| ilqr.cost_candidates(reward, discount, terminal, plan, &mut cost),
        );
        let m = models.lower.len();
        self.habit_action.copy_from_slice(&self.candidates[..m]);
        Ok(cost[0])
    }

    /// How far `action` lies from the habit's first control of the last [`Planner::price_habit`],
    /// as a share of the action box (the `action` measure of a warm probe).
    pub fn shift_from_habit(&self, action: &[f64], bounds: (&[f64], &[f64])) -> f64 {
        action_shift(&self.habit_action, action, bounds)
    }
}
