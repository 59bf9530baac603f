//! Training the ensemble on the NLL of eq (1):
//!
//!   L_n = 1/B Σ_b [ (μ_n − y)ᵀ Σ_n⁻¹ (μ_n − y) + log det Σ_n ],  Σ_n = diag(exp ℓ_n),
//!
//! in normalised units (y the z-scored state change). Each member gets its own minibatch order
//! (or bootstrap sample) from the seeded generator, so members see the data differently and
//! their disagreement measures what the data do not pin down. A held-out split picks, per
//! member, the weights of the epoch with the lowest held-out NLL.

use super::ensemble::{bounded_log_var, Ensemble};
use super::normalizer::Normalizer;
use super::replay::ReplayBuffer;
use super::Sampling;
use crate::error::{check_finite, DataError};
use crate::nn::{Network, Precision, Trainer32};
use crate::rng::Rng;
use serde::Serialize;

/// One line of training progress.
#[derive(Debug, Clone, Serialize)]
pub struct EpochStats {
    pub epoch: usize,
    /// Mean eq-(1) loss per transition over the epoch's minibatches, averaged over members.
    pub train_nll: f64,
    /// Eq-(1) loss per transition on the held-out split (NaN without one), averaged over members.
    pub holdout_nll: f64,
    /// Mean squared error of the members' means on the held-out split, normalised units.
    pub holdout_mse: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct TrainingSummary {
    pub n_train: usize,
    pub n_holdout: usize,
    pub epochs: Vec<EpochStats>,
    /// Per member, the epoch whose weights were kept (1-based; 0 = none held out, last kept).
    pub best_epoch: Vec<usize>,
}

/// Eq (1) for one member's batch; writes ∂L/∂outputs into `grad` and returns L.
fn nll_and_gradient(
    out: &[f64],
    targets: &[f64],
    dim: usize,
    bounds: [f64; 2],
    grad: &mut [f64],
) -> f64 {
    let batch = targets.len() / dim;
    let inv_b = 1.0 / batch as f64;
    let mut loss = 0.0;
    for s in 0..batch {
        let o = &out[s * 2 * dim..(s + 1) * 2 * dim];
        let y = &targets[s * dim..(s + 1) * dim];
        let g = &mut grad[s * 2 * dim..(s + 1) * 2 * dim];
        for k in 0..dim {
            let (lv, slope) = bounded_log_var(o[dim + k], bounds[0], bounds[1]);
            let inv_var = (-lv).exp();
            let err = o[k] - y[k];
            loss += err * err * inv_var + lv;
            g[k] = 2.0 * err * inv_var * inv_b;
            g[dim + k] = (1.0 - err * err * inv_var) * slope * inv_b;
        }
    }
    loss * inv_b
}

/// Eq (1) and the squared error of the mean, without gradients (for evaluation).
fn nll_and_mse(out: &[f64], targets: &[f64], dim: usize, bounds: [f64; 2]) -> (f64, f64) {
    let batch = targets.len() / dim;
    let (mut nll, mut se) = (0.0, 0.0);
    for s in 0..batch {
        for k in 0..dim {
            let (lv, _) = bounded_log_var(out[s * 2 * dim + dim + k], bounds[0], bounds[1]);
            let err = out[s * 2 * dim + k] - targets[s * dim + k];
            nll += err * err * (-lv).exp() + lv;
            se += err * err;
        }
    }
    (nll / batch as f64, se / (batch * dim) as f64)
}

impl Ensemble {
    /// Train every member for `config.training.epochs` epochs on all transitions in `data`,
    /// calling `progress` after each epoch. Normalisation statistics are refitted from `data`.
    pub fn train(
        &mut self,
        data: &ReplayBuffer,
        rng: &mut Rng,
        progress: &mut dyn FnMut(&EpochStats),
    ) -> Result<TrainingSummary, DataError> {
        self.train_in(Precision::F64, data, rng, progress)
    }

    /// [`Ensemble::train`] with the members' passes in `precision`: f64 through faer, or f32
    /// on the deterministic kernel with f64 master weights ([`crate::nn::train32`]).
    pub fn train_in(
        &mut self,
        precision: Precision,
        data: &ReplayBuffer,
        rng: &mut Rng,
        progress: &mut dyn FnMut(&EpochStats),
    ) -> Result<TrainingSummary, DataError> {
        let mut members = std::mem::take(&mut self.members);
        let summary = match precision {
            Precision::F64 => {
                let mut nets: Vec<&mut dyn Network> =
                    members.iter_mut().map(|m| m as &mut dyn Network).collect();
                self.train_on(&mut nets, data, rng, progress)
            }
            Precision::F32 => {
                let mut trainers: Vec<Trainer32<'_>> =
                    members.iter_mut().map(|m| m.f32_trainer()).collect();
                let mut nets: Vec<&mut dyn Network> =
                    trainers.iter_mut().map(|m| m as &mut dyn Network).collect();
                self.train_on(&mut nets, data, rng, progress)
            }
        };
        self.members = members;
        summary
    }

    /// [`Ensemble::train`] with the members' arithmetic done by `nets` (one per member, holding
    /// the members' parameters: a second backend, e.g. libtorch). The caller copies the trained
    /// parameters back ([`Ensemble::member_mut`]); normalisers are refitted here as in `train`.
    pub fn train_on(
        &mut self,
        nets: &mut [&mut dyn Network],
        data: &ReplayBuffer,
        rng: &mut Rng,
        progress: &mut dyn FnMut(&EpochStats),
    ) -> Result<TrainingSummary, DataError> {
        let (d, a) = (self.state_dim, self.action_dim);
        if nets.len() != self.config.members {
            return Err(DataError::Dimension {
                what: "networks to train the ensemble on",
                expected: self.config.members,
                got: nets.len(),
            });
        }
        if data.state_dim() != d || data.action_dim() != a {
            return Err(DataError::Dimension {
                what: "replay buffer state+action",
                expected: d + a,
                got: data.state_dim() + data.action_dim(),
            });
        }
        let n = data.len();
        if n < 2 {
            return Err(DataError::Insufficient(format!(
                "need at least 2 transitions to train, have {n}"
            )));
        }
        let n_in = d + a;
        let mut raw_in = Vec::with_capacity(n * n_in);
        let mut raw_out = Vec::with_capacity(n * d);
        for t in data.iter() {
            raw_in.extend_from_slice(t.state);
            raw_in.extend_from_slice(t.action);
            raw_out.extend(t.next_state.iter().zip(t.state).map(|(x1, x0)| x1 - x0));
        }
        check_finite("training inputs", &raw_in)?;
        check_finite("training targets", &raw_out)?;
        self.touch();
        self.input_norm = Normalizer::fit(&raw_in, n_in);
        self.output_norm = Normalizer::fit(&raw_out, d);
        let mut inputs = vec![0.0; n * n_in];
        let mut targets = vec![0.0; n * d];
        for s in 0..n {
            self.input_norm.encode_into(
                &raw_in[s * n_in..(s + 1) * n_in],
                &mut inputs[s * n_in..(s + 1) * n_in],
            );
            self.output_norm.encode_into(
                &raw_out[s * d..(s + 1) * d],
                &mut targets[s * d..(s + 1) * d],
            );
        }

        let cfg = self.config.training.clone();
        let bounds = self.config.log_var_bounds;
        let mut order: Vec<usize> = (0..n).collect();
        rng.shuffle(&mut order);
        let n_holdout = ((n as f64 * cfg.holdout_fraction).round() as usize).min(n - 1);
        let (holdout, train) = order.split_at(n_holdout);
        let (holdout, train) = (holdout.to_vec(), train.to_vec());
        let gather = |idx: &[usize], src: &[f64], width: usize, dst: &mut Vec<f64>| {
            dst.clear();
            for &i in idx {
                dst.extend_from_slice(&src[i * width..(i + 1) * width]);
            }
        };
        let (mut hx, mut hy) = (Vec::new(), Vec::new());
        gather(&holdout, &inputs, n_in, &mut hx);
        gather(&holdout, &targets, d, &mut hy);

        let n_members = nets.len();
        let batch = cfg.batch_size.min(train.len());
        let mut member_order: Vec<Vec<usize>> = vec![train.clone(); n_members];
        let mut member_rng: Vec<Rng> = (0..n_members).map(|_| rng.fork()).collect();
        let (mut bx, mut by) = (
            Vec::with_capacity(batch * n_in),
            Vec::with_capacity(batch * d),
        );
        let mut hout = vec![0.0; n_holdout * 2 * d];
        let mut best: Vec<(f64, usize, Vec<f64>)> = nets
            .iter()
            .map(|m| (f64::INFINITY, 0, m.parameters().to_vec()))
            .collect();
        let mut epochs = Vec::with_capacity(cfg.epochs);
        for epoch in 1..=cfg.epochs {
            for (order, r) in member_order.iter_mut().zip(&mut member_rng) {
                match cfg.sampling {
                    Sampling::Shuffle => r.shuffle(order),
                    Sampling::Bootstrap => {
                        for slot in order.iter_mut() {
                            *slot = train[r.below(train.len())];
                        }
                    }
                }
            }
            let mut train_loss = 0.0;
            let mut n_batches = 0;
            for start in (0..train.len()).step_by(batch) {
                let end = (start + batch).min(train.len());
                if end - start < batch && start > 0 {
                    break; // drop the ragged last batch so every step sees `batch` samples
                }
                for (member, order) in nets.iter_mut().zip(&member_order) {
                    gather(&order[start..end], &inputs, n_in, &mut bx);
                    gather(&order[start..end], &targets, d, &mut by);
                    train_loss += member.train_step(&bx, end - start, &mut |out, grad| {
                        nll_and_gradient(out, &by, d, bounds, grad)
                    });
                }
                n_batches += 1;
            }
            let (mut h_nll, mut h_mse) = (f64::NAN, f64::NAN);
            if n_holdout > 0 {
                (h_nll, h_mse) = (0.0, 0.0);
                for (member, best) in nets.iter_mut().zip(&mut best) {
                    // In chunks of a training batch, so that the workspaces never grow to the
                    // held-out set's size (the outputs are the same bits: each column of the
                    // products is computed alike whatever the number of columns).
                    for start in (0..n_holdout).step_by(batch) {
                        let end = (start + batch).min(n_holdout);
                        member.forward(
                            &hx[start * n_in..end * n_in],
                            end - start,
                            &mut hout[start * 2 * d..end * 2 * d],
                        );
                    }
                    let (nll, mse) = nll_and_mse(&hout, &hy, d, bounds);
                    h_nll += nll / n_members as f64;
                    h_mse += mse / n_members as f64;
                    if nll < best.0 {
                        *best = (nll, epoch, member.parameters().to_vec());
                    }
                }
            }
            let stats = EpochStats {
                epoch,
                train_nll: train_loss / (n_batches * n_members).max(1) as f64,
                holdout_nll: h_nll,
                holdout_mse: h_mse,
            };
            progress(&stats);
            epochs.push(stats);
        }
        let best_epoch = if n_holdout > 0 {
            for (member, (_, _, params)) in nets.iter_mut().zip(&best) {
                member.set_parameters(params);
            }
            self.residual_var = Some(self.holdout_residual(nets, &hx, &hy, batch));
            best.iter().map(|b| b.1).collect()
        } else {
            vec![0; n_members]
        };
        Ok(TrainingSummary {
            n_train: train.len(),
            n_holdout,
            epochs,
            best_epoch,
        })
    }
}

impl Ensemble {
    /// Per dimension, the mean squared error of the ensemble mean μ̄ (eq 2 from a known state)
    /// on the held-out transitions, in physical units: how far off the fitted model usually is.
    /// The emotion's SPE measures a transition against it.
    fn holdout_residual(
        &self,
        nets: &mut [&mut dyn Network],
        hx: &[f64],
        hy: &[f64],
        chunk: usize,
    ) -> Vec<f64> {
        let d = self.state_dim;
        let n_in = d + self.action_dim;
        let n = hy.len() / d;
        let mut mean = vec![0.0; n * d];
        let mut out = vec![0.0; chunk.max(1) * 2 * d];
        let inv = 1.0 / nets.len() as f64;
        for member in nets.iter_mut() {
            for start in (0..n).step_by(chunk.max(1)) {
                let end = (start + chunk).min(n);
                let o = &mut out[..(end - start) * 2 * d];
                member.forward(&hx[start * n_in..end * n_in], end - start, o);
                for s in start..end {
                    for k in 0..d {
                        mean[s * d + k] += inv * o[(s - start) * 2 * d + k];
                    }
                }
            }
        }
        let mut residual = vec![0.0; d];
        for s in 0..n {
            for k in 0..d {
                let e = self.output_norm.std[k] * (mean[s * d + k] - hy[s * d + k]);
                residual[k] += e * e / n as f64;
            }
        }
        residual
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nll_gradient_matches_finite_differences() {
        let dim = 2;
        let out = vec![0.3, -0.7, 0.2, -1.5, -0.1, 0.4, 3.0, -6.0];
        let y = vec![0.1, 0.2, -0.3, 0.5];
        let bounds = [-5.0, 1.0];
        let mut g = vec![0.0; out.len()];
        nll_and_gradient(&out, &y, dim, bounds, &mut g);
        let mut scratch = vec![0.0; out.len()];
        for i in 0..out.len() {
            let h = 1e-6;
            let (mut p, mut m) = (out.clone(), out.clone());
            p[i] += h;
            m[i] -= h;
            let fd = (nll_and_gradient(&p, &y, dim, bounds, &mut scratch)
                - nll_and_gradient(&m, &y, dim, bounds, &mut scratch))
                / (2.0 * h);
            assert!(
                (fd - g[i]).abs() < 1e-7 * (1.0 + fd.abs()),
                "output {i}: {fd} vs {}",
                g[i]
            );
        }
    }

    #[test]
    fn bounded_log_var_stays_inside_and_is_identity_in_the_middle() {
        // The clamp is soft: the upper bound can be exceeded by at most ln(1 + e^-(hi-lo)).
        let overshoot = (-(0.5f64 + 10.0)).exp().ln_1p();
        for raw in [-1e3, -20.0, -3.0, 0.0, 0.5, 20.0, 1e3] {
            let (v, s) = bounded_log_var(raw, -10.0, 0.5);
            assert!(
                v >= -10.0 && v <= 0.5 + overshoot + 1e-12 && (0.0..=1.0).contains(&s),
                "{raw} -> {v}, {s}"
            );
        }
        let (v, s) = bounded_log_var(-4.0, -10.0, 0.5);
        assert!((v + 4.0).abs() < 0.02 && s > 0.97, "{v} {s}");
    }
}
