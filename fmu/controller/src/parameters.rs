//! The controller FMU's parameters and the agent they build: the fixed ones shape the agent
//! (a change rebuilds it at the next step), the tunable ones take effect at any step.

use super::resources::WEIGHTS_FILE;
use super::variables::method_code;
use limbic::agent::{Agent, DecisionBudget, InputPolicy, LearningMode, Method};
use limbic::nn::interchange::WeightFile;
use limbic::task::TaskConfig;
use limbic_fmi::FmuError;

/// The parameters; an agent is rebuilt when the ones it was built with change.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Parameters {
    pub method: i32,
    pub horizon: i32,
    pub ilqr_horizon: i32,
    pub max_horizon: i32,
    pub emotion_gain: f64,
    pub seed: i32,
    pub exploration_std: f64,
    pub learning: bool,
    pub external_reward: bool,
    /// Seconds per decision, 0 = no budget (tunable).
    pub decision_budget: f64,
    /// iLQR iterations per decision, -1 = no cap (tunable).
    pub max_iterations: i32,
    /// 0 = the paper's emotion wiring, 1 = limbic's.
    pub emotion_variant: i32,
    pub ers_gain: f64,
    /// Control periods before an output is applied: 0 (Gauss-Seidel masters) or 1 (Jacobi).
    pub action_delay: i32,
    /// 0 = warn and clamp an observation outside its range, 1 = refuse it (tunable).
    pub input_policy: i32,
    /// 0 = blocking learning, 1 = background.
    pub learning_mode: i32,
    /// Background: steps before the takeover, -1 = at the next learning.
    pub takeover_steps: i32,
    /// Learn every this many transitions, 0 = at episode ends only.
    pub learn_every_steps: i32,
}

impl Parameters {
    pub(super) fn defaults(task: &TaskConfig) -> Self {
        let c = &task.controller;
        Parameters {
            method: method_code(c.method),
            horizon: c.mb_horizon as i32,
            ilqr_horizon: c.ilqr_horizon as i32,
            max_horizon: c.emotion.h_max as i32,
            emotion_gain: c.emotion.k,
            seed: 0,
            exploration_std: c.exploration_std,
            learning: true,
            external_reward: false,
            decision_budget: c.decision_budget_us.map_or(0.0, |us| us * 1e-6),
            max_iterations: c.max_iterations_per_decision.map_or(-1, |i| i as i32),
            emotion_variant: match c.emotion.variant {
                limbic::emotion::Variant::Paper => 0,
                limbic::emotion::Variant::Limbic => 1,
            },
            ers_gain: c.emotion.ers_gain,
            action_delay: c.action_delay as i32,
            input_policy: match c.input_policy {
                InputPolicy::Warn => 0,
                InputPolicy::Refuse => 1,
            },
            learning_mode: match c.learning {
                LearningMode::Blocking => 0,
                LearningMode::Background => 1,
            },
            takeover_steps: c
                .takeover_steps
                .map_or(-1, |n| i32::try_from(n).unwrap_or(i32::MAX)),
            learn_every_steps: c
                .learn_every_steps
                .map_or(0, |n| i32::try_from(n).unwrap_or(i32::MAX)),
        }
    }

    pub(super) fn input_policy(&self) -> InputPolicy {
        if self.input_policy == 1 {
            InputPolicy::Refuse
        } else {
            InputPolicy::Warn
        }
    }

    pub(super) fn budget(&self) -> DecisionBudget {
        DecisionBudget {
            seconds: (self.decision_budget > 0.0).then_some(self.decision_budget),
            max_iterations: usize::try_from(self.max_iterations).ok(),
        }
    }

    /// The ones that shape the agent (the tunable ones take effect at any step).
    pub(super) fn structural(&self) -> ([i32; 4], u64, i32, i32, u64, [i32; 4]) {
        (
            [
                self.method,
                self.horizon,
                self.ilqr_horizon,
                self.max_horizon,
            ],
            self.emotion_gain.to_bits(),
            self.seed,
            self.emotion_variant,
            self.ers_gain.to_bits(),
            [
                self.action_delay,
                self.learning_mode,
                self.takeover_steps,
                self.learn_every_steps,
            ],
        )
    }

    pub(super) fn method(&self) -> Method {
        match self.method {
            0 => Method::Mb { horizon: 0 },
            1 => Method::Mb {
                horizon: self.horizon as usize,
            },
            2 => Method::Ilqr {
                horizon: self.ilqr_horizon as usize,
            },
            _ => Method::Emotion,
        }
    }
}

/// An agent for the parameters, starting from `weights` (`resources/weights.json`) if given.
pub(super) fn build_agent(
    task: &TaskConfig,
    params: &Parameters,
    weights: Option<&WeightFile>,
) -> Result<Agent, FmuError> {
    let mut task = task.clone();
    task.controller.emotion.h_max = params.max_horizon as usize;
    task.controller.emotion.k = params.emotion_gain;
    task.controller.emotion.variant = if params.emotion_variant == 0 {
        limbic::emotion::Variant::Paper
    } else {
        limbic::emotion::Variant::Limbic
    };
    task.controller.emotion.ers_gain = params.ers_gain;
    task.controller.action_delay = params.action_delay as usize;
    task.controller.input_policy = params.input_policy();
    task.controller.learning = if params.learning_mode == 1 {
        LearningMode::Background
    } else {
        LearningMode::Blocking
    };
    task.controller.takeover_steps = usize::try_from(params.takeover_steps).ok();
    task.controller.learn_every_steps = usize::try_from(params.learn_every_steps)
        .ok()
        .filter(|&n| n > 0);
    let method = params.method();
    let mut agent = Agent::new(&task, method, params.seed as u64)
        .map_err(|e| FmuError::new(format!("cannot build the controller: {e}")))?;
    if let Some(w) = weights {
        agent
            .import_weights(w, &format!("resources/{WEIGHTS_FILE}"))
            .map_err(|e| FmuError::new(e.to_string()))?;
    }
    Ok(agent)
}
