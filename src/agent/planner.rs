//! The H-step planner (Algorithm 1) and what it keeps from one decision to the next: iLQR's
//! workspace, the guide's (eqs 14–19), the warm start, the decision budget and the costs it has
//! measured. It owns no network: the agent lends it the model and the actor-critic for each
//! decision ([`Models`]), so that learning replaces them without the planner knowing.

use super::budget::{DecisionBudget, DecisionCosts};
use super::held_plan::HeldPlan;
use super::outcomes::{AgentError, Decision};
use crate::actor_critic::ActorCritic;
use crate::control::{Dynamics, Ilqr, IlqrConfig, SolveLimits, Terminal};
use crate::controller::Precision;
use crate::dynamics::Ensemble;
use crate::gac::{CriticTerminal, GuideWorkspace};
use crate::reward::QuadraticReward;
use std::time::Instant;

/// What one decision plans with, lent by the agent.
pub(super) struct Models<'a> {
    pub ensemble: &'a mut Ensemble,
    pub actor_critic: &'a mut ActorCritic,
    /// The running reward of eq (12) and its discount.
    pub reward: &'a QuadraticReward,
    pub discount: f64,
    /// The model's arithmetic while planning.
    pub precision: Precision,
    /// The critic's value at the horizon (MB, emotion: eqs 17–19), or only the running reward
    /// (the iLQR baseline).
    pub critic_terminal: bool,
    /// The action box.
    pub lower: &'a [f64],
    pub upper: &'a [f64],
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

/// How far the solve moved the first control from where it started, as the largest share of
/// the action box's width over the components, in [0, 1].
pub(super) fn action_shift(
    start: &[f64],
    planned: &[f64],
    (lower, upper): (&[f64], &[f64]),
) -> f64 {
    let mut shift: f64 = 0.0;
    for i in 0..start.len() {
        let width = (upper[i] - lower[i]).max(1e-12);
        shift = shift.max(((planned[i] - start[i]).abs() / width).min(1.0));
    }
    shift
}

/// The value at the horizon's end, and the guide's workspace it is computed in.
pub(super) struct HorizonValue {
    pub guide: GuideWorkspace,
    /// Receives û_H, the guide's action at x_H.
    u_hat: Vec<f64>,
}

impl HorizonValue {
    /// Run `f` with the terminal of one solve: the critic's value at x_H under the guide
    /// policy (eqs 17–19) or, for the iLQR baseline, the running reward alone.
    pub(super) fn with<R>(
        &mut self,
        critic_terminal: bool,
        ac: &mut ActorCritic,
        (lower, upper): (&[f64], &[f64]),
        f: impl FnOnce(&mut Terminal<'_>) -> R,
    ) -> R {
        let mut critic = CriticTerminal {
            ac,
            ws: &mut self.guide,
            lower,
            upper,
            u_hat: &mut self.u_hat,
        };
        let mut terminal = if critic_terminal {
            Terminal::Value(&mut critic)
        } else {
            Terminal::RunningReward
        };
        f(&mut terminal)
    }
}

pub(super) struct Planner {
    pub ilqr: Ilqr,
    pub horizon_value: HorizonValue,
    /// The previous decision's plan, shifted to warm-start the next one.
    pub plan: Vec<f64>,
    /// How many controls at the front of `plan` are a valid warm start (0: none). A longer
    /// horizon than that extends the plan with the actor, never with stale controls.
    pub plan_len: usize,
    pub budget: DecisionBudget,
    pub decision_costs: DecisionCosts,
    /// The controls the last planned decision found (before the shift for the next one).
    pub solved_plan: Vec<f64>,
    /// The warm start and the actor's own plan, compared by the anytime planner (and the
    /// habit's rollout a warm probe prices, [`super::habit_price`]).
    pub(super) candidates: Vec<f64>,
    /// The habit's first control of the last [`Planner::price_habit`].
    pub(super) habit_action: Vec<f64>,
    /// Scratch, so that decisions do not allocate beyond their result.
    state: Vec<f64>,
    next_state: Vec<f64>,
    last_control: Vec<f64>,
    /// The first control the solve started from (to measure how far planning moved it).
    start_action: Vec<f64>,
    /// `controller.replan_every`, and the last solve's steps held for the decisions until then.
    pub replan_every: usize,
    pub held: HeldPlan,
    /// `controller.hold_tolerance`: how far (in typical one-step changes) the state may leave a
    /// held plan before the decision solves instead.
    pub hold_tolerance: Option<f64>,
}

impl Planner {
    /// A planner for n states and m actions, horizons up to `max_horizon`.
    pub fn new(
        config: IlqrConfig,
        (n, m): (usize, usize),
        (max_horizon, replan_every): (usize, usize),
        budget: DecisionBudget,
    ) -> Self {
        Planner {
            ilqr: Ilqr::new(config, n, m),
            horizon_value: HorizonValue {
                guide: GuideWorkspace::new(n, m),
                u_hat: vec![0.0; m],
            },
            plan: vec![0.0; max_horizon * m],
            plan_len: 0,
            budget,
            decision_costs: DecisionCosts::default(),
            solved_plan: Vec::with_capacity(max_horizon * m),
            candidates: vec![0.0; 2 * max_horizon * m],
            state: vec![0.0; n],
            next_state: vec![0.0; n],
            last_control: vec![0.0; m],
            start_action: vec![0.0; m],
            habit_action: vec![0.0; m],
            replan_every: replan_every.max(1),
            held: HeldPlan::new(n, m, replan_every.max(1) - 1),
            hold_tolerance: None,
        }
    }

    /// The planner with `controller.hold_tolerance`.
    pub fn holding_within(mut self, tolerance: Option<f64>) -> Self {
        self.hold_tolerance = tolerance;
        self
    }

    /// Whether the held plan still says what to do at x: always without a tolerance, else while
    /// x is within it of the step's nominal state, measured in the model's typical one-step
    /// changes (the Δx normalisation's std per component).
    fn held_on_track(&self, models: &Models<'_>, x: &[f64]) -> bool {
        match self.hold_tolerance {
            None => true,
            Some(tolerance) => {
                let (_, delta) = models.ensemble.normalizers();
                self.held.deviation(x, &delta.std) <= tolerance
            }
        }
    }

    /// Forget the warm start: the next decision does not start where the last plan left off
    /// (an episode's start, new networks).
    pub fn forget_plan(&mut self) {
        self.plan_len = 0;
        self.held.clear();
    }

    /// A decision by the held plan's feedback law (`controller.replan_every`): no solve; the
    /// warm start moves one step on, as after a solve.
    fn decide_held(&mut self, models: &mut Models<'_>, x: &[f64], h: usize, d: &mut Decision) {
        let m = models.lower.len();
        self.held
            .act(x, (models.lower, models.upper), &mut d.action);
        d.held = true;
        let valid = self.plan_len.min(h);
        if valid > 0 {
            self.plan.copy_within(m..valid * m, 0);
        }
        self.plan_len = valid.saturating_sub(1);
    }

    /// The decision at x with horizon h ≥ 0 (h ≤ the planner's maximum): at h = 0 the guide
    /// policy of the model-free GAC, else iLQR from the warm start (or the actor's rollout)
    /// with the critic's terminal value, within the decision budget.
    pub fn decide(
        &mut self,
        models: &mut Models<'_>,
        x: &[f64],
        h: usize,
        d: &mut Decision,
    ) -> Result<(), AgentError> {
        let t = Instant::now();
        let m = models.lower.len();
        d.reset(m, h);
        if h == 0 {
            self.horizon_value.guide.guide_action(
                models.actor_critic,
                x,
                models.lower,
                models.upper,
                &mut d.action,
            );
            d.guide_seconds = t.elapsed().as_secs_f64();
            // The plan did not act this step: it no longer starts at the next state.
            self.forget_plan();
        } else if self.held.is_active() && self.held_on_track(models, x) {
            self.decide_held(models, x, h, d);
        } else {
            // A plan the state has left is not held further: solve from here, warm-started by
            // the plan's shifted controls.
            self.held.clear();
            let anytime = self.budget.is_active();
            self.ilqr.limits = SolveLimits {
                deadline: self
                    .budget
                    .seconds
                    .map(|b| t + std::time::Duration::from_secs_f64(b)),
                max_iterations: self.budget.max_iterations,
            };
            if anytime {
                if !self.anytime_start(models, x, h, t)? {
                    // Not even the candidates fit the budget: the actor decides alone.
                    models.actor_critic.policy(x, &mut d.action);
                    d.horizon = 0;
                    d.budget_stopped = true;
                    self.plan_len = 0;
                    d.seconds = t.elapsed().as_secs_f64();
                    return Ok(());
                }
            } else {
                self.plan_nominal(models, x, h);
            }
            let model = planning_dynamics(models.ensemble, models.precision);
            let (reward, discount) = (models.reward, models.discount);
            let bounds = (models.lower, models.upper);
            self.start_action.copy_from_slice(&self.plan[..m]);
            let (ilqr, us) = (&mut self.ilqr, &mut self.plan[..h * m]);
            let stats = self.horizon_value.with(
                models.critic_terminal,
                models.actor_critic,
                bounds,
                |terminal| ilqr.solve(model, reward, discount, terminal, x, bounds.0, bounds.1, us),
            )?;
            d.budget_stopped = stats.budget_stopped;
            d.trials = stats.trials;
            d.start_cost = stats.initial_cost;
            d.cost = stats.cost;
            d.action_shift = action_shift(&self.start_action, &us[..m], bounds);
            self.solved_plan.clear();
            self.solved_plan.extend_from_slice(us);
            d.action.copy_from_slice(&us[..m]);
            d.iterations = stats.iterations;
            d.timings = stats.timings;
            // A solve that ran a backward pass has gains for its nominal: hold its next steps.
            if self.replan_every > 1 && h >= 2 && stats.iterations > 0 {
                let steps = (self.replan_every - 1).min(h - 1);
                let (xs, gains) = (self.ilqr.states(h), self.ilqr.gains(h));
                self.held.hold(xs, &self.solved_plan, gains, steps);
            }
            d.guide_seconds = stats.timings.terminal;
            // Shift the plan for the next step; the last control comes from the actor at the
            // plan's terminal state.
            us.copy_within(m.., 0);
            let n = self.state.len();
            self.state.copy_from_slice(&self.ilqr.states(h)[h * n..]);
            models
                .actor_critic
                .policy(&self.state, &mut self.last_control);
            self.plan[(h - 1) * m..h * m].copy_from_slice(&self.last_control);
            self.plan_len = h;
        }
        d.seconds = t.elapsed().as_secs_f64();
        // A held decision costs nothing like a solve at its horizon: it must not teach the
        // budget's cost model that H-step solves are cheap.
        if !d.held {
            self.decision_costs.observe(h, d.seconds);
        }
        Ok(())
    }

    /// The anytime planner's start: the warm start (its valid prefix, extended by the actor)
    /// and the actor's own plan rolled out side by side and priced under the model; the better
    /// one goes into `plan` and is adopted as the solve's start, so that whatever the solve
    /// returns is never worse than the actor's plan. (Without a valid warm start the two are
    /// the same plan.) Returns false, having done nothing, when the budget left at `t + now`
    /// would not cover it.
    fn anytime_start(
        &mut self,
        models: &mut Models<'_>,
        x: &[f64],
        h: usize,
        t: Instant,
    ) -> Result<bool, AgentError> {
        let m = models.lower.len();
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
        let model = planning_dynamics(models.ensemble, models.precision);
        let ac = &mut *models.actor_critic;
        self.ilqr.rollout_candidates(
            model,
            x,
            &mut self.candidates[..batch * hm],
            policy_from,
            &mut |s: &[f64], u: &mut [f64]| ac.policy(s, u),
        )?;
        let mut costs = [0.0; 2];
        let (reward, discount) = (models.reward, models.discount);
        let (ilqr, candidates) = (&mut self.ilqr, &self.candidates[..batch * hm]);
        self.horizon_value.with(
            models.critic_terminal,
            models.actor_critic,
            (models.lower, models.upper),
            |terminal| {
                ilqr.cost_candidates(reward, discount, terminal, candidates, &mut costs[..batch])
            },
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
    fn plan_nominal(&mut self, models: &mut Models<'_>, x: &[f64], h: usize) {
        let m = models.lower.len();
        let valid = self.plan_len.min(h);
        if valid == h {
            return;
        }
        self.state.copy_from_slice(x);
        let model = planning_dynamics(models.ensemble, models.precision);
        for k in 0..h {
            let (lo, hi) = (k * m, (k + 1) * m);
            if k >= valid {
                models
                    .actor_critic
                    .policy(&self.state, &mut self.plan[lo..hi]);
            }
            model.step(&self.state, &self.plan[lo..hi], &mut self.next_state);
            self.state.copy_from_slice(&self.next_state);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::{Agent, Method};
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
        let (planner, mut models) = agent.planner_and_models();
        planner.plan.fill(f64::NAN);
        planner.plan[..2 * m].copy_from_slice(&[0.25, -0.5]);
        planner.plan_len = 2;
        planner.plan_nominal(&mut models, &x, 5);
        assert_eq!(&planner.plan[..2], &[0.25, -0.5], "the valid prefix stays");
        // The independent computation: roll the prefix, then the actor, through the model.
        let mut s = x.to_vec();
        let mut next = vec![0.0; 5];
        let mut u = vec![0.0; m];
        for k in 0..5 {
            if k < 2 {
                u.copy_from_slice(&planner.plan[k * m..(k + 1) * m]);
            } else {
                models.actor_critic.policy(&s, &mut u);
                assert_eq!(&planner.plan[k * m..(k + 1) * m], &u[..], "step {k}");
            }
            planning_dynamics(models.ensemble, models.precision).step(&s, &u, &mut next);
            s.copy_from_slice(&next);
        }
        assert!(
            planner.plan[5 * m..].iter().all(|v| v.is_nan()),
            "beyond H untouched"
        );
        // A shorter horizon uses the prefix as it is.
        planner.plan_len = 5;
        let before = planner.plan[..3].to_vec();
        planner.plan_nominal(&mut models, &x, 3);
        assert_eq!(planner.plan[..3], before[..]);
    }

    /// With `replan_every` = 3, a solve at H = 4 holds its next two steps: at the state the
    /// plan predicted, the held law returns the plan's own control (the feedback term
    /// vanishes); the third decision solves again.
    #[test]
    fn a_held_plan_acts_its_nominal_control_at_its_nominal_state_then_replans() {
        let mut task = TaskConfig::from_json(
            include_str!("../../models/cartpole.json"),
            "models/cartpole.json",
        )
        .unwrap();
        task.controller.replan_every = 3;
        let mut agent = Agent::new(&task, Method::Mb { horizon: 4 }, 3).unwrap();
        let (n, m) = (task.state_dim(), task.action_dim());
        let x0 = [0.1, 0.0, 0.3, -0.9, 0.43];
        let (planner, mut models) = agent.planner_and_models();
        let mut d = Decision::default();
        planner.decide(&mut models, &x0, 4, &mut d).unwrap();
        assert!(!d.held && d.iterations > 0);
        let plan = planner.solved_plan.clone();
        let xs = planner.ilqr.states(4).to_vec();
        for j in 1..3 {
            planner
                .decide(&mut models, &xs[j * n..(j + 1) * n], 4, &mut d)
                .unwrap();
            assert!(d.held, "step {j} is held");
            assert_eq!(d.iterations, 0);
            for a in 0..m {
                let want = plan[j * m + a].clamp(models.lower[a], models.upper[a]);
                assert!((d.action[a] - want).abs() < 1e-12, "step {j}");
            }
        }
        planner
            .decide(&mut models, &xs[3 * n..4 * n], 4, &mut d)
            .unwrap();
        assert!(!d.held, "the hold is used up: a new solve");
        // A habitual step or a forgotten plan ends a hold.
        planner.forget_plan();
        assert!(!planner.held.is_active());
    }

    /// With `hold_tolerance`, a state that has left the plan ends the hold: the decision
    /// solves; a state on the plan is still held. Without it, the same state is held.
    #[test]
    fn a_state_that_has_left_the_plan_ends_the_hold_when_a_tolerance_is_set() {
        let mut task = TaskConfig::from_json(
            include_str!("../../models/cartpole.json"),
            "models/cartpole.json",
        )
        .unwrap();
        task.controller.replan_every = 3;
        let x0 = [0.1, 0.0, 0.3, -0.9, 0.43];
        let n = task.state_dim();
        let run = |tolerance: Option<f64>, off: f64| {
            let mut task = task.clone();
            task.controller.hold_tolerance = tolerance;
            let mut agent = Agent::new(&task, Method::Mb { horizon: 4 }, 3).unwrap();
            let (planner, mut models) = agent.planner_and_models();
            let mut d = Decision::default();
            planner.decide(&mut models, &x0, 4, &mut d).unwrap();
            let mut x1 = planner.ilqr.states(4)[n..2 * n].to_vec();
            // The untrained model's Δx scale is 1 in every component.
            x1[4] += off;
            planner.decide(&mut models, &x1, 4, &mut d).unwrap();
            (d.held, d.iterations)
        };
        assert_eq!(
            run(None, 5.0),
            (true, 0),
            "no tolerance: held whatever the state"
        );
        assert!(run(Some(2.0), 1.5).0, "within the tolerance: held");
        let (held, iterations) = run(Some(2.0), 2.5);
        assert!(!held && iterations > 0, "off the plan: a new solve");
    }

    /// The emotion's own setting holds only the emotion-modulated controller's plans.
    #[test]
    fn the_emotions_replan_setting_leaves_the_baselines_solving_every_decision() {
        let mut task = TaskConfig::from_json(
            include_str!("../../models/cartpole.json"),
            "models/cartpole.json",
        )
        .unwrap();
        task.controller.emotion.replan_every = Some(3);
        let emotion = Agent::new(&task, Method::Emotion, 0).unwrap();
        let mb = Agent::new(&task, Method::Mb { horizon: 6 }, 0).unwrap();
        assert_eq!(emotion.planner.replan_every, 3);
        assert_eq!(mb.planner.replan_every, 1);
        task.controller.replan_every = 2;
        let mb = Agent::new(&task, Method::Mb { horizon: 6 }, 0).unwrap();
        assert_eq!(mb.planner.replan_every, 2);
    }
}
