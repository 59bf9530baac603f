//! Deciding: the emotion's horizon (capped by a decision budget), then the [`Planner`] with
//! the agent's networks — the H-step iLQR solve with the critic's terminal value, or at H = 0
//! the model-free GAC policy.

use super::planner::{Models, Planner};
use super::{Agent, AgentError, Decision, Method};
use crate::emotion::{EmotionReading, Probe};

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

    /// [`Agent::decide_into`] on an observation already checked (`inside` its ranges or not).
    pub(super) fn decide_checked(
        &mut self,
        x: &[f64],
        inside: bool,
        d: &mut Decision,
    ) -> Result<(), AgentError> {
        self.tick_learning()?;
        self.with_admission(x, inside, |a, x| a.decide_admitted(x, d))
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
                // A probe of the value of deliberation plans at H_max from the habit's own
                // rollout (no warm start), and acts on that plan.
                let probe = em.deliberation_probe_due();
                let wanted = if probe || (em.config.all_or_none && reading.horizon > 0) {
                    em.config.h_max
                } else {
                    reading.horizon
                };
                // A wall-clock budget caps the horizon the emotion asks for by what fits.
                let h = match self.planner.budget.seconds {
                    Some(b) => wanted.min(self.planner.decision_costs.longest_fitting(b, wanted)),
                    None => wanted,
                };
                // A warm probe prices the habit's rollout on its own and solves on from the
                // plan it has (`deliberation_warm`, `habit_price`); else the probe's solve
                // starts from the habit's rollout, whose cost is then the solve's start.
                let warm = probe && h > 0 && em.config.deliberation_warm;
                let habit_cost =
                    if warm && self.planner.has_warm_start() && h <= self.config.max_horizon {
                        self.planner.end_hold();
                        let (planner, mut models) = self.planner_and_models();
                        Some(planner.price_habit(&mut models, x, h)?)
                    } else {
                        if probe {
                            self.planner.forget_plan();
                        }
                        None
                    };
                self.decide_with_horizon_admitted(x, h, d)?;
                if let (true, Some(em)) = (probe && h > 0, self.emotion.as_mut()) {
                    let bounds = (&self.lower[..], &self.upper[..]);
                    em.observe_deliberation(match habit_cost {
                        Some(habit_cost) => Probe {
                            habit_cost,
                            plan_cost: d.cost,
                            action_shift: self.planner.shift_from_habit(&d.action, bounds),
                        },
                        None => Probe {
                            habit_cost: d.start_cost,
                            plan_cost: d.cost,
                            action_shift: d.action_shift,
                        },
                    });
                }
                let deliberation = self.emotion.as_ref().map_or(0.0, |em| em.deliberation);
                d.emotion = Some(EmotionReading {
                    deliberation,
                    ..reading
                });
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
        let (planner, mut models) = self.planner_and_models();
        planner.decide(&mut models, x, h, d)
    }

    /// The planner and what it plans with (disjoint borrows of the agent).
    pub(super) fn planner_and_models(&mut self) -> (&mut Planner, Models<'_>) {
        let models = Models {
            ensemble: &mut self.ensemble,
            actor_critic: &mut self.actor_critic,
            reward: &self.task.reward,
            discount: self.config.actor_critic.discount,
            precision: self.config.planning_precision,
            critic_terminal: match self.method {
                Method::Ilqr { .. } => false,
                Method::Emotion => !self.config.emotion.running_reward_terminal,
                _ => true,
            },
            lower: &self.lower,
            upper: &self.upper,
        };
        (&mut self.planner, models)
    }
}
