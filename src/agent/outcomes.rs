//! What the agent's calls give back: a decision and what it cost, a learning's statistics, and
//! the agent's errors.

use crate::actor_critic::TrainStats;
use crate::control::{ControlError, IlqrTimings};
use crate::dynamics::EpochStats;
use crate::emotion::EmotionReading;
use crate::error::{ConfigError, DataError};
use serde::Serialize;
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
    /// The planner's cost of the controls it started from and of the plan it found (H > 0;
    /// NaN at H = 0).
    #[serde(skip)]
    pub start_cost: f64,
    #[serde(skip)]
    pub cost: f64,
    /// How far planning moved the first control from the one it started from, as a share of
    /// the action box's width (H > 0; NaN at H = 0).
    #[serde(skip)]
    pub action_shift: f64,
    /// The action came from a held plan's feedback law, not a solve (`controller.replan_every`).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub held: bool,
}

impl Decision {
    /// A fresh decision of `m` zero action components at horizon `h`, keeping the action's
    /// allocation.
    pub(super) fn reset(&mut self, m: usize, horizon: usize) {
        let mut action = std::mem::take(&mut self.action);
        action.clear();
        action.resize(m, 0.0);
        *self = Decision {
            action,
            horizon,
            start_cost: f64::NAN,
            cost: f64::NAN,
            action_shift: f64::NAN,
            ..Decision::default()
        };
    }
}

/// What learning did at the end of an episode.
#[derive(Debug, Clone, Default, Serialize)]
pub struct EpisodeLearning {
    pub model_epochs: Vec<EpochStats>,
    pub actor_critic: TrainStats,
    /// The episodic reinforcing signal tanh((R − R̄)/scale) (`Method::Emotion` only).
    pub ers: Option<f64>,
    /// Wall time of the learning (background: of the worker's training, reported when the
    /// networks take over), seconds.
    pub seconds: f64,
    /// The training runs in the background: the statistics above come with the takeover
    /// ([`Agent::last_learning`]).
    pub background: bool,
}
