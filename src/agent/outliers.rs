//! Keeping single outliers out of learning (beyond the paper).
//!
//! A value outside a task's declared range never reaches training (`agent::inputs`). Inside the
//! range one bad sensor sample can still be far from anything learning has seen: stored in the
//! replay buffer, it moves the model's and critic's input normalisers and dominates their
//! losses for as long as it stays there. The gate keeps such a transition out of training while
//! the episode goes on (the agent still acts on it and the emotion still feels it).
//!
//! **What "far" means.** A transition (x, u, r, x′) is kept out when both
//! 1. some value of x, x′ or r lies more than `z_max` deviations from the running mean of what
//!    the gate has seen (per component; [`RobustMoments`]), and
//! 2. the model, once fitted, did not expect it either: some component of x′ lies more than
//!    `z_max` deviations of the model's predictive spread plus its held-out residual from the
//!    model's prediction μ̂(x, u).
//!
//! Exploring reaches new values (a pole swung up for the first time is many deviations from
//! the hanging pole's statistics), but it reaches them continuously, and the model's one-step
//! prediction from the previous state is close: (1) holds, (2) does not, and the transition is
//! kept. A glitch is a jump that no dynamics explain: both hold. A surprise inside the known
//! values (a contact the model never saw) fails (1) and is kept: it is what the model should
//! learn. Before the first fit there is no model, so (1) alone decides, and only after
//! [`WARMUP`] samples.
//!
//! **Robust statistics.** Every value (kept or not) updates the running moments after being
//! clamped to 4 deviations: one outlier moves the mean by at most 4σ/window, while a lasting
//! change of regime widens the statistics within tens of samples, so the gate cannot lock out
//! a world that really changed.

use crate::persist::{Reader, Snapshot, Writer};
use crate::PersistError;

/// Samples before condition (1) applies.
pub const WARMUP: u64 = 100;
/// Samples the running moments average over, at most: a lasting change of regime is accepted
/// within about a fifth of this (one cart-pole episode).
pub const WINDOW: u64 = 1_000;
/// Samples before values are clamped (a variance of fewer is no measure of spread).
const CLAMP_AFTER: u64 = 10;
/// Values update the moments after being clamped to this many deviations.
const CLAMP: f64 = 4.0;

/// Running mean and variance of one component, exact while fewer than [`WINDOW`] samples have
/// been seen and exponential after, updated with values clamped to ±4 deviations.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RobustMoments {
    pub mean: f64,
    pub var: f64,
    pub count: u64,
}

impl RobustMoments {
    /// |value − mean| in deviations, with the deviation floored at `floor`.
    pub fn z(&self, value: f64, floor: f64) -> f64 {
        (value - self.mean).abs() / self.var.sqrt().max(floor)
    }

    pub fn update(&mut self, value: f64, floor: f64) {
        let mut u = value;
        if self.count >= CLAMP_AFTER {
            let s = self.var.sqrt().max(floor);
            u = u.clamp(self.mean - CLAMP * s, self.mean + CLAMP * s);
        }
        self.count += 1;
        let w = 1.0 / self.count.min(WINDOW) as f64;
        let d = u - self.mean;
        self.mean += w * d;
        self.var = (1.0 - w) * (self.var + w * d * d);
    }
}

/// The gate of one agent: moments of the n state components and the reward, and counts.
#[derive(Debug, Clone, PartialEq)]
pub struct OutlierGate {
    /// n state components, then the reward.
    moments: Vec<RobustMoments>,
    /// Deviation floors: a millionth of each component's declared range (the reward's: 1e-9).
    floors: Vec<f64>,
    /// Transitions kept out in the current episode and in all.
    pub kept_out_episode: u64,
    pub kept_out_total: u64,
    /// Transitions in the current episode and in all with an observation outside its declared
    /// range, kept out of training under `input_policy = warn` (`agent::inputs`).
    pub out_of_range_episode: u64,
    pub out_of_range_total: u64,
}

impl OutlierGate {
    /// A gate for states with the declared ranges [`lower`, `upper`].
    pub fn new(lower: &[f64], upper: &[f64]) -> Self {
        let mut floors: Vec<f64> = lower
            .iter()
            .zip(upper)
            .map(|(lo, hi)| ((hi - lo) * 1e-6).max(1e-12))
            .collect();
        floors.push(1e-9);
        OutlierGate {
            moments: vec![RobustMoments::default(); floors.len()],
            floors,
            kept_out_episode: 0,
            kept_out_total: 0,
            out_of_range_episode: 0,
            out_of_range_total: 0,
        }
    }

    /// Condition (1): the largest deviation of x, x′ (state components) and r from what the
    /// gate has seen; 0 during the warm-up.
    pub fn value_z(&self, x: &[f64], r: f64, next: &[f64]) -> f64 {
        let n = x.len();
        if self.moments[n].count < WARMUP {
            return 0.0;
        }
        let state = |v: &[f64]| {
            (0..n)
                .map(|i| self.moments[i].z(v[i], self.floors[i]))
                .fold(0.0, f64::max)
        };
        let reward = self.moments[n].z(r, self.floors[n]);
        state(x).max(state(next)).max(reward)
    }

    /// Update the moments with x′ and r (each state is the next state of one transition).
    pub fn update(&mut self, r: f64, next: &[f64]) {
        let n = next.len();
        for (i, &v) in next.iter().enumerate() {
            self.moments[i].update(v, self.floors[i]);
        }
        self.moments[n].update(r, self.floors[n]);
    }

    pub fn start_episode(&mut self) {
        self.kept_out_episode = 0;
        self.out_of_range_episode = 0;
    }

    pub fn count_kept_out(&mut self) {
        self.kept_out_episode += 1;
        self.kept_out_total += 1;
    }

    pub fn count_out_of_range(&mut self) {
        self.out_of_range_episode += 1;
        self.out_of_range_total += 1;
    }
}

/// Condition (2): the largest deviation of x′ from the model's prediction μ̂, against the
/// predictive variance plus the held-out residual variance.
pub fn prediction_z(pred_mean: &[f64], pred_var: &[f64], residual: &[f64], next: &[f64]) -> f64 {
    (0..next.len())
        .map(|i| {
            let s = (pred_var[i] + residual[i]).max(1e-300).sqrt();
            (next[i] - pred_mean[i]).abs() / s
        })
        .fold(0.0, f64::max)
}

impl Snapshot for OutlierGate {
    fn save(&self, w: &mut Writer) {
        w.u64(self.moments.len() as u64);
        for m in &self.moments {
            w.f64(m.mean);
            w.f64(m.var);
            w.u64(m.count);
        }
        w.u64(self.kept_out_episode);
        w.u64(self.kept_out_total);
        w.u64(self.out_of_range_episode);
        w.u64(self.out_of_range_total);
    }

    fn restore(&mut self, r: &mut Reader<'_>) -> Result<(), PersistError> {
        if r.usize()? != self.moments.len() {
            return Err(PersistError::Corrupt("outlier gate dimension".into()));
        }
        for m in &mut self.moments {
            m.mean = r.f64()?;
            m.var = r.f64()?;
            m.count = r.u64()?;
            if !(m.mean.is_finite() && m.var.is_finite() && m.var >= 0.0) {
                return Err(PersistError::Corrupt("outlier gate moments".into()));
            }
        }
        self.kept_out_episode = r.u64()?;
        self.kept_out_total = r.u64()?;
        self.out_of_range_episode = r.u64()?;
        self.out_of_range_total = r.u64()?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;

    #[test]
    fn moments_match_the_sample_statistics_of_a_calm_stream() {
        let mut rng = Rng::seed_from_u64(3);
        let mut m = RobustMoments::default();
        let xs: Vec<f64> = (0..5000).map(|_| 2.0 + 0.5 * rng.normal()).collect();
        for &x in &xs {
            m.update(x, 1e-12);
        }
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / xs.len() as f64;
        // Over the last WINDOW samples (exponential weights), with no value beyond 4σ to clamp
        // (one in 16 000): the sample statistics, within the sampling error of that window.
        let s = var.sqrt();
        assert!((m.mean - mean).abs() < 0.1 * s, "{} vs {mean}", m.mean);
        assert!((m.var - var).abs() < 0.15 * var, "{} vs {var}", m.var);
    }

    #[test]
    fn one_outlier_moves_the_moments_by_at_most_four_deviations_over_the_count() {
        let mut rng = Rng::seed_from_u64(4);
        let mut m = RobustMoments::default();
        for _ in 0..1000 {
            m.update(rng.normal(), 1e-12);
        }
        let before = m;
        m.update(1e30, 1e-12);
        let s = before.var.sqrt();
        assert!((m.mean - before.mean).abs() <= CLAMP * s / WINDOW as f64 + 1e-12);
        assert!(m.var < before.var * 1.02, "{} vs {}", m.var, before.var);
    }

    #[test]
    fn a_lasting_change_of_regime_is_accepted_within_one_episode() {
        let mut m = RobustMoments::default();
        let mut rng = Rng::seed_from_u64(5);
        for _ in 0..1000 {
            m.update(0.05 * rng.normal(), 1e-12);
        }
        // The pole swings up: values at 2.0, 40 deviations away, from now on.
        let first = m.z(2.0, 1e-12);
        assert!(first > 30.0, "{first}");
        let mut steps = 0;
        while m.z(2.0, 1e-12) > 10.0 {
            m.update(2.0 + 0.05 * rng.normal(), 1e-12);
            steps += 1;
        }
        println!("{steps} samples to accept the new regime");
        assert!(steps <= 250, "{steps} samples to accept the new regime");
    }

    #[test]
    fn value_z_waits_for_the_warmup_and_then_flags_a_jump() {
        let mut gate = OutlierGate::new(&[-10.0, -10.0], &[10.0, 10.0]);
        let mut rng = Rng::seed_from_u64(6);
        let mut x = vec![0.0, 0.0];
        for k in 0..WARMUP {
            let next = vec![rng.normal(), rng.normal()];
            assert_eq!(gate.value_z(&x, -1.0, &next), 0.0, "sample {k}");
            gate.update(-1.0 + 0.1 * rng.normal(), &next);
            x = next;
        }
        let calm = vec![0.5, -0.5];
        assert!(gate.value_z(&x, -1.0, &calm) < 4.0);
        let glitch = vec![0.5, 9.9];
        assert!(gate.value_z(&x, -1.0, &glitch) > 8.0);
        assert!(gate.value_z(&glitch, -1.0, &calm) > 8.0, "x is checked too");
    }

    #[test]
    fn prediction_z_is_the_largest_normalised_residual() {
        let z = prediction_z(&[0.0, 1.0], &[0.5, 1.0], &[0.5, 3.0], &[2.0, 1.0]);
        assert!((z - 2.0).abs() < 1e-12);
    }

    #[test]
    fn the_gate_saves_and_restores_exactly_and_refuses_another_size() {
        let mut gate = OutlierGate::new(&[-1.0; 3], &[1.0; 3]);
        let mut rng = Rng::seed_from_u64(7);
        for _ in 0..150 {
            gate.update(rng.normal(), &[rng.normal(), rng.normal(), rng.normal()]);
        }
        gate.count_kept_out();
        let mut w = Writer::new();
        gate.save(&mut w);
        let bytes = w.seal(b"LMBCGATE", 1);
        let mut back = OutlierGate::new(&[-1.0; 3], &[1.0; 3]);
        let mut r = Reader::open(&bytes, b"LMBCGATE", "gate", 1).unwrap();
        back.restore(&mut r).unwrap();
        assert_eq!(back, gate);
        let mut other = OutlierGate::new(&[-1.0; 2], &[1.0; 2]);
        let mut r = Reader::open(&bytes, b"LMBCGATE", "gate", 1).unwrap();
        assert!(other.restore(&mut r).is_err());
    }
}
