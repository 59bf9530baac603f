//! The prediction errors on a scale the amygdala can use over a whole run (paper eqs 45–46,
//! and what limbic adds to them).
//!
//! **What the paper says.** SPE = KL(p(x̂) ‖ p(x)) between the model's prediction and the
//! observed state's distribution (eq 45), RPE = the critic's loss on the transition (eq 46),
//! each "bounded in (0, 1) through a sigmoid-type function".
//!
//! **What it leaves open.** The observed state's covariance, and the scale of the squashing.
//! With a configured σ_obs = 0.05 and tanh(SPE), the SPE sat at its ceiling in every run (the
//! model's one-step errors are far larger), and the RPE, on a fixed scale, became small once
//! the critic fitted its own data however an episode went: neither input carried information.
//!
//! **What limbic does** (`emotion.variant: "limbic"`, the default):
//! * the observed state's covariance in eq (45) is the model's own residual noise, Σ_x =
//!   diag(σ²_res), the held-out mean squared error of μ̄ after the last fit
//!   ([`crate::dynamics::Ensemble::residual_variance`]): a transition that the model predicts as
//!   well as it predicts held-out data has an SPE of order one per dimension, whatever the task's
//!   units. The KL is averaged over dimensions.
//! * each error is then judged against its own recent history: z = (ln err − m) / s with m and
//!   s² a running mean and variance of ln err over about `window` steps ([`RunningLog`], part of
//!   the saved state). The logarithm makes the scale relative (twice the usual error is the
//!   same surprise on any task) and bounds what one outlier does to the statistics; z is clamped
//!   to ±4 before it updates them.
//! * the squashed value is the logistic σ(slope · (z − offset)): about σ(−slope·offset) for a
//!   typical transition, rising towards 1 for errors a few deviations above the usual.
//!
//! `emotion.variant: "paper"` keeps the paper's fixed scales: KL against σ_obs, tanh(SPE/scale)
//! and tanh(RPE/scale).

use crate::persist::{Reader, Snapshot, Writer};
use serde::{Deserialize, Serialize};

/// How the prediction errors reach the amygdala.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Variant {
    /// The paper's wiring: tanh-squashed SPE against σ_obs excites LA (surprise raises e and
    /// shortens H), tanh-squashed RPE drives E_ILv (lowers e, lengthens H); ERS by eq (40).
    Paper,
    /// Errors normalised by the model's residual and by running statistics; every sign of
    /// trouble — a surprising transition (SPE or RPE), an episode below the baseline (ERS < 0) —
    /// lowers e and lengthens H, calm and success let the habit take over. See
    /// [`super::modulation`].
    #[default]
    Limbic,
}

/// eq (45) with Σ_x = diag(`obs_var`): KL(N(μ̂, diag σ̂²) ‖ N(x, diag σ²_x)), averaged over the
/// dimensions.
pub fn state_prediction_error_against(
    pred_mean: &[f64],
    pred_var: &[f64],
    observed: &[f64],
    obs_var: &[f64],
) -> f64 {
    let d = observed.len();
    let mut kl = 0.0;
    for i in 0..d {
        let v0 = obs_var[i].max(1e-300);
        let v1 = pred_var[i].max(1e-300);
        let e = pred_mean[i] - observed[i];
        kl += 0.5 * (v1 / v0 + e * e / v0 - 1.0 + (v0 / v1).ln());
    }
    kl / d.max(1) as f64
}

/// The smallest error whose logarithm is taken (errors are non-negative; an exact prediction
/// is as unsurprising as this).
const FLOOR: f64 = 1e-12;
/// z is clamped to ±CLAMP before it updates the statistics.
const CLAMP: f64 = 4.0;

/// Running mean and variance of ln(error) over about `window` samples: exact averages while
/// fewer than `window` samples have been seen, then exponential with weight 1/window.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RunningLog {
    pub mean: f64,
    pub var: f64,
    pub count: u64,
}

impl RunningLog {
    /// z of `raw` against the statistics so far (0 before two samples), clamped to ±4.
    pub fn z(&self, raw: f64) -> f64 {
        if self.count < 2 || self.var <= 0.0 {
            return 0.0;
        }
        ((raw.max(FLOOR).ln() - self.mean) / self.var.sqrt()).clamp(-CLAMP, CLAMP)
    }

    /// Add `raw` (its logarithm, clamped to 4 deviations of the statistics so far).
    pub fn update(&mut self, raw: f64, window: usize) {
        let mut u = raw.max(FLOOR).ln();
        if self.count >= 2 && self.var > 0.0 {
            let s = self.var.sqrt();
            u = u.clamp(self.mean - CLAMP * s, self.mean + CLAMP * s);
        }
        self.count += 1;
        let w = 1.0 / (self.count.min(window.max(1) as u64)) as f64;
        let d = u - self.mean;
        self.mean += w * d;
        // Exponentially weighted variance (West's update), exact for the equal-weight phase.
        self.var = (1.0 - w) * (self.var + w * d * d);
    }
}

impl Snapshot for RunningLog {
    fn save(&self, w: &mut Writer) {
        w.f64(self.mean);
        w.f64(self.var);
        w.u64(self.count);
    }
    fn restore(&mut self, r: &mut Reader<'_>) -> Result<(), crate::PersistError> {
        self.mean = r.f64()?;
        self.var = r.f64()?;
        self.count = r.u64()?;
        Ok(())
    }
}

/// The logistic squashing of a z-score: σ(slope · (z − offset)).
pub fn squash(z: f64, slope: f64, offset: f64) -> f64 {
    1.0 / (1.0 + (-slope * (z - offset)).exp())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;

    #[test]
    fn a_log_normal_stream_gets_standard_statistics() {
        // ln err ~ N(-3, 0.7²): after a window the running statistics are those of the stream
        // and z is standard normal (so σ(z) has median 1/2 and quartiles σ(∓0.674)).
        let mut rng = Rng::seed_from_u64(1);
        let mut s = RunningLog::default();
        let mut zs = Vec::new();
        for i in 0..20_000 {
            let raw = (-3.0 + 0.7 * rng.normal()).exp();
            if i >= 5_000 {
                zs.push(s.z(raw));
            }
            s.update(raw, 2_000);
        }
        assert!((s.mean + 3.0).abs() < 0.08, "mean {}", s.mean);
        assert!((s.var.sqrt() - 0.7).abs() < 0.05, "std {}", s.var.sqrt());
        let n = zs.len() as f64;
        let m = zs.iter().sum::<f64>() / n;
        let v = zs.iter().map(|z| (z - m).powi(2)).sum::<f64>() / n;
        assert!(
            m.abs() < 0.05 && (v.sqrt() - 1.0).abs() < 0.06,
            "z mean {m}, std {}",
            v.sqrt()
        );
        zs.sort_by(f64::total_cmp);
        let q = |p: f64| squash(zs[(p * (n - 1.0)) as usize], 1.0, 0.0);
        assert!((q(0.5) - 0.5).abs() < 0.02);
        assert!((q(0.25) - squash(-0.674, 1.0, 0.0)).abs() < 0.02);
        assert!((q(0.75) - squash(0.674, 1.0, 0.0)).abs() < 0.02);
    }

    #[test]
    fn a_jump_in_the_errors_is_a_surprise_that_fades_as_it_becomes_usual() {
        let mut rng = Rng::seed_from_u64(2);
        let mut s = RunningLog::default();
        for _ in 0..3_000 {
            s.update((-3.0 + 0.5 * rng.normal()).exp(), 400);
        }
        // Errors ten times larger: at first z ≈ ln 10 / 0.5 ≈ 4.6 (clamped to 4) ...
        let big = || (-3.0 + 10f64.ln() + 0.5 * Rng::seed_from_u64(3).normal()).exp();
        assert!(s.z(big()) > 3.5);
        // ... and after a window of them it is ordinary again.
        for _ in 0..3_000 {
            s.update((-3.0 + 10f64.ln() + 0.5 * rng.normal()).exp(), 400);
        }
        assert!(s.z(big()).abs() < 1.0, "z {}", s.z(big()));
    }

    #[test]
    fn one_outlier_moves_the_statistics_little() {
        let mut rng = Rng::seed_from_u64(4);
        let mut s = RunningLog::default();
        for _ in 0..2_000 {
            s.update((0.3 * rng.normal()).exp(), 400);
        }
        let before = s;
        s.update(1e300, 400);
        // The outlier is clamped to 4 deviations: the mean moves by at most 4 s / window.
        assert!((s.mean - before.mean).abs() <= 4.0 * before.var.sqrt() / 400.0 + 1e-12);
        assert!(s.var < 1.1 * before.var);
    }

    #[test]
    fn the_spe_is_of_order_one_for_an_error_as_large_as_the_residual() {
        let (mean, var, res) = ([0.0, 0.0], [1e-4, 1e-4], [1e-2, 4e-2]);
        let typical = state_prediction_error_against(&mean, &var, &[0.1, 0.2], &res);
        let tiny = state_prediction_error_against(&mean, &var, &[0.0, 0.0], &res);
        let big = state_prediction_error_against(&mean, &var, &[1.0, 2.0], &res);
        assert!(tiny < typical && typical < big);
        // Closed form per dimension: ½(v₁/v₀ + e²/v₀ − 1 + ln(v₀/v₁)).
        let kl = |v1: f64, v0: f64, e: f64| 0.5 * (v1 / v0 + e * e / v0 - 1.0 + (v0 / v1).ln());
        let want = 0.5 * (kl(1e-4, 1e-2, 0.1) + kl(1e-4, 4e-2, 0.2));
        assert!((typical - want).abs() < 1e-12);
    }
}
