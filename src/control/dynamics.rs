//! What the planner needs from a model: a deterministic step and its Jacobians. The learned
//! ensemble provides it through its mean μ̄ (eq 2 from a known state); tests plug in linear
//! systems and the true cart-pole equations.

use crate::dynamics::Ensemble;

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
