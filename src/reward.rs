//! The running reward of eq (12), with the sign fixed (READING-NOTES §1):
//! r(x, u) = −[(x − xᵍ)ᵀ Q (x − xᵍ) + uᵀ R u] with diagonal Q and R. limbic maximises it.

use crate::config::Check;
use crate::error::ConfigError;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QuadraticReward {
    /// Target state xᵍ.
    pub goal: Vec<f64>,
    /// Diagonal of Q (state weights), ≥ 0.
    pub q_diag: Vec<f64>,
    /// Diagonal of R (action weights), ≥ 0.
    pub r_diag: Vec<f64>,
}

impl QuadraticReward {
    pub fn validate(
        &self,
        check: &Check,
        state_dim: usize,
        action_dim: usize,
    ) -> Result<(), ConfigError> {
        check.len("goal", self.goal.len(), state_dim)?;
        check.len("q_diag", self.q_diag.len(), state_dim)?;
        check.len("r_diag", self.r_diag.len(), action_dim)?;
        check.all_finite("goal", &self.goal)?;
        for (name, v) in [("q_diag", &self.q_diag), ("r_diag", &self.r_diag)] {
            for (i, &w) in v.iter().enumerate() {
                check.non_negative(&format!("{name}[{i}]"), w)?;
            }
        }
        Ok(())
    }

    /// (x − xᵍ)ᵀQ(x − xᵍ): the state part of the cost −r (the iLQR baseline's terminal cost).
    pub fn state_cost(&self, x: &[f64]) -> f64 {
        x.iter()
            .zip(&self.goal)
            .zip(&self.q_diag)
            .map(|((x, g), q)| q * (x - g) * (x - g))
            .sum()
    }

    pub fn reward(&self, x: &[f64], u: &[f64]) -> f64 {
        let state = self.state_cost(x);
        let action: f64 = u.iter().zip(&self.r_diag).map(|(u, r)| r * u * u).sum();
        -(state + action)
    }

    /// Gradients rₓ, rᵤ (the Hessians are the constants −2Q and −2R).
    pub fn gradients(&self, x: &[f64], u: &[f64], rx: &mut [f64], ru: &mut [f64]) {
        for i in 0..x.len() {
            rx[i] = -2.0 * self.q_diag[i] * (x[i] - self.goal[i]);
        }
        for i in 0..u.len() {
            ru[i] = -2.0 * self.r_diag[i] * u[i];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cartpole_reward_is_zero_upright_and_minus_four_hanging() {
        let r = QuadraticReward {
            goal: vec![0.0, 0.0, 0.0, 1.0, 0.0],
            q_diag: vec![0.0, 0.0, 0.0, 1.0, 0.0],
            r_diag: vec![0.01],
        };
        assert_eq!(r.reward(&[0.3, 1.0, 2.0, 1.0, 0.0], &[0.0]), 0.0);
        assert!((r.reward(&[0.0, 0.0, 0.0, -1.0, 0.0], &[1.0]) + 4.01).abs() < 1e-12);
        let (mut rx, mut ru) = ([0.0; 5], [0.0; 1]);
        let (x, u) = ([0.1, 0.2, 0.3, 0.4, 0.5], [0.7]);
        r.gradients(&x, &u, &mut rx, &mut ru);
        let h = 1e-6;
        let mut xp = x;
        xp[3] += h;
        let fd = (r.reward(&xp, &u) - r.reward(&x, &u)) / h;
        assert!((fd - rx[3]).abs() < 1e-5);
        assert!((ru[0] + 2.0 * 0.01 * 0.7).abs() < 1e-15);
    }
}
