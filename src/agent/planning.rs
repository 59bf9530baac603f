//! Deciding: the emotion's horizon (capped by a decision budget), the nominal plan (the warm
//! start, or Algorithm 1's actor rollout), the anytime start, and the H-step iLQR solve with the
//! critic's terminal value — or, at H = 0, the model-free GAC policy.

use super::{Agent, AgentError, Decision, Method, Precision};
use crate::control::{Dynamics, SolveLimits, Terminal};
use crate::dynamics::Ensemble;
use crate::gac::CriticTerminal;
use std::time::Instant;

impl Agent {
    /// The greedy decision at state x, with the method's horizon — for `Method::Emotion`, the
    /// horizon the emotion sets after one more control period of the amygdala network.
    pub fn decide(&mut self, x: &[f64]) -> Result<Decision, AgentError> {
        let mut d = Decision::default();
        self.decide_into(x, &mut d)?;
        Ok(d)
    }

    /// [`Agent::decide`] into `d`, reusing its action's allocation: a caller that keeps one
    /// `Decision` (the FMU does) allocates nothing per decision.
    pub fn decide_into(&mut self, x: &[f64], d: &mut Decision) -> Result<(), AgentError> {
        self.tick_learning()?;
        self.with_admitted(x, |a, x| a.decide_admitted(x, d))
    }

    /// [`Agent::decide_into`] on an observation already admitted (`inputs`).
    pub(super) fn decide_admitted(
        &mut self,
        x: &[f64],
        d: &mut Decision,
    ) -> Result<(), AgentError> {
        match self.emotion.as_mut() {
            Some(em) => {
                let reading = em.step(self.task.control_dt);
                // A wall-clock budget caps the horizon the emotion asks for by what fits.
                let h = match self.budget.seconds {
                    Some(b) => reading
                        .horizon
                        .min(self.decision_costs.longest_fitting(b, reading.horizon)),
                    None => reading.horizon,
                };
                self.decide_with_horizon_admitted(x, h, d)?;
                d.emotion = Some(reading);
                Ok(())
            }
            None => self.decide_with_horizon_admitted(x, self.method.horizon(), d),
        }
    }

    /// The greedy decision at state x with horizon `h` (what emotion modulation will call).
    pub fn decide_with_horizon(&mut self, x: &[f64], h: usize) -> Result<Decision, AgentError> {
        let mut d = Decision::default();
        self.decide_with_horizon_into(x, h, &mut d)?;
        Ok(d)
    }

    /// [`Agent::decide_with_horizon`] into `d` (its action's allocation reused).
    pub fn decide_with_horizon_into(
        &mut self,
        x: &[f64],
        h: usize,
        d: &mut Decision,
    ) -> Result<(), AgentError> {
        self.tick_learning()?;
        self.with_admitted(x, |a, x| a.decide_with_horizon_admitted(x, h, d))
    }

    /// [`Agent::decide_with_horizon_into`] on an observation already admitted (`inputs`).
    fn decide_with_horizon_admitted(
        &mut self,
        x: &[f64],
        h: usize,
        d: &mut Decision,
    ) -> Result<(), AgentError> {
        if h > self.config.max_horizon {
            return Err(AgentError::Horizon {
                horizon: h,
                max: self.config.max_horizon,
            });
        }
        let t = Instant::now();
        let m = self.task.action_dim();
        d.reset(m, h);
        if h == 0 {
            self.guide.guide_action(
                &mut self.actor_critic,
                x,
                &self.lower,
                &self.upper,
                &mut d.action,
            );
            d.guide_seconds = t.elapsed().as_secs_f64();
            // The plan did not act this step: it no longer starts at the next state.
            self.plan_len = 0;
        } else {
            let anytime = self.budget.is_active();
            self.ilqr.limits = SolveLimits {
                deadline: self
                    .budget
                    .seconds
                    .map(|b| t + std::time::Duration::from_secs_f64(b)),
                max_iterations: self.budget.max_iterations,
            };
            if anytime {
                if !self.anytime_start(x, h, t)? {
                    // Not even the candidates fit the budget: the actor decides alone.
                    self.actor_critic.policy(x, &mut d.action);
                    d.horizon = 0;
                    d.budget_stopped = true;
                    self.plan_len = 0;
                    d.seconds = t.elapsed().as_secs_f64();
                    return Ok(());
                }
            } else {
                self.plan_nominal(x, h);
            }
            let model = planning_dynamics(&mut self.ensemble, self.config.planning_precision);
            let mut critic = CriticTerminal {
                ac: &mut self.actor_critic,
                ws: &mut self.guide,
                lower: &self.lower,
                upper: &self.upper,
                u_hat: &mut self.u_hat,
            };
            let mut terminal = match self.method {
                Method::Ilqr { .. } => Terminal::RunningReward,
                Method::Mb { .. } | Method::Emotion => Terminal::Value(&mut critic),
            };
            let (reward, discount) = (&self.task.reward, self.config.actor_critic.discount);
            let us = &mut self.plan[..h * m];
            let stats = self.ilqr.solve(
                model,
                reward,
                discount,
                &mut terminal,
                x,
                &self.lower,
                &self.upper,
                us,
            )?;
            d.budget_stopped = stats.budget_stopped;
            d.trials = stats.trials;
            self.solved_plan.clear();
            self.solved_plan.extend_from_slice(us);
            d.action.copy_from_slice(&us[..m]);
            d.iterations = stats.iterations;
            d.timings = stats.timings;
            d.guide_seconds = stats.timings.terminal;
            // Shift the plan for the next step; the last control comes from the actor at the
            // plan's terminal state.
            us.copy_within(m.., 0);
            let n = self.task.state_dim();
            self.state.copy_from_slice(&self.ilqr.states(h)[h * n..]);
            self.actor_critic
                .policy(&self.state, &mut self.last_control);
            self.plan[(h - 1) * m..h * m].copy_from_slice(&self.last_control);
            self.plan_len = h;
        }
        d.seconds = t.elapsed().as_secs_f64();
        self.decision_costs.observe(h, d.seconds);
        Ok(())
    }

    /// The anytime planner's start: the warm start (its valid prefix, extended by the actor)
    /// and the actor's own plan rolled out side by side and priced under the model; the better
    /// one goes into `plan` and is adopted as the solve's start, so that whatever the solve
    /// returns is never worse than the actor's plan. (Without a valid warm start the two are
    /// the same plan.) Returns false, having done nothing, when the budget left at `t + now`
    /// would not cover it.
    fn anytime_start(&mut self, x: &[f64], h: usize, t: Instant) -> Result<bool, AgentError> {
        let m = self.task.action_dim();
        let hm = h * m;
        let valid = self.plan_len.min(h);
        let policy_from: &[usize] = if valid > 0 { &[valid, 0] } else { &[0] };
        let batch = policy_from.len();
        let predicted = self.decision_costs.predicted_start(h, batch);
        if let Some(b) = self.budget.seconds {
            if predicted > b - t.elapsed().as_secs_f64() {
                self.decision_costs.skipped_start(batch);
                return Ok(false);
            }
        }
        let t_start = Instant::now();
        self.candidates[..hm].copy_from_slice(&self.plan[..hm]);
        let model = planning_dynamics(&mut self.ensemble, self.config.planning_precision);
        let ac = &mut self.actor_critic;
        self.ilqr.rollout_candidates(
            model,
            x,
            &mut self.candidates[..batch * hm],
            policy_from,
            &mut |s: &[f64], u: &mut [f64]| ac.policy(s, u),
        )?;
        let mut critic = CriticTerminal {
            ac: &mut self.actor_critic,
            ws: &mut self.guide,
            lower: &self.lower,
            upper: &self.upper,
            u_hat: &mut self.u_hat,
        };
        let mut terminal = match self.method {
            Method::Ilqr { .. } => Terminal::RunningReward,
            Method::Mb { .. } | Method::Emotion => Terminal::Value(&mut critic),
        };
        let mut costs = [0.0; 2];
        self.ilqr.cost_candidates(
            &self.task.reward,
            self.config.actor_critic.discount,
            &mut terminal,
            &self.candidates[..batch * hm],
            &mut costs[..batch],
        );
        let best = if batch == 2 && costs[1] < costs[0] {
            1
        } else {
            0
        };
        self.plan[..hm].copy_from_slice(&self.candidates[best * hm..(best + 1) * hm]);
        self.ilqr.adopt(best, x, &self.plan[..hm], costs[best]);
        self.decision_costs
            .observe_start(h, batch, t_start.elapsed().as_secs_f64());
        Ok(true)
    }

    /// The nominal controls: the previous plan shifted, or (Algorithm 1's first loop) the
    /// actor rolled through the learned model — for the whole horizon, or for the part beyond
    /// the previous plan when the emotion lengthened the horizon.
    fn plan_nominal(&mut self, x: &[f64], h: usize) {
        let m = self.task.action_dim();
        let valid = self.plan_len.min(h);
        if valid == h {
            return;
        }
        self.state.copy_from_slice(x);
        let model = planning_dynamics(&mut self.ensemble, self.config.planning_precision);
        for k in 0..h {
            let (lo, hi) = (k * m, (k + 1) * m);
            if k >= valid {
                self.actor_critic
                    .policy(&self.state, &mut self.plan[lo..hi]);
            }
            model.step(&self.state, &self.plan[lo..hi], &mut self.next_state);
            self.state.copy_from_slice(&self.next_state);
        }
    }
}

/// The model the planner rolls out and linearises: the f32 planning copy (rebuilt here if a
/// fit changed the ensemble) or the f64 ensemble itself.
pub(super) fn planning_dynamics(
    ensemble: &mut Ensemble,
    precision: Precision,
) -> &mut dyn Dynamics {
    match precision {
        Precision::F32 => ensemble.planning_model(),
        Precision::F64 => ensemble,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::TaskConfig;

    /// A horizon longer than the warm start keeps the valid prefix and extends it with the
    /// actor rolled through the model from the prefix's end — never with leftover controls.
    #[test]
    fn a_longer_horizon_extends_the_warm_start_with_the_actor() {
        let task = TaskConfig::from_json(
            include_str!("../../models/cartpole.json"),
            "models/cartpole.json",
        )
        .unwrap();
        let mut agent = Agent::new(&task, Method::Emotion, 3).unwrap();
        let x = [0.1, 0.0, 0.3, -0.9, 0.43];
        let m = task.action_dim();
        agent.plan.fill(f64::NAN);
        agent.plan[..2 * m].copy_from_slice(&[0.25, -0.5]);
        agent.plan_len = 2;
        agent.plan_nominal(&x, 5);
        assert_eq!(&agent.plan[..2], &[0.25, -0.5], "the valid prefix stays");
        // The independent computation: roll the prefix, then the actor, through the model.
        let mut s = x.to_vec();
        let mut next = vec![0.0; 5];
        let mut u = vec![0.0; m];
        for k in 0..5 {
            if k < 2 {
                u.copy_from_slice(&agent.plan[k * m..(k + 1) * m]);
            } else {
                agent.actor_critic.policy(&s, &mut u);
                assert_eq!(&agent.plan[k * m..(k + 1) * m], &u[..], "step {k}");
            }
            planning_dynamics(&mut agent.ensemble, agent.config.planning_precision)
                .step(&s, &u, &mut next);
            s.copy_from_slice(&next);
        }
        assert!(
            agent.plan[5 * m..].iter().all(|v| v.is_nan()),
            "beyond H untouched"
        );
        // A shorter horizon uses the prefix as it is.
        agent.plan_len = 5;
        let before = agent.plan[..3].to_vec();
        agent.plan_nominal(&x, 3);
        assert_eq!(agent.plan[..3], before[..]);
    }
}
