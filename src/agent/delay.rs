//! Control when the action takes effect one period late.
//!
//! Co-simulation masters commonly step every FMU from the previous communication point's values
//! (Jacobi): over [t_k, t_k+1] the plant applies the action the controller output at t_k, which
//! it decided from the observation of t_k−1. A controller that knows this (`action_delay = 1`)
//! pairs each transition with the action really applied — (x_k, u_k−1) → x_k+1 — and decides
//! u_k for the state it will act in: x̂_k+1 = μ̄(x_k, u_k−1), the model's prediction through the
//! pending action.

use super::{planning_dynamics, Agent, AgentError, Decision};
use crate::error::{check_finite, check_len};

impl Agent {
    /// The decision (as [`Agent::act`]) for the state the plant will be in once it has applied
    /// `pending` from `x`: the model's x̂ = μ̄(x, pending), clamped into the observations'
    /// declared ranges (the model may extrapolate past a physical bound, e.g. sin θ = 1.05; the
    /// plant cannot). During the random warm-up, and before the model has learned anything, the
    /// action is drawn at `x` as usual.
    pub fn act_after(
        &mut self,
        x: &[f64],
        pending: &[f64],
        explore: bool,
    ) -> Result<Decision, AgentError> {
        let mut d = Decision::default();
        self.act_after_into(x, pending, explore, &mut d)?;
        Ok(d)
    }

    /// [`Agent::act_after`] into `d`, reusing its action's allocation.
    pub fn act_after_into(
        &mut self,
        x: &[f64],
        pending: &[f64],
        explore: bool,
        d: &mut Decision,
    ) -> Result<(), AgentError> {
        self.act_after_checked(x, None, pending, explore, d)
    }

    /// [`Agent::act_after_into`], on an observation already checked when `inside` says
    /// whether it lies inside its ranges (None: check it here).
    pub(super) fn act_after_checked(
        &mut self,
        x: &[f64],
        inside: Option<bool>,
        pending: &[f64],
        explore: bool,
        d: &mut Decision,
    ) -> Result<(), AgentError> {
        check_len("pending action", pending, self.task.action_dim())?;
        check_finite("pending action", pending)?;
        self.tick_learning()?;
        let inside = match inside {
            Some(inside) => inside,
            None => self.admit(x)?,
        };
        self.with_admission(x, inside, |a, x| {
            a.act_after_admitted(x, pending, explore, d)
        })
    }

    fn act_after_admitted(
        &mut self,
        x: &[f64],
        pending: &[f64],
        explore: bool,
        d: &mut Decision,
    ) -> Result<(), AgentError> {
        if self.episodes_learned == 0 || self.replay.is_empty() {
            return self.act_admitted(x, explore, d);
        }
        let mut ahead = std::mem::take(&mut self.ahead);
        planning_dynamics(&mut self.ensemble, self.config.planning_precision)
            .step(x, pending, &mut ahead);
        for (i, a) in ahead.iter_mut().enumerate() {
            // NaN stays NaN (and is refused by `act`).
            *a = a.clamp(self.obs_lower[i], self.obs_upper[i]);
        }
        let r = self.act_admitted(&ahead, explore, d);
        self.ahead = ahead;
        r
    }
}
