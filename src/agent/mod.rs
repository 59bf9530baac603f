//! The learning controller: observation → (later: emotion → horizon) → planner → action →
//! learning. It owns the model, the actor-critic, the planner and the replay buffer, and it is
//! what every front (the harness, the FMU) drives.

mod backend;
mod background;
mod budget;
mod control_loop;
mod delay;
mod habit_price;
mod held_plan;
mod inputs;
mod learning;
mod outcomes;
pub mod outliers;
mod planner;
mod planning;
mod snapshot;
mod weights;

pub use crate::controller::{ControllerConfig, InputPolicy, Method, Precision};
pub use backend::{NativeTraining, TrainingBackend};
pub use background::LearningMode;
use background::Pending;
pub use budget::{DecisionBudget, DecisionCosts};
pub use control_loop::{Completed, ControlLoop, DecisionMode, LoopError};
pub use outcomes::{AgentError, Decision, EpisodeLearning};
use planner::{planning_dynamics, Planner};

use crate::actor_critic::ActorCritic;
use crate::config::Check;
use crate::dynamics::{Ensemble, ReplayBuffer};
use crate::emotion::errors::state_prediction_error_against;
use crate::emotion::modulation::state_prediction_error;
use crate::emotion::EmotionModulator;
use crate::emotion::Variant;
use crate::error::{check_finite, check_len, DataError};
use crate::rng::Rng;
use crate::task::TaskConfig;
use outliers::{prediction_z, OutlierGate};

pub struct Agent {
    task: TaskConfig,
    config: ControllerConfig,
    method: Method,
    lower: Vec<f64>,
    upper: Vec<f64>,
    /// The observations' declared ranges.
    obs_lower: Vec<f64>,
    obs_upper: Vec<f64>,
    /// Keeps single outliers out of the replay buffer.
    pub gate: OutlierGate,
    pub ensemble: Ensemble,
    pub actor_critic: ActorCritic,
    /// Algorithm 1's planner and what it keeps between decisions (warm start, budget).
    planner: Planner,
    pub replay: ReplayBuffer,
    pub emotion: Option<EmotionModulator>,
    episode_return: f64,
    pred_mean: Vec<f64>,
    pred_var: Vec<f64>,
    rng: Rng,
    episodes_learned: usize,
    /// The state predicted through a pending action (`act_after`).
    ahead: Vec<f64>,
    /// An observation clamped into its declared ranges (`inputs`), and a transition's two.
    admitted: Vec<f64>,
    admitted_next: Vec<f64>,
    /// A background learning not yet taken over (`background`).
    pending: Option<Pending>,
    /// Transitions stored since the last learning started (`learn_every_steps`).
    steps_since_learning: usize,
    /// Transitions completed in this episode (`learning_lead_steps`).
    episode_transitions: usize,
    /// The pending background learning started before the episode's end, to take over at it.
    lead_learning: bool,
    /// What the last learning to take over did.
    last_learning: Option<EpisodeLearning>,
    /// The networks and data snapshot a takeover replaced, kept as the next background
    /// learning's copies (copying into them costs the caller no fresh allocation).
    spare: Option<Box<(Ensemble, ActorCritic, ReplayBuffer)>>,
}

/// The amygdala's initial weights come from a stream of their own, so that the agent's main
/// stream (its networks' initial weights, the warm-up, exploration) is the same for a seed
/// whatever the method: methods compared seed by seed start from the same networks and the same
/// first episode.
fn amygdala_stream(seed: u64) -> Rng {
    Rng::named_stream(seed, "amygdala")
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
        let (obs_lower, obs_upper) = task.observation_bounds();
        let mut rng = Rng::seed_from_u64(seed);
        let ensemble = Ensemble::new(task.dynamics.clone(), n, m, &mut rng);
        let mut actor_critic =
            ActorCritic::new(config.actor_critic.clone(), n, &lower, &upper, &mut rng);
        actor_critic.set_inference_precision(config.planning_precision);
        let emotion = matches!(method, Method::Emotion)
            .then(|| EmotionModulator::new(config.emotion.clone(), &mut amygdala_stream(seed)));
        // Background learning copies into these, so that not even the first episode's end
        // allocates the copies in the caller's thread.
        let spare = (config.learning == LearningMode::Background).then(|| {
            Box::new((
                ensemble.training_copy(),
                actor_critic.training_copy(),
                ReplayBuffer::new(n, m, config.replay_capacity),
            ))
        });
        Ok(Agent {
            emotion,
            episode_return: 0.0,
            pred_mean: vec![0.0; n],
            pred_var: vec![0.0; n],
            planner: Planner::new(
                config.ilqr.clone(),
                (n, m),
                (config.max_horizon, config.replan_every_of(method)),
                DecisionBudget {
                    seconds: config.decision_budget_us.map(|us| us * 1e-6),
                    max_iterations: config.max_iterations_per_decision,
                },
            )
            .holding_within(config.hold_tolerance),
            replay: ReplayBuffer::new(n, m, config.replay_capacity),
            episodes_learned: 0,
            ahead: vec![0.0; n],
            admitted: vec![0.0; n],
            admitted_next: vec![0.0; n],
            pending: None,
            steps_since_learning: 0,
            episode_transitions: 0,
            lead_learning: false,
            last_learning: None,
            spare,
            task: task.clone(),
            config,
            method,
            lower,
            upper,
            gate: OutlierGate::new(&obs_lower, &obs_upper),
            obs_lower,
            obs_upper,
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
            self.planner.ilqr.costs = Default::default();
            self.planner.decision_costs = DecisionCosts::default();
        }
        self.config.planning_precision = precision;
        self.actor_critic.set_inference_precision(precision);
    }

    /// The decision budget (an FMU parameter that may change between steps).
    pub fn set_decision_budget(&mut self, budget: DecisionBudget) {
        self.planner.budget = budget;
    }

    pub fn decision_budget(&self) -> DecisionBudget {
        self.planner.budget
    }

    /// The H controls of the last planned decision (H ≥ 1), as the planner returned them.
    pub fn last_plan(&self) -> &[f64] {
        &self.planner.solved_plan
    }

    pub fn planning_precision(&self) -> Precision {
        self.config.planning_precision
    }

    pub fn episodes_learned(&self) -> usize {
        self.episodes_learned
    }

    /// Forget the warm start (call at an episode boundary).
    pub fn start_episode(&mut self) {
        self.planner.forget_plan();
        self.episode_return = 0.0;
        self.episode_transitions = 0;
        self.gate.start_episode();
    }

    /// The action to apply while learning: uniform random during the warm-up episodes, then
    /// the decision plus N(0, exploration_std²) noise, clamped into the box.
    pub fn act(&mut self, x: &[f64], explore: bool) -> Result<Decision, AgentError> {
        let mut d = Decision::default();
        self.act_into(x, explore, &mut d)?;
        Ok(d)
    }

    /// [`Agent::act`] into `d`, reusing its action's allocation.
    pub fn act_into(
        &mut self,
        x: &[f64],
        explore: bool,
        d: &mut Decision,
    ) -> Result<(), AgentError> {
        self.tick_learning()?;
        self.with_admitted(x, |a, x| a.act_admitted(x, explore, d))
    }

    /// [`Agent::act_into`] on an observation already checked (`inside` its ranges or not).
    pub(super) fn act_checked(
        &mut self,
        x: &[f64],
        inside: bool,
        explore: bool,
        d: &mut Decision,
    ) -> Result<(), AgentError> {
        self.tick_learning()?;
        self.with_admission(x, inside, |a, x| a.act_admitted(x, explore, d))
    }

    /// [`Agent::act_into`] on an observation already admitted (`inputs`).
    fn act_admitted(
        &mut self,
        x: &[f64],
        explore: bool,
        d: &mut Decision,
    ) -> Result<(), AgentError> {
        let m = self.task.action_dim();
        if explore && self.episodes_learned < self.config.warmup_episodes {
            d.reset(m, 0);
            for j in 0..m {
                d.action[j] = self.rng.uniform_in(self.lower[j], self.upper[j]);
            }
            return Ok(());
        }
        self.decide_admitted(x, d)?;
        if explore {
            for j in 0..m {
                let noisy = d.action[j] + self.config.exploration_std * self.rng.normal();
                d.action[j] = noisy.clamp(self.lower[j], self.upper[j]);
            }
        }
        Ok(())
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
    /// episode's return; nothing learned changes. A transition with an observation outside its
    /// declared range is never stored (`inputs`).
    pub fn observe(
        &mut self,
        x: &[f64],
        u: &[f64],
        r: f64,
        next: &[f64],
        episode: u32,
        store: bool,
    ) -> Result<(), DataError> {
        let admitted = (self.admit(x)?, self.admit(next)?);
        self.observe_with_admission(x, u, r, next, admitted, episode, store)
    }

    /// [`Agent::observe`] of observations [`Agent::admit`] has already checked: `admitted`
    /// says whether x and next lie inside their ranges.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn observe_with_admission(
        &mut self,
        x: &[f64],
        u: &[f64],
        r: f64,
        next: &[f64],
        admitted: (bool, bool),
        episode: u32,
        store: bool,
    ) -> Result<(), DataError> {
        check_len("action", u, self.task.action_dim())?;
        check_finite("action", u)?;
        check_finite("reward", &[r])?;
        self.episode_transitions += 1;
        if admitted.0 && admitted.1 {
            return self.observe_admitted(x, u, r, next, episode, store);
        }
        if store {
            self.gate.count_out_of_range();
        }
        let (mut cx, mut cn) = (
            std::mem::take(&mut self.admitted),
            std::mem::take(&mut self.admitted_next),
        );
        self.clamp_into_ranges(x, &mut cx);
        self.clamp_into_ranges(next, &mut cn);
        let result = self.observe_admitted(&cx, u, r, &cn, episode, false);
        (self.admitted, self.admitted_next) = (cx, cn);
        result
    }

    /// [`Agent::observe`] of a checked transition inside the declared ranges.
    fn observe_admitted(
        &mut self,
        x: &[f64],
        u: &[f64],
        r: f64,
        next: &[f64],
        episode: u32,
        store: bool,
    ) -> Result<(), DataError> {
        let z_max = self.config.outlier_z.unwrap_or(f64::INFINITY);
        let unusual = self.gate.value_z(x, r, next) > z_max;
        let residual = self.ensemble.residual_variance().is_some();
        // The model's prediction, when the emotion or the gate needs it.
        if self.emotion.is_some() || (unusual && residual) {
            self.ensemble
                .predict(x, u, &mut self.pred_mean, &mut self.pred_var);
        }
        let kept_out = unusual
            && self
                .ensemble
                .residual_variance()
                .is_none_or(|res| prediction_z(&self.pred_mean, &self.pred_var, res, next) > z_max);
        if store {
            // The gate describes what training has seen: with learning off nothing changes.
            self.gate.update(r, next);
            if kept_out {
                self.gate.count_kept_out();
            } else {
                self.replay.push(x, u, r, next, episode)?;
            }
            self.steps_since_learning += 1;
        }
        self.episode_return += r;
        if let Some(em) = self.emotion.as_mut() {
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
}
