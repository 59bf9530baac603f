//! The learning controller: observation → (later: emotion → horizon) → planner → action →
//! learning. It owns the model, the actor-critic, the planner and the replay buffer, and it is
//! what every front (the harness, the FMU) drives.

mod backend;
mod budget;
mod config;
mod delay;
mod snapshot;
mod weights;

pub use backend::{NativeTraining, TrainingBackend};
pub use budget::{DecisionBudget, DecisionCosts};
pub use config::{ControllerConfig, Method, Precision};

use crate::actor_critic::{ActorCritic, TrainStats};
use crate::config::Check;
use crate::control::{ControlError, Dynamics, Ilqr, IlqrTimings, SolveLimits, Terminal};
use crate::dynamics::{Ensemble, EpochStats, ReplayBuffer};
use crate::emotion::errors::state_prediction_error_against;
use crate::emotion::modulation::state_prediction_error;
use crate::emotion::Variant;
use crate::emotion::{EmotionModulator, EmotionReading};
use crate::error::{check_finite, check_len, ConfigError, DataError};
use crate::gac::{CriticTerminal, GuideWorkspace};
use crate::rng::Rng;
use crate::task::TaskConfig;
use serde::Serialize;
use std::time::Instant;
use thiserror::Error;

#[derive(Debug, Error)]
pub enum AgentError {
    #[error(transparent)]
    Config(#[from] ConfigError),
    #[error(transparent)]
    Data(#[from] DataError),
    #[error(transparent)]
    Control(#[from] ControlError),
    #[error("horizon {horizon} exceeds controller.max_horizon {max}")]
    Horizon { horizon: usize, max: usize },
}

/// One decision and what it cost.
#[derive(Debug, Clone, Default, Serialize)]
pub struct Decision {
    pub action: Vec<f64>,
    pub horizon: usize,
    pub iterations: usize,
    /// Wall time of the decision, seconds.
    pub seconds: f64,
    pub timings: IlqrTimings,
    /// Time spent on the critic's terminal value / the H = 0 guide policy, seconds.
    pub guide_seconds: f64,
    /// The emotion that set the horizon (`Method::Emotion` only).
    pub emotion: Option<EmotionReading>,
    /// Planning stopped early to keep the decision budget.
    pub budget_stopped: bool,
    /// Line-search trials of the planner.
    pub trials: usize,
}

/// What learning did at the end of an episode.
#[derive(Debug, Clone, Default, Serialize)]
pub struct EpisodeLearning {
    pub model_epochs: Vec<EpochStats>,
    pub actor_critic: TrainStats,
    /// The episodic reinforcing signal tanh((R − R̄)/scale) (`Method::Emotion` only).
    pub ers: Option<f64>,
    pub seconds: f64,
}

pub struct Agent {
    task: TaskConfig,
    config: ControllerConfig,
    method: Method,
    lower: Vec<f64>,
    upper: Vec<f64>,
    pub ensemble: Ensemble,
    pub actor_critic: ActorCritic,
    ilqr: Ilqr,
    guide: GuideWorkspace,
    pub replay: ReplayBuffer,
    pub emotion: Option<EmotionModulator>,
    episode_return: f64,
    pred_mean: Vec<f64>,
    pred_var: Vec<f64>,
    rng: Rng,
    /// The previous decision's plan, shifted to warm-start the next one.
    plan: Vec<f64>,
    /// How many controls at the front of `plan` are a valid warm start (0: none). A longer
    /// horizon than that extends the plan with the actor, never with stale controls.
    plan_len: usize,
    episodes_learned: usize,
    /// Scratch for planning (kept so that decisions do not allocate beyond their result).
    state: Vec<f64>,
    next_state: Vec<f64>,
    last_control: Vec<f64>,
    u_hat: Vec<f64>,
    budget: DecisionBudget,
    decision_costs: DecisionCosts,
    /// The warm start and the actor's own plan, compared by the anytime planner.
    candidates: Vec<f64>,
    /// The controls the last planned decision found (before the shift for the next one).
    solved_plan: Vec<f64>,
    /// The state predicted through a pending action (`act_after`).
    ahead: Vec<f64>,
}

impl Agent {
    /// An untrained agent for `task` with `method`, every random draw from `seed`.
    pub fn new(task: &TaskConfig, method: Method, seed: u64) -> Result<Self, AgentError> {
        // The file's configuration is checked as written; the chosen method separately, so
        // that an error names what the caller passed.
        let mut config = task.controller.clone();
        let check = Check::new(&task.source).section("controller");
        config.validate(&check, task.action_dim())?;
        config.method = method;
        if method.horizon() > config.max_horizon {
            return Err(AgentError::Horizon {
                horizon: method.horizon(),
                max: config.max_horizon,
            });
        }
        for (i, &r) in task.reward.r_diag.iter().enumerate() {
            if r <= 0.0 {
                return Err(Check::new(&task.source)
                    .section("reward")
                    .fail(
                        &format!("r_diag[{i}]"),
                        "the planner needs a positive-definite R",
                    )
                    .into());
            }
        }
        let (n, m) = (task.state_dim(), task.action_dim());
        let (lower, upper) = task.action_bounds();
        let mut rng = Rng::seed_from_u64(seed);
        let ensemble = Ensemble::new(task.dynamics.clone(), n, m, &mut rng);
        let mut actor_critic =
            ActorCritic::new(config.actor_critic.clone(), n, &lower, &upper, &mut rng);
        actor_critic.set_inference_precision(config.planning_precision);
        let emotion = matches!(method, Method::Emotion)
            .then(|| EmotionModulator::new(config.emotion.clone(), &mut rng));
        Ok(Agent {
            emotion,
            episode_return: 0.0,
            pred_mean: vec![0.0; n],
            pred_var: vec![0.0; n],
            ilqr: Ilqr::new(config.ilqr.clone(), n, m),
            guide: GuideWorkspace::new(n, m),
            replay: ReplayBuffer::new(n, m, config.replay_capacity),
            plan: vec![0.0; config.max_horizon * m],
            plan_len: 0,
            episodes_learned: 0,
            state: vec![0.0; n],
            next_state: vec![0.0; n],
            last_control: vec![0.0; m],
            u_hat: vec![0.0; m],
            budget: DecisionBudget {
                seconds: config.decision_budget_us.map(|us| us * 1e-6),
                max_iterations: config.max_iterations_per_decision,
            },
            decision_costs: DecisionCosts::default(),
            candidates: vec![0.0; 2 * config.max_horizon * m],
            solved_plan: Vec::with_capacity(config.max_horizon * m),
            ahead: vec![0.0; n],
            task: task.clone(),
            config,
            method,
            lower,
            upper,
            ensemble,
            actor_critic,
            rng,
        })
    }

    pub fn method(&self) -> Method {
        self.method
    }

    /// The exploration noise's standard deviation (an FMU parameter that may change between
    /// steps).
    pub fn set_exploration_std(&mut self, std: f64) {
        self.config.exploration_std = std;
    }

    /// The planner's model arithmetic (for benchmarks and comparisons; learning is unaffected).
    pub fn set_planning_precision(&mut self, precision: Precision) {
        if precision != self.config.planning_precision {
            // Phase costs measured on the other path no longer predict anything.
            self.ilqr.costs = Default::default();
            self.decision_costs = DecisionCosts::default();
        }
        self.config.planning_precision = precision;
        self.actor_critic.set_inference_precision(precision);
    }

    /// The decision budget (an FMU parameter that may change between steps).
    pub fn set_decision_budget(&mut self, budget: DecisionBudget) {
        self.budget = budget;
    }

    pub fn decision_budget(&self) -> DecisionBudget {
        self.budget
    }

    /// The H controls of the last planned decision (H ≥ 1), as the planner returned them.
    pub fn last_plan(&self) -> &[f64] {
        &self.solved_plan
    }

    pub fn planning_precision(&self) -> Precision {
        self.config.planning_precision
    }

    pub fn episodes_learned(&self) -> usize {
        self.episodes_learned
    }

    /// Forget the warm start (call at an episode boundary).
    pub fn start_episode(&mut self) {
        self.plan_len = 0;
        self.episode_return = 0.0;
    }

    fn check_state(&self, x: &[f64]) -> Result<(), DataError> {
        check_len("observation", x, self.task.state_dim())?;
        check_finite("observation", x)
    }

    /// The greedy decision at state x, with the method's horizon — for `Method::Emotion`, the
    /// horizon the emotion sets after one more control period of the amygdala network.
    pub fn decide(&mut self, x: &[f64]) -> Result<Decision, AgentError> {
        self.check_state(x)?;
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
                let mut d = self.decide_with_horizon(x, h)?;
                d.emotion = Some(reading);
                Ok(d)
            }
            None => self.decide_with_horizon(x, self.method.horizon()),
        }
    }

    /// The greedy decision at state x with horizon `h` (what emotion modulation will call).
    pub fn decide_with_horizon(&mut self, x: &[f64], h: usize) -> Result<Decision, AgentError> {
        self.check_state(x)?;
        if h > self.config.max_horizon {
            return Err(AgentError::Horizon {
                horizon: h,
                max: self.config.max_horizon,
            });
        }
        let t = Instant::now();
        let m = self.task.action_dim();
        let mut d = Decision {
            action: vec![0.0; m],
            horizon: h,
            ..Decision::default()
        };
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
                    return Ok(d);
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
        Ok(d)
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

    /// The action to apply while learning: uniform random during the warm-up episodes, then
    /// the decision plus N(0, exploration_std²) noise, clamped into the box.
    pub fn act(&mut self, x: &[f64], explore: bool) -> Result<Decision, AgentError> {
        self.check_state(x)?;
        let m = self.task.action_dim();
        if explore && self.episodes_learned < self.config.warmup_episodes {
            let action = (0..m)
                .map(|j| self.rng.uniform_in(self.lower[j], self.upper[j]))
                .collect();
            return Ok(Decision {
                action,
                ..Decision::default()
            });
        }
        let mut d = self.decide(x)?;
        if explore {
            for j in 0..m {
                let noisy = d.action[j] + self.config.exploration_std * self.rng.normal();
                d.action[j] = noisy.clamp(self.lower[j], self.upper[j]);
            }
        }
        Ok(d)
    }

    /// Store a transition; the reward is the task's reward r(x, u). With emotion modulation,
    /// the transition's SPE (eq 45) and RPE (eq 46) become the network's next inputs.
    pub fn record(
        &mut self,
        x: &[f64],
        u: &[f64],
        next: &[f64],
        episode: u32,
    ) -> Result<f64, DataError> {
        let r = self.task.reward.reward(x, u);
        self.observe(x, u, r, next, episode, true)?;
        Ok(r)
    }

    /// A transition with a reward computed elsewhere (an FMU's reward input). With `store =
    /// false` (learning off) the transition only feeds the emotion's prediction errors and the
    /// episode's return; nothing learned changes.
    pub fn observe(
        &mut self,
        x: &[f64],
        u: &[f64],
        r: f64,
        next: &[f64],
        episode: u32,
        store: bool,
    ) -> Result<(), DataError> {
        self.check_state(x)?;
        self.check_state(next)?;
        check_len("action", u, self.task.action_dim())?;
        check_finite("action", u)?;
        check_finite("reward", &[r])?;
        if store {
            self.replay.push(x, u, r, next, episode)?;
        }
        self.episode_return += r;
        if let Some(em) = self.emotion.as_mut() {
            self.ensemble
                .predict(x, u, &mut self.pred_mean, &mut self.pred_var);
            let spe = match (em.config.variant, self.ensemble.residual_variance()) {
                (Variant::Limbic, Some(res)) => {
                    state_prediction_error_against(&self.pred_mean, &self.pred_var, next, res)
                }
                // Before the first fit (and in the paper's wiring): σ_obs.
                _ => state_prediction_error(
                    &self.pred_mean,
                    &self.pred_var,
                    next,
                    em.config.observation_std,
                ),
            };
            let rpe = self.actor_critic.squared_td_error(x, u, r, next);
            em.observe_errors(spe, rpe);
        }
        Ok(())
    }

    /// The return accumulated since the episode started.
    pub fn episode_return(&self) -> f64 {
        self.episode_return
    }

    /// Learning at the end of an episode: the ensemble (about `model_steps_per_episode`
    /// gradient steps), then critic and actor (`actor_critic.updates_per_episode`).
    pub fn end_episode(&mut self) -> Result<EpisodeLearning, AgentError> {
        self.end_episode_with(&mut NativeTraining)
    }

    /// [`Agent::end_episode`] with the networks trained by `backend`.
    pub fn end_episode_with(
        &mut self,
        backend: &mut dyn TrainingBackend,
    ) -> Result<EpisodeLearning, AgentError> {
        let t = Instant::now();
        let mut out = EpisodeLearning::default();
        self.episodes_learned += 1;
        self.plan_len = 0;
        if let Some(em) = self.emotion.as_mut() {
            out.ers = Some(em.end_episode(self.episode_return, self.task.control_dt));
        }
        self.episode_return = 0.0;
        if self.replay.len() < 2 {
            return Ok(out);
        }
        let cfg = &self.task.dynamics.training;
        let n_train = (self.replay.len() as f64 * (1.0 - cfg.holdout_fraction)).max(1.0);
        let batches_per_epoch = (n_train / cfg.batch_size as f64).ceil().max(1.0);
        let epochs = ((self.config.model_steps_per_episode as f64 / batches_per_epoch).ceil()
            as usize)
            .clamp(1, self.config.model_max_epochs);
        self.ensemble.set_epochs(epochs);
        let summary = backend.train_ensemble(&mut self.ensemble, &self.replay, &mut self.rng)?;
        out.model_epochs = summary.epochs;
        // Build the planner's copy now rather than in the next episode's first decision.
        if self.config.planning_precision == Precision::F32 {
            self.ensemble.planning_model();
        }
        if !matches!(self.method, Method::Ilqr { .. }) {
            out.actor_critic =
                backend.train_actor_critic(&mut self.actor_critic, &self.replay, &mut self.rng);
        }
        out.seconds = t.elapsed().as_secs_f64();
        Ok(out)
    }
}

/// The model the planner rolls out and linearises: the f32 planning copy (rebuilt here if a
/// fit changed the ensemble) or the f64 ensemble itself.
fn planning_dynamics(ensemble: &mut Ensemble, precision: Precision) -> &mut dyn Dynamics {
    match precision {
        Precision::F32 => ensemble.planning_model(),
        Precision::F64 => ensemble,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
