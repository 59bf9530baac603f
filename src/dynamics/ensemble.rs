//! The probabilistic ensemble dynamics model F (paper §III-A, eqs 1–2).
//!
//! N member networks share one architecture. Member n maps the normalised input (x, u) to the
//! normalised state change: 2·D outputs, the mean μ̂ and a raw log-variance that a soft clamp
//! bounds to `log_var_bounds`. In physical units member n predicts
//!
//!   x′ ~ N(x + m_Δ + s_Δ ⊙ μ̂,  diag(s_Δ² ⊙ exp(ℓ)))
//!
//! where (m_Δ, s_Δ) normalise Δx. The aleatoric noise is the members' variance; the
//! disagreement between members is the epistemic part that eq (2) folds in.

use super::config::EnsembleConfig;
use super::moment_matching::moment_match;
use super::normalizer::Normalizer;
use super::planning::{PlanningEnsemble, Source};
use crate::error::{check_finite, check_len, DataError};
use crate::nn::{AdamConfig, MlpSpec, NativeNetwork, Network};
use crate::rng::Rng;

/// PETS' soft clamp of the log-variance into [lo, hi], and its derivative.
#[inline]
pub(crate) fn bounded_log_var(raw: f64, lo: f64, hi: f64) -> (f64, f64) {
    let softplus = |z: f64| z.max(0.0) + (-z.abs()).exp().ln_1p();
    let sigmoid = |z: f64| 1.0 / (1.0 + (-z).exp());
    let upper = hi - softplus(hi - raw);
    let value = lo + softplus(upper - lo);
    let slope = sigmoid(hi - raw) * sigmoid(upper - lo);
    (value, slope)
}

#[derive(Debug, Clone)]
pub struct Ensemble {
    pub(super) config: EnsembleConfig,
    pub(super) state_dim: usize,
    pub(super) action_dim: usize,
    pub(super) members: Vec<NativeNetwork>,
    pub(super) input_norm: Normalizer,
    pub(super) output_norm: Normalizer,
    scratch: Scratch,
    /// Bumped by everything that changes parameters or normalisers, so that derived copies
    /// (the planner's f32 model) know when to rebuild.
    version: u64,
    planning: PlanningEnsemble,
    /// Per dimension, the held-out mean squared error of μ̄ after the last fit (None before
    /// one): the residual noise level the emotion's SPE is measured against.
    pub(super) residual_var: Option<Vec<f64>>,
}

/// Buffers reused across calls so that prediction and propagation allocate nothing once warm.
#[derive(Debug, Clone, Default)]
struct Scratch {
    inputs: Vec<f64>,
    outputs: Vec<f64>,
    jac: Vec<f64>,
    particles: Vec<f64>,
    actions: Vec<f64>,
    means: Vec<f64>,
    vars: Vec<f64>,
}

impl Ensemble {
    pub fn new(config: EnsembleConfig, state_dim: usize, action_dim: usize, rng: &mut Rng) -> Self {
        let mut sizes = vec![state_dim + action_dim];
        sizes.extend_from_slice(&config.hidden);
        sizes.push(2 * state_dim);
        let spec = MlpSpec::new(sizes, config.activation);
        let adam = AdamConfig {
            weight_decay: config.training.weight_decay,
            ..AdamConfig::with_learning_rate(config.training.learning_rate)
        };
        let members = (0..config.members)
            .map(|_| NativeNetwork::new(spec.clone(), adam, &mut rng.fork()))
            .collect();
        Ensemble {
            config,
            state_dim,
            action_dim,
            members,
            input_norm: Normalizer::identity(state_dim + action_dim),
            output_norm: Normalizer::identity(state_dim),
            scratch: Scratch::default(),
            version: 0,
            planning: PlanningEnsemble::default(),
            residual_var: None,
        }
    }

    /// What training needs of this ensemble — parameters, optimiser state, normalisers, residual
    /// — without its buffers and planning copy (a background learning's copy, made in the
    /// caller's thread).
    pub fn training_copy(&self) -> Self {
        Ensemble {
            config: self.config.clone(),
            state_dim: self.state_dim,
            action_dim: self.action_dim,
            members: self
                .members
                .iter()
                .map(NativeNetwork::without_buffers)
                .collect(),
            input_norm: self.input_norm.clone(),
            output_norm: self.output_norm.clone(),
            scratch: Scratch::default(),
            version: self.version,
            planning: PlanningEnsemble::default(),
            residual_var: self.residual_var.clone(),
        }
    }

    /// [`Ensemble::training_copy`] into this ensemble's allocations (a background learning's
    /// reused copy: no page faults in the caller's thread).
    pub fn copy_training_state_from(&mut self, other: &Ensemble) {
        if self.members.len() != other.members.len()
            || (self.state_dim, self.action_dim) != (other.state_dim, other.action_dim)
        {
            *self = other.training_copy();
            return;
        }
        self.config.clone_from(&other.config);
        for (mine, theirs) in self.members.iter_mut().zip(&other.members) {
            mine.copy_state_from(theirs);
        }
        self.input_norm.clone_from(&other.input_norm);
        self.output_norm.clone_from(&other.output_norm);
        self.residual_var.clone_from(&other.residual_var);
        self.version = other.version;
        self.planning.invalidate();
    }

    /// The held-out residual variance of μ̄ per dimension after the last fit (None before one).
    pub fn residual_variance(&self) -> Option<&[f64]> {
        self.residual_var.as_deref()
    }

    /// Changes with every change of the parameters or normalisers.
    pub fn version(&self) -> u64 {
        self.version
    }

    pub(super) fn touch(&mut self) {
        self.version += 1;
    }

    /// The planner's f32 copy of μ̄ ([`PlanningEnsemble`]), rebuilt first if the ensemble
    /// changed since it was last built.
    pub fn planning_model(&mut self) -> &mut PlanningEnsemble {
        if !self.planning.is_current(self.version) {
            self.planning.rebuild(&Source {
                version: self.version,
                state_dim: self.state_dim,
                action_dim: self.action_dim,
                members: &self.members,
                input_norm: &self.input_norm,
                output_norm: &self.output_norm,
            });
        }
        &mut self.planning
    }

    pub fn config(&self) -> &EnsembleConfig {
        &self.config
    }
    /// Epochs of the next `train` calls (the learning loop trains a little every episode).
    pub fn set_epochs(&mut self, epochs: usize) {
        self.config.training.epochs = epochs.max(1);
    }
    pub fn state_dim(&self) -> usize {
        self.state_dim
    }
    pub fn action_dim(&self) -> usize {
        self.action_dim
    }
    pub fn n_members(&self) -> usize {
        self.members.len()
    }
    pub fn member_spec(&self) -> &MlpSpec {
        self.members[0].spec()
    }
    /// The input (x, u) and output (Δx) normalisation the members see (for second backends and
    /// cross-checks that rebuild μ̄ from the members).
    pub fn normalizers(&self) -> (&Normalizer, &Normalizer) {
        (&self.input_norm, &self.output_norm)
    }

    /// Member n's network (parameters and Adam state).
    pub fn member(&self, n: usize) -> &NativeNetwork {
        &self.members[n]
    }

    /// Member n's network, to take back what a second backend trained.
    pub fn member_mut(&mut self, n: usize) -> &mut NativeNetwork {
        self.touch();
        &mut self.members[n]
    }

    /// All member parameters, member after member (the format of [`crate::nn::mlp`]).
    pub fn member_parameters(&self, n: usize) -> &[f64] {
        self.members[n].parameters()
    }

    fn encode_batch(&mut self, states: &[f64], actions: &[f64], batch: usize) {
        let (d, a) = (self.state_dim, self.action_dim);
        let n_in = d + a;
        self.scratch.inputs.resize(n_in * batch, 0.0);
        for s in 0..batch {
            let row = &mut self.scratch.inputs[s * n_in..(s + 1) * n_in];
            row[..d].copy_from_slice(&states[s * d..(s + 1) * d]);
            row[d..].copy_from_slice(&actions[s * a..(s + 1) * a]);
            for k in 0..n_in {
                row[k] = (row[k] - self.input_norm.mean[k]) / self.input_norm.std[k];
            }
        }
    }

    /// Member n's Gaussian prediction of x′ for a batch, in physical units.
    pub fn predict_member(
        &mut self,
        n: usize,
        states: &[f64],
        actions: &[f64],
        batch: usize,
        mean: &mut [f64],
        var: &mut [f64],
    ) {
        let d = self.state_dim;
        self.encode_batch(states, actions, batch);
        self.scratch.outputs.resize(2 * d * batch, 0.0);
        self.members[n].forward(&self.scratch.inputs, batch, &mut self.scratch.outputs);
        let [lo, hi] = self.config.log_var_bounds;
        for s in 0..batch {
            let out = &self.scratch.outputs[s * 2 * d..(s + 1) * 2 * d];
            for k in 0..d {
                let (m, sd) = (self.output_norm.mean[k], self.output_norm.std[k]);
                mean[s * d + k] = states[s * d + k] + m + sd * out[k];
                let (lv, _) = bounded_log_var(out[d + k], lo, hi);
                var[s * d + k] = sd * sd * lv.exp();
            }
        }
    }

    /// Eq (2) for a known state: every member predicts from (x, u) and the N Gaussians are
    /// moment-matched. Returns μ̄ and σ̄² of x′.
    pub fn predict(&mut self, x: &[f64], u: &[f64], mean: &mut [f64], var: &mut [f64]) {
        let d = self.state_dim;
        let n = self.members.len();
        let mut means = std::mem::take(&mut self.scratch.means);
        let mut vars = std::mem::take(&mut self.scratch.vars);
        means.resize(n * d, 0.0);
        vars.resize(n * d, 0.0);
        for m in 0..n {
            self.predict_member(
                m,
                x,
                u,
                1,
                &mut means[m * d..(m + 1) * d],
                &mut vars[m * d..(m + 1) * d],
            );
        }
        moment_match(&means, &vars, d, mean, var);
        self.scratch.means = means;
        self.scratch.vars = vars;
    }

    /// Eq (2) for an uncertain state p(x) = N(μ, diag σ²): M particles per member are drawn
    /// from p(x), member n predicts for its M particles, and all N·M Gaussians are
    /// moment-matched into (μ̄, σ̄²).
    pub fn propagate(
        &mut self,
        mu: &[f64],
        var: &[f64],
        u: &[f64],
        rng: &mut Rng,
        mean_out: &mut [f64],
        var_out: &mut [f64],
    ) {
        let (d, a) = (self.state_dim, self.action_dim);
        let m = self.config.particles;
        let n = self.members.len();
        let mut particles = std::mem::take(&mut self.scratch.particles);
        let mut actions = std::mem::take(&mut self.scratch.actions);
        let mut means = std::mem::take(&mut self.scratch.means);
        let mut vars = std::mem::take(&mut self.scratch.vars);
        particles.resize(m * d, 0.0);
        actions.resize(m * a, 0.0);
        means.resize(n * m * d, 0.0);
        vars.resize(n * m * d, 0.0);
        for s in 0..m {
            actions[s * a..(s + 1) * a].copy_from_slice(u);
        }
        for member in 0..n {
            for s in 0..m {
                for k in 0..d {
                    particles[s * d + k] = mu[k] + var[k].sqrt() * rng.normal();
                }
            }
            let block = member * m * d..(member + 1) * m * d;
            self.predict_member(
                member,
                &particles,
                &actions,
                m,
                &mut means[block.clone()],
                &mut vars[block],
            );
        }
        moment_match(&means, &vars, d, mean_out, var_out);
        self.scratch.particles = particles;
        self.scratch.actions = actions;
        self.scratch.means = means;
        self.scratch.vars = vars;
    }

    /// x̃′ ~ N(μ̄, diag σ̄²): the sampled prediction of the paper (after eq 2).
    pub fn sample(mean: &[f64], var: &[f64], rng: &mut Rng, out: &mut [f64]) {
        for k in 0..mean.len() {
            out[k] = mean[k] + var[k].sqrt() * rng.normal();
        }
    }

    /// The ensemble mean μ̄(x, u) = 1/N Σ_n μ_n(x, u) and its exact Jacobians
    /// f_x = ∂μ̄/∂x (D × D) and f_u = ∂μ̄/∂u (D × A), both column-major. Through the
    /// normalisation: ∂μ̄/∂(x,u) = [I 0] + diag(s_Δ) · (1/N Σ_n J_n) · diag(1/s_in).
    pub fn mean_jacobian(
        &mut self,
        x: &[f64],
        u: &[f64],
        next: &mut [f64],
        fx: &mut [f64],
        fu: &mut [f64],
    ) {
        self.mean_jacobians(x, u, 1, next, fx, fu)
    }

    /// [`Ensemble::mean_jacobian`] at `batch` points at once (one matrix product per layer and
    /// member for all of them): the linearisation of a whole planned trajectory.
    pub fn mean_jacobians(
        &mut self,
        xs: &[f64],
        us: &[f64],
        batch: usize,
        next: &mut [f64],
        fx: &mut [f64],
        fu: &mut [f64],
    ) {
        let (d, a) = (self.state_dim, self.action_dim);
        let n_in = d + a;
        let n_out = 2 * d;
        let n = self.members.len() as f64;
        self.encode_batch(xs, us, batch);
        self.scratch.jac.resize(n_out * n_in * batch, 0.0);
        self.scratch.outputs.resize(n_out * batch, 0.0);
        next[..d * batch].fill(0.0);
        fx[..d * d * batch].fill(0.0);
        fu[..d * a * batch].fill(0.0);
        for member in &mut self.members {
            member.input_jacobian(
                &self.scratch.inputs,
                batch,
                &mut self.scratch.outputs,
                &mut self.scratch.jac,
            );
            for s in 0..batch {
                let jac = &self.scratch.jac[s * n_out * n_in..(s + 1) * n_out * n_in];
                let (fx, fu) = (
                    &mut fx[s * d * d..(s + 1) * d * d],
                    &mut fu[s * d * a..(s + 1) * d * a],
                );
                for i in 0..d {
                    next[s * d + i] += self.scratch.outputs[s * n_out + i] / n;
                    for j in 0..d {
                        fx[j * d + i] += jac[j * n_out + i] / n;
                    }
                    for j in 0..a {
                        fu[j * d + i] += jac[(d + j) * n_out + i] / n;
                    }
                }
            }
        }
        for s in 0..batch {
            let (fx, fu) = (
                &mut fx[s * d * d..(s + 1) * d * d],
                &mut fu[s * d * a..(s + 1) * d * a],
            );
            for i in 0..d {
                let sd = self.output_norm.std[i];
                next[s * d + i] = xs[s * d + i] + self.output_norm.mean[i] + sd * next[s * d + i];
                for j in 0..d {
                    fx[j * d + i] = fx[j * d + i] * sd / self.input_norm.std[j]
                        + if i == j { 1.0 } else { 0.0 };
                }
                for j in 0..a {
                    fu[j * d + i] *= sd / self.input_norm.std[d + j];
                }
            }
        }
    }

    /// The ensemble mean μ̄(x, u) alone (what the planner rolls out).
    pub fn mean_next(&mut self, x: &[f64], u: &[f64], next: &mut [f64]) {
        let d = self.state_dim;
        self.encode_batch(x, u, 1);
        self.scratch.outputs.resize(2 * d, 0.0);
        let n = self.members.len() as f64;
        next[..d].fill(0.0);
        for member in &mut self.members {
            member.forward(&self.scratch.inputs, 1, &mut self.scratch.outputs);
            for i in 0..d {
                next[i] += self.scratch.outputs[i] / n;
            }
        }
        for i in 0..d {
            next[i] = x[i] + self.output_norm.mean[i] + self.output_norm.std[i] * next[i];
        }
    }

    /// Check a state/action pair before it reaches the networks.
    pub fn check_input(&self, x: &[f64], u: &[f64]) -> Result<(), DataError> {
        check_len("model state", x, self.state_dim)?;
        check_len("model action", u, self.action_dim)?;
        check_finite("model state", x)?;
        check_finite("model action", u)
    }
}

impl crate::persist::Snapshot for Ensemble {
    fn save(&self, w: &mut crate::persist::Writer) {
        w.u64(self.members.len() as u64);
        for m in &self.members {
            m.save(w);
        }
        self.input_norm.save(w);
        self.output_norm.save(w);
        w.bool(self.residual_var.is_some());
        if let Some(r) = &self.residual_var {
            w.f64s(r);
        }
    }
    fn restore(
        &mut self,
        r: &mut crate::persist::Reader<'_>,
    ) -> Result<(), crate::error::PersistError> {
        if r.usize()? != self.members.len() {
            return Err(crate::error::PersistError::Corrupt(
                "ensemble member count".into(),
            ));
        }
        self.touch();
        for m in &mut self.members {
            m.restore(r)?;
        }
        self.input_norm.restore(r)?;
        self.output_norm.restore(r)?;
        self.residual_var = if r.bool()? {
            let mut v = vec![0.0; self.state_dim];
            r.f64s_into("model residual variance", &mut v)?;
            Some(v)
        } else {
            None
        };
        Ok(())
    }
}
