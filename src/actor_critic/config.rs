use crate::config::Check;
use crate::error::ConfigError;
use crate::nn::Activation;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActorCriticConfig {
    /// Hidden widths of actor and critic (paper: [128, 128]).
    pub hidden: Vec<usize>,
    pub activation: Activation,
    /// η_Q (paper: 1e-3) and η_π (paper: 1e-4).
    pub critic_learning_rate: f64,
    pub actor_learning_rate: f64,
    /// γ of eqs 4–10 and of the planner's discounting.
    pub discount: f64,
    /// τ of the target critic's running average φ′ ← τφ + (1 − τ)φ′.
    pub polyak: f64,
    pub batch_size: usize,
    /// Gradient steps of critic and actor after each episode.
    pub updates_per_episode: usize,
    /// σ of the guiding policy πθ = N(μθ(x), σ² I) in action units.
    pub guide_std: f64,
    pub gac: GacConfig,
    /// β of the critic-filtered imitation of the executed action that limbic adds to eq (9)
    /// ([`super::imitation`]): 0, the default, is the paper's actor.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub imitation: f64,
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

impl ActorCriticConfig {
    pub fn validate(&self, c: &Check, action_dim: usize) -> Result<(), ConfigError> {
        c.count("hidden", self.hidden.len(), 1, 16)?;
        for (i, &w) in self.hidden.iter().enumerate() {
            c.count(&format!("hidden[{i}]"), w, 1, 16_384)?;
        }
        c.in_range(
            "critic_learning_rate",
            self.critic_learning_rate,
            1e-12,
            1.0,
        )?;
        c.in_range("actor_learning_rate", self.actor_learning_rate, 1e-12, 1.0)?;
        c.in_range("discount", self.discount, 0.0, 0.9999)?;
        c.in_range("polyak", self.polyak, 1e-6, 1.0)?;
        c.count("batch_size", self.batch_size, 1, 1 << 20)?;
        c.count(
            "updates_per_episode",
            self.updates_per_episode,
            0,
            10_000_000,
        )?;
        c.positive("guide_std", self.guide_std)?;
        c.in_range("imitation", self.imitation, 0.0, 1e6)?;
        let g = c.section("gac");
        g.in_range("kl_bound", self.gac.kl_bound, 1e-12, 10.0)?;
        g.in_range("entropy_bound", self.gac.entropy_bound, -100.0, 100.0)?;
        g.in_range("min_curvature", self.gac.min_curvature, 1e-12, 1e6)?;
        let h = guide_entropy(&vec![self.guide_std * self.guide_std; action_dim]);
        if h <= self.gac.entropy_bound {
            return Err(c.fail(
                "guide_std",
                format!(
                    "the guiding policy's entropy {h:.3} is not above gac.entropy_bound {}: no guide policy can \
                     satisfy both GAC bounds; raise guide_std",
                    self.gac.entropy_bound
                ),
            ));
        }
        Ok(())
    }
}

/// The bounds of the guide policy π̂ that GAC forms around this actor (eqs 14–16, 48–61): part
/// of the actor-critic's configuration (the task file's `actor_critic.gac`), read by
/// [`crate::gac`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GacConfig {
    /// ε, the KL bound (paper: 1e-4).
    pub kl_bound: f64,
    /// κ, the entropy lower bound (paper: 0.05).
    pub entropy_bound: f64,
    /// Curvature floor δ: H₀ is made ≼ −δI before use (READING-NOTES §3).
    pub min_curvature: f64,
}

/// ln 2π.
pub(crate) const LOG_2PI: f64 = 1.837_877_066_409_345_3;

/// H(πθ) = ½ Σ log(2πe σ_i²) of a diagonal Gaussian guide.
pub fn guide_entropy(sigma2: &[f64]) -> f64 {
    sigma2.iter().map(|v| 0.5 * (1.0 + LOG_2PI + v.ln())).sum()
}
