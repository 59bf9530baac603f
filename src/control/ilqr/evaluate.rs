//! Plans compared before optimising: the anytime planner starts from the better (under the
//! model) of the warm start and the actor's own plan, so that whatever it returns — even with
//! no time for an iteration — is never worse than what the actor alone would do.

use super::{ControlError, Ilqr, Terminal};
use crate::control::Dynamics;
use crate::reward::QuadraticReward;

/// The start the next solve may reuse: states already rolled out for these controls.
#[derive(Debug, Clone, Default)]
pub(super) struct Adopted {
    x0: Vec<f64>,
    us: Vec<f64>,
    cost: f64,
    valid: bool,
}

impl Ilqr {
    /// Roll `batch` candidate plans of `h` controls each (plan after plan in `plans`) out from
    /// `x0` side by side: one batched model evaluation per step. Candidate b is open-loop for
    /// its first `policy_from[b]` steps and then closed-loop: its control is the policy's at its
    /// own state (written into its slot of `plans`) — so the actor's plan, or a warm start
    /// extended by the actor, costs no separate rollout. [`Ilqr::cost_candidates`] then prices
    /// them.
    pub fn rollout_candidates(
        &mut self,
        model: &mut dyn Dynamics,
        x0: &[f64],
        plans: &mut [f64],
        policy_from: &[usize],
        policy: &mut dyn FnMut(&[f64], &mut [f64]),
    ) -> Result<(), ControlError> {
        let (n, m) = (self.n, self.m);
        let batch = policy_from.len();
        if batch == 0 || !plans.len().is_multiple_of(batch * m) {
            return Err(ControlError::Dimension {
                what: "plans to evaluate",
                expected: batch * m,
                got: plans.len(),
            });
        }
        let h = plans.len() / (batch * m);
        if h == 0 {
            return Err(ControlError::EmptyHorizon);
        }
        let start = std::time::Instant::now();
        self.reserve(h);
        self.batch_xs.resize((h + 1) * batch * n, 0.0);
        self.batch_us.resize(batch * m, 0.0);
        for b in 0..batch {
            self.batch_xs[b * n..(b + 1) * n].copy_from_slice(x0);
        }
        for k in 0..h {
            for b in 0..batch {
                let u = &mut plans[(b * h + k) * m..(b * h + k + 1) * m];
                if k >= policy_from[b] {
                    policy(
                        &self.batch_xs[(k * batch + b) * n..(k * batch + b + 1) * n],
                        u,
                    );
                }
                self.batch_us[b * m..(b + 1) * m].copy_from_slice(u);
            }
            let (done, rest) = self.batch_xs.split_at_mut((k + 1) * batch * n);
            model.step_batch(
                &done[k * batch * n..],
                &self.batch_us,
                batch,
                &mut rest[..batch * n],
            );
        }
        self.batch_plans = batch;
        self.evaluation_timings.forward += start.elapsed().as_secs_f64();
        Ok(())
    }

    /// The cost (eq 12's running cost, discounted, plus the terminal cost) of each candidate of
    /// the last [`Ilqr::rollout_candidates`] (whose controls are `plans`).
    pub fn cost_candidates(
        &mut self,
        reward: &QuadraticReward,
        discount: f64,
        terminal: &mut Terminal,
        plans: &[f64],
        costs: &mut [f64],
    ) {
        let (n, m) = (self.n, self.m);
        let batch = self.batch_plans;
        assert_eq!(costs.len(), batch, "one cost per candidate");
        let h = plans.len() / (batch * m);
        let start = std::time::Instant::now();
        let terminal_before = self.timings.terminal;
        for (b, cost) in costs.iter_mut().enumerate() {
            let mut scale = 1.0;
            *cost = 0.0;
            for k in 0..h {
                let x = &self.batch_xs[(k * batch + b) * n..(k * batch + b + 1) * n];
                let u = &plans[(b * h + k) * m..(b * h + k + 1) * m];
                *cost += scale * Self::stage_cost(reward, x, u);
                scale *= discount;
            }
            let x_h = &self.batch_xs[(h * batch + b) * n..(h * batch + b + 1) * n];
            *cost += Self::timed_terminal_cost(
                reward,
                scale,
                terminal,
                x_h,
                &mut self.term_grad,
                &mut self.term_hess,
                &mut self.timings,
            );
        }
        let terminal = self.timings.terminal - terminal_before;
        let e = &mut self.evaluation_timings;
        e.forward += start.elapsed().as_secs_f64() - terminal;
        e.terminal += terminal;
        e.terminal_forward += terminal;
    }

    /// Make candidate `b` of the last [`Ilqr::rollout_candidates`] (whose controls are `us`) the start
    /// of the next solve from `x0`: its rollout and cost are reused instead of recomputed. A
    /// solve from another state or with other controls ignores it.
    pub fn adopt(&mut self, b: usize, x0: &[f64], us: &[f64], cost: f64) {
        let n = self.n;
        let batch = self.batch_plans;
        assert!(b < batch, "adopting a plan that was not evaluated");
        let h = us.len() / self.m;
        for k in 0..=h {
            let src = &self.batch_xs[(k * batch + b) * n..(k * batch + b + 1) * n];
            self.xs[k * n..(k + 1) * n].copy_from_slice(src);
        }
        let a = &mut self.adopted;
        a.valid = true;
        a.x0.clear();
        a.x0.extend_from_slice(x0);
        a.us.clear();
        a.us.extend_from_slice(us);
        a.cost = cost;
    }

    /// The adopted start's cost, if it is for exactly this state and these controls.
    pub(super) fn take_adopted(&mut self, x0: &[f64], us: &[f64]) -> Option<f64> {
        let a = &mut self.adopted;
        let same = |p: &[f64], q: &[f64]| {
            p.len() == q.len() && p.iter().zip(q).all(|(a, b)| a.to_bits() == b.to_bits())
        };
        let valid = std::mem::replace(&mut a.valid, false);
        (valid && same(&a.x0, x0) && same(&a.us, us)).then_some(a.cost)
    }
}
