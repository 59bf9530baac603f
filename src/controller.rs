//! The `controller` section of a task file: which method decides, how it explores, plans,
//! learns and treats its inputs. Its own module (the agent reads it, the task file holds it), so
//! that neither the agent nor the task depends on the other for it.

use crate::actor_critic::ActorCriticConfig;
use crate::config::Check;
use crate::control::IlqrConfig;
use crate::emotion::EmotionConfig;
use crate::error::ConfigError;
pub use crate::nn::Precision;
use serde::{Deserialize, Serialize};

/// Where learning runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LearningMode {
    /// In the call that ends the episode (the call returns when learning is done).
    #[default]
    Blocking,
    /// In a worker thread; the new networks take over at a fixed later decision.
    Background,
}

impl LearningMode {
    pub fn name(&self) -> &'static str {
        match self {
            LearningMode::Blocking => "blocking",
            LearningMode::Background => "background",
        }
    }
}

/// What a finite observation outside its declared range does (`controller.input_policy`).
///
/// A declared range is a plausibility bound for learning, not a physical law: a plant may move
/// faster or farther than its task file guessed. With `Warn` (the default) the controller keeps
/// running: it decides on the value clamped into the range, keeps every transition touching it
/// out of training (counted: `OutlierGate::out_of_range_episode`), and the FMI layer answers
/// the value with a warning. With `Refuse` such a value is an error, as NaN and ±Inf always are.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum InputPolicy {
    #[default]
    Warn,
    Refuse,
}

impl InputPolicy {
    pub fn name(&self) -> &'static str {
        match self {
            InputPolicy::Warn => "warn",
            InputPolicy::Refuse => "refuse",
        }
    }
}

/// Which controller decides.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Method {
    /// H-step model-based control (Algorithm 1) with the critic's terminal value; H = 0 is the
    /// model-free GAC policy (eq 37).
    Mb { horizon: usize },
    /// The traditional baseline: iLQR on the learned model, the running reward as terminal cost.
    Ilqr { horizon: usize },
    /// H-step control whose horizon the amygdala's emotion sets each step (eq 47), up to
    /// `emotion.h_max`.
    Emotion,
}

impl Method {
    /// The fixed horizon (0 for `Emotion`, whose horizon varies; see `ControllerConfig`).
    pub fn horizon(&self) -> usize {
        match *self {
            Method::Mb { horizon } | Method::Ilqr { horizon } => horizon,
            Method::Emotion => 0,
        }
    }

    pub fn name(&self) -> &'static str {
        match self {
            Method::Mb { horizon: 0 } => "mf",
            Method::Mb { .. } => "mb",
            Method::Ilqr { .. } => "ilqr",
            Method::Emotion => "emotion",
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerConfig {
    /// The method used when none is named.
    pub method: Method,
    /// The horizon of `mb` when none is named (the paper compares with six-step MB).
    pub mb_horizon: usize,
    /// Horizon of the `ilqr` baseline (paper: 25).
    pub ilqr_horizon: usize,
    /// Largest horizon accepted (bounds the planner's buffers and the emotion's H_max).
    pub max_horizon: usize,
    /// Std of the Gaussian noise added to each action while learning (action units).
    pub exploration_std: f64,
    /// Episodes acted uniformly at random before the first model exists.
    pub warmup_episodes: usize,
    pub replay_capacity: usize,
    /// Ensemble gradient steps per episode (epochs are chosen to give about this many), and
    /// the most epochs one episode may use.
    pub model_steps_per_episode: usize,
    pub model_max_epochs: usize,
    /// The planner's model arithmetic (default f32).
    #[serde(default)]
    pub planning_precision: Precision,
    /// The learning's arithmetic: f64 (the default until the learning curves on f32 are shown
    /// to be as good) or f32 on the deterministic kernel with f64 master weights
    /// ([`crate::nn::train32`], about twice as fast).
    #[serde(default = "f64_training")]
    pub training_precision: Precision,
    /// Where learning runs: in the call that ends the episode, or in a worker thread
    /// (`agent::background`).
    #[serde(default)]
    pub learning: LearningMode,
    /// Background learning: the decisions after a learning starts at which its networks take
    /// over (null: at the next learning's start, e.g. the next episode's end).
    #[serde(default)]
    pub takeover_steps: Option<usize>,
    /// Background learning: start the episode-end learning this many transitions before the
    /// episode's declared end (`episode_steps`), on the data so far, and take over at the
    /// episode's end — so that the next episode acts with the new networks from its first
    /// decision, as with blocking learning, and the master waits at the end only if the worker
    /// needs longer than those steps. The last transitions go into the next learning. An
    /// episode that ends before then learns at its end (`takeover_steps`). Null: at the end.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub learning_lead_steps: Option<usize>,
    /// Learn every this many stored transitions as well as at episode ends (null: at episode
    /// ends only): for tasks that never end an episode.
    #[serde(default)]
    pub learn_every_steps: Option<usize>,
    /// Wall-clock budget of one decision in µs (null: none). Makes the planner anytime and caps
    /// the emotion's horizon by what fits; decisions then depend on the machine's speed.
    #[serde(default)]
    pub decision_budget_us: Option<f64>,
    /// iLQR iterations per decision (null: `ilqr.max_iterations`): the anytime planner made
    /// deterministic.
    #[serde(default)]
    pub max_iterations_per_decision: Option<usize>,
    /// Plan at most every this many decisions (1: every decision, the paper's Algorithm 1). In
    /// between, a plan's own time-varying feedback law acts — u = clamp(ū_j + K_j (x − x̄_j)),
    /// the nominal controls, states and iLQR gains of the j-th step of the last solve, as in
    /// receding-horizon iLQG (Tassa, Erez & Todorov 2012) — at the cost of a matrix-vector
    /// product. Only a plan of H ≥ 2 is held, for at most H − 1 steps; a habitual step, a new
    /// episode, new networks or, with `hold_tolerance`, a state that has left the plan end it
    /// (`agent::held_plan`). The emotion-modulated method has a
    /// setting of its own (`emotion.replan_every`).
    #[serde(default = "every_decision", skip_serializing_if = "is_every_decision")]
    pub replan_every: usize,
    /// End a held plan (`replan_every`) early when the state has left it: when some component
    /// of x is farther from the step's nominal x̄_j than this many times the typical one-step
    /// change of that component (the model's Δx normalisation), the decision solves instead of
    /// acting the plan's feedback law. Null: a plan is held for its steps whatever happens —
    /// the fixed schedule. With it, a long `replan_every` holds plans only while they track,
    /// as an event-triggered MPC replans on a tracking error rather than a clock.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hold_tolerance: Option<f64>,
    /// Control periods between a decision and the period its action is applied in: 0 for a
    /// master that steps the controller before the plant with its fresh output (Gauss-Seidel),
    /// 1 for one that steps every FMU from the previous values (Jacobi). See `Agent::act_after`.
    #[serde(default)]
    pub action_delay: usize,
    /// Deviations beyond which a transition that the model did not predict either is kept out
    /// of training (null: every transition is stored). See `agent::outliers`.
    #[serde(default = "default_outlier_z")]
    pub outlier_z: Option<f64>,
    /// What an observation outside its declared range does (default: warn and clamp).
    #[serde(default)]
    pub input_policy: InputPolicy,
    pub ilqr: IlqrConfig,
    pub actor_critic: ActorCriticConfig,
    pub emotion: EmotionConfig,
}

fn every_decision() -> usize {
    1
}

fn is_every_decision(n: &usize) -> bool {
    *n == 1
}

fn f64_training() -> Precision {
    Precision::F64
}

fn default_outlier_z() -> Option<f64> {
    Some(DEFAULT_OUTLIER_Z)
}

/// The default of `controller.outlier_z`.
pub const DEFAULT_OUTLIER_Z: f64 = 10.0;

impl ControllerConfig {
    /// How often `method` solves: the emotion's own setting for the emotion-modulated method
    /// when it has one, else `replan_every`.
    pub fn replan_every_of(&self, method: Method) -> usize {
        match (method, self.emotion.replan_every) {
            (Method::Emotion, Some(n)) => n,
            _ => self.replan_every,
        }
    }

    pub fn validate(&self, c: &Check, action_dim: usize) -> Result<(), ConfigError> {
        c.count("max_horizon", self.max_horizon, 1, 1000)?;
        c.count("method.horizon", self.method.horizon(), 0, self.max_horizon)?;
        c.count("mb_horizon", self.mb_horizon, 0, self.max_horizon)?;
        c.count("ilqr_horizon", self.ilqr_horizon, 1, self.max_horizon)?;
        c.non_negative("exploration_std", self.exploration_std)?;
        c.count("replay_capacity", self.replay_capacity, 1, 100_000_000)?;
        c.count(
            "model_steps_per_episode",
            self.model_steps_per_episode,
            0,
            10_000_000,
        )?;
        c.count("model_max_epochs", self.model_max_epochs, 1, 1_000_000)?;
        if let Some(b) = self.decision_budget_us {
            c.in_range("decision_budget_us", b, 1.0, 1e9)?;
        }
        c.count("action_delay", self.action_delay, 0, 1)?;
        c.count("replan_every", self.replan_every, 1, self.max_horizon)?;
        if let Some(t) = self.hold_tolerance {
            c.in_range("hold_tolerance", t, 0.0, 1e12)?;
        }
        if let Some(n) = self.takeover_steps {
            c.count("takeover_steps", n, 0, 1 << 40)?;
        }
        if let Some(n) = self.learn_every_steps {
            c.count("learn_every_steps", n, 1, 1 << 40)?;
        }
        if let Some(n) = self.learning_lead_steps {
            c.count("learning_lead_steps", n, 1, 1 << 40)?;
        }
        if let Some(z) = self.outlier_z {
            c.in_range("outlier_z", z, 1.0, 1e12)?;
        }
        if let Some(i) = self.max_iterations_per_decision {
            c.count("max_iterations_per_decision", i, 0, 10_000)?;
        }
        self.ilqr.validate(&c.section("ilqr"))?;
        self.emotion
            .validate(&c.section("emotion"), self.max_horizon)?;
        self.actor_critic
            .validate(&c.section("actor_critic"), action_dim)
    }
}
