//! What `limbic fit` is configured with (`experiments.fit`, the command line) and what it
//! reports.

use limbic::config::Check;
use limbic::dynamics::EpochStats;
use serde::{Deserialize, Serialize};

/// `experiments.fit` of the task file.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FitSettings {
    pub random_policy: RandomPolicySettings,
    /// Fraction of the collected episodes kept out of training for the report's metrics.
    pub holdout_fraction: f64,
    /// Longest open-loop prediction evaluated (the paper's iLQR baseline plans 25 steps).
    pub rollout_horizon: usize,
    /// Open-loop predictions start every `rollout_stride` steps of each held-out episode.
    pub rollout_stride: usize,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomPolicySettings {
    pub correlation: f64,
    pub scale: f64,
}

impl FitSettings {
    pub fn from_task(task: &limbic::task::TaskConfig) -> Result<Self, limbic::ConfigError> {
        let s: FitSettings = crate::jobs::experiment_settings(task, "fit")?;
        let c = Check::new(&task.source).section("experiments.fit");
        c.in_range(
            "random_policy.correlation",
            s.random_policy.correlation,
            0.0,
            0.999,
        )?;
        c.in_range("random_policy.scale", s.random_policy.scale, 0.0, 1e3)?;
        c.in_range("holdout_fraction", s.holdout_fraction, 0.01, 0.9)?;
        c.count("rollout_horizon", s.rollout_horizon, 1, task.episode_steps)?;
        c.count("rollout_stride", s.rollout_stride, 1, task.episode_steps)?;
        Ok(s)
    }
}

#[derive(Debug, Clone)]
pub struct FitOptions {
    pub episodes: usize,
    pub seed: u64,
    /// Overrides `dynamics.training.epochs` when set.
    pub epochs: Option<usize>,
    pub quiet: bool,
}

#[derive(Debug, Clone, Serialize)]
pub struct FitReport {
    pub task: String,
    pub seed: u64,
    pub episodes: usize,
    pub train_episodes: Vec<usize>,
    pub heldout_episodes: Vec<usize>,
    pub n_train_transitions: usize,
    pub n_heldout_transitions: usize,
    /// Mean over held-out transitions of −log N(x′; μ̄, diag σ̄²), eq (2) from the true state,
    /// physical units, summed over state dimensions (nats per transition).
    pub heldout_nll: f64,
    /// Mean over held-out transitions and dimensions of (μ̄ − x′)².
    pub heldout_mse_1step: f64,
    pub heldout_mse_1step_per_dim: Vec<f64>,
    /// The same error of the trivial prediction x′ = x, for scale.
    pub zero_change_mse_1step: f64,
    /// 1-step MSE on the held-out transitions that touched no hard limit (see
    /// `Plant::touched_limit`): impacts at the rail's end dominate the overall error.
    pub heldout_mse_1step_free: f64,
    pub heldout_mse_1step_free_per_dim: Vec<f64>,
    /// Fraction of held-out transitions that touched a limit.
    pub heldout_limit_fraction: f64,
    /// Open-loop prediction error: entry h−1 is the RMSE over starts and dimensions of the
    /// predicted mean h steps ahead, with the recorded actions.
    pub rollout_rmse: Vec<f64>,
    pub rollout_rmse_per_dim: Vec<Vec<f64>>,
    pub n_rollouts: usize,
    /// The same over the open-loop windows that touched no limit.
    pub rollout_rmse_free: Vec<f64>,
    pub n_rollouts_free: usize,
    pub mean_random_policy_return: f64,
    pub training: TrainingReport,
    pub seconds: Timings,
}

#[derive(Debug, Clone, Serialize)]
pub struct TrainingReport {
    pub members: usize,
    pub particles: usize,
    pub hidden: Vec<usize>,
    pub epochs: Vec<EpochStats>,
    pub best_epoch: Vec<usize>,
}

#[derive(Debug, Clone, Serialize)]
pub struct Timings {
    pub collection: f64,
    pub training: f64,
    pub evaluation: f64,
}
