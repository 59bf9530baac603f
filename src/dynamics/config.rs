//! Hyper-parameters of the probabilistic ensemble (paper §III-A, §V-A).

use crate::config::Check;
use crate::error::ConfigError;
use crate::nn::Activation;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnsembleConfig {
    /// N, the number of member networks (paper: 5).
    pub members: usize,
    /// M, particles fed to each member when a state distribution is propagated (paper: 20).
    pub particles: usize,
    /// Hidden layer widths (paper: [200, 200] for the cart-pole, [200, 200, 200] for the Jaco).
    pub hidden: Vec<usize>,
    pub activation: Activation,
    /// Bounds [min, max] of each member's log-variance, in normalised output units. A soft clamp
    /// (PETS, Chua et al. 2018) keeps the predicted variance in range with non-zero gradients.
    pub log_var_bounds: [f64; 2],
    pub training: TrainingConfig,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Sampling {
    /// Each member sees every training transition once an epoch, in its own random order.
    Shuffle,
    /// Each member draws its own bootstrap sample (with replacement) every epoch.
    Bootstrap,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrainingConfig {
    pub learning_rate: f64,
    pub weight_decay: f64,
    pub batch_size: usize,
    /// Epochs per call of `Ensemble::train`.
    pub epochs: usize,
    /// Fraction of transitions held out to pick, per member, the epoch with the best held-out
    /// NLL (the weights of that epoch are kept).
    pub holdout_fraction: f64,
    pub sampling: Sampling,
}

impl EnsembleConfig {
    pub fn validate(&self, check: &Check) -> Result<(), ConfigError> {
        check.count("members", self.members, 1, 64)?;
        check.count("particles", self.particles, 1, 100_000)?;
        check.count("hidden", self.hidden.len(), 0, 16)?;
        for (i, &w) in self.hidden.iter().enumerate() {
            check.count(&format!("hidden[{i}]"), w, 1, 16_384)?;
        }
        let [lo, hi] = self.log_var_bounds;
        check.in_range("log_var_bounds[0]", lo, -50.0, 50.0)?;
        check.in_range("log_var_bounds[1]", hi, -50.0, 50.0)?;
        if lo >= hi {
            return Err(check.fail("log_var_bounds", format!("min {lo} must be below max {hi}")));
        }
        let t = check.section("training");
        t.in_range("learning_rate", self.training.learning_rate, 1e-12, 1.0)?;
        t.in_range("weight_decay", self.training.weight_decay, 0.0, 1.0)?;
        t.count("batch_size", self.training.batch_size, 1, 1 << 20)?;
        t.count("epochs", self.training.epochs, 1, 1_000_000)?;
        t.in_range("holdout_fraction", self.training.holdout_fraction, 0.0, 0.9)?;
        Ok(())
    }
}
