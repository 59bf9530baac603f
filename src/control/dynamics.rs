//! What the planner needs from a model: a deterministic step and its Jacobians. The learned
//! ensemble provides it through its mean μ̄ (eq 2 from a known state); tests plug in linear
//! systems and the true cart-pole equations.

use crate::dynamics::{Ensemble, PlanningEnsemble};

pub trait Dynamics {
    fn state_dim(&self) -> usize;
    fn action_dim(&self) -> usize;
    /// x′ = f(x, u).
    fn step(&mut self, x: &[f64], u: &[f64], next: &mut [f64]);
    /// x′ and the Jacobians f_x (n × n) and f_u (n × m), column-major, at `steps` points
    /// (sample after sample in every buffer).
    fn linearize(
        &mut self,
        xs: &[f64],
        us: &[f64],
        steps: usize,
        next: &mut [f64],
        fx: &mut [f64],
        fu: &mut [f64],
    );
    /// x′ = f(x, u) for `batch` independent states (sample after sample): the candidates of a
    /// line search side by side. Each result equals what `step` gives for that state alone.
    fn step_batch(&mut self, xs: &[f64], us: &[f64], batch: usize, next: &mut [f64]) {
        let (n, m) = (self.state_dim(), self.action_dim());
        for s in 0..batch {
            self.step(
                &xs[s * n..(s + 1) * n],
                &us[s * m..(s + 1) * m],
                &mut next[s * n..(s + 1) * n],
            );
        }
    }
    /// Roll `us` (h controls) out from xs[0..n] into xs (h + 1 states) and linearise along
    /// the way: fx, fu at (x_k, u_k) for k < h. Models that compute the Jacobian in the same
    /// pass as the prediction override this; the states equal those of `step`.
    /// `next` is scratch of h · n values.
    fn rollout_linearize(
        &mut self,
        us: &[f64],
        h: usize,
        xs: &mut [f64],
        next: &mut [f64],
        fx: &mut [f64],
        fu: &mut [f64],
    ) {
        let (n, m) = (self.state_dim(), self.action_dim());
        for k in 0..h {
            let (done, rest) = xs.split_at_mut((k + 1) * n);
            self.step(&done[k * n..], &us[k * m..(k + 1) * m], &mut rest[..n]);
        }
        self.linearize(&xs[..h * n], &us[..h * m], h, next, fx, fu);
    }
}

/// The planner's f32 copy of μ̄ (built from the ensemble after each fit).
impl Dynamics for PlanningEnsemble {
    fn state_dim(&self) -> usize {
        PlanningEnsemble::state_dim(self)
    }
    fn action_dim(&self) -> usize {
        PlanningEnsemble::action_dim(self)
    }
    fn step(&mut self, x: &[f64], u: &[f64], next: &mut [f64]) {
        self.step_batch(x, u, 1, next)
    }
    fn step_batch(&mut self, xs: &[f64], us: &[f64], batch: usize, next: &mut [f64]) {
        PlanningEnsemble::step_batch(self, xs, us, batch, next)
    }
    fn linearize(
        &mut self,
        xs: &[f64],
        us: &[f64],
        steps: usize,
        next: &mut [f64],
        fx: &mut [f64],
        fu: &mut [f64],
    ) {
        let (n, m) = (self.state_dim(), self.action_dim());
        for s in 0..steps {
            self.step_with_jacobian(
                &xs[s * n..(s + 1) * n],
                &us[s * m..(s + 1) * m],
                &mut next[s * n..(s + 1) * n],
                &mut fx[s * n * n..(s + 1) * n * n],
                &mut fu[s * n * m..(s + 1) * n * m],
            );
        }
    }
    fn rollout_linearize(
        &mut self,
        us: &[f64],
        h: usize,
        xs: &mut [f64],
        _next: &mut [f64],
        fx: &mut [f64],
        fu: &mut [f64],
    ) {
        let (n, m) = (self.state_dim(), self.action_dim());
        for k in 0..h {
            let (done, rest) = xs.split_at_mut((k + 1) * n);
            self.step_with_jacobian(
                &done[k * n..],
                &us[k * m..(k + 1) * m],
                &mut rest[..n],
                &mut fx[k * n * n..(k + 1) * n * n],
                &mut fu[k * n * m..(k + 1) * n * m],
            );
        }
    }
}

/// The learned model's mean, μ̄(x, u) = 1/N Σ_n μ_n(x, u).
impl Dynamics for Ensemble {
    fn state_dim(&self) -> usize {
        Ensemble::state_dim(self)
    }
    fn action_dim(&self) -> usize {
        Ensemble::action_dim(self)
    }
    fn step(&mut self, x: &[f64], u: &[f64], next: &mut [f64]) {
        self.mean_next(x, u, next)
    }
    fn linearize(
        &mut self,
        xs: &[f64],
        us: &[f64],
        steps: usize,
        next: &mut [f64],
        fx: &mut [f64],
        fu: &mut [f64],
    ) {
        self.mean_jacobians(xs, us, steps, next, fx, fu)
    }
}

/// x′ = A x + B u (column-major A: n × n, B: n × m).
#[derive(Debug, Clone)]
pub struct LinearDynamics {
    pub a: Vec<f64>,
    pub b: Vec<f64>,
    pub n: usize,
    pub m: usize,
}

impl Dynamics for LinearDynamics {
    fn state_dim(&self) -> usize {
        self.n
    }
    fn action_dim(&self) -> usize {
        self.m
    }
    fn step(&mut self, x: &[f64], u: &[f64], next: &mut [f64]) {
        let (n, m) = (self.n, self.m);
        for i in 0..n {
            next[i] = (0..n).map(|j| self.a[j * n + i] * x[j]).sum::<f64>()
                + (0..m).map(|j| self.b[j * n + i] * u[j]).sum::<f64>();
        }
    }
    fn linearize(
        &mut self,
        xs: &[f64],
        us: &[f64],
        steps: usize,
        next: &mut [f64],
        fx: &mut [f64],
        fu: &mut [f64],
    ) {
        let (n, m) = (self.n, self.m);
        for s in 0..steps {
            let mut out = vec![0.0; n];
            self.step(&xs[s * n..(s + 1) * n], &us[s * m..(s + 1) * m], &mut out);
            next[s * n..(s + 1) * n].copy_from_slice(&out);
            fx[s * n * n..(s + 1) * n * n].copy_from_slice(&self.a);
            fu[s * n * m..(s + 1) * n * m].copy_from_slice(&self.b);
        }
    }
}
