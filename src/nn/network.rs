//! The network interface that the learners use, small enough for a second backend (libtorch
//! through tch) to implement: forward, a training step on a caller-supplied loss, input
//! derivatives, and the parameters in and out in the format documented in [`super::mlp`].

use super::adam::{Adam, AdamConfig};
use super::mlp::{Mlp, MlpSpec, MlpWorkspace};
use super::workspace32::Workspace32;
use crate::rng::Rng;

pub trait Network {
    fn spec(&self) -> &MlpSpec;
    /// Batched inference: `y` receives `n_out · batch` values.
    fn forward(&mut self, x: &[f64], batch: usize, y: &mut [f64]);
    /// One optimiser step. `loss` gets the batch outputs and fills ∂L/∂outputs; it returns L.
    fn train_step(
        &mut self,
        x: &[f64],
        batch: usize,
        loss: &mut dyn FnMut(&[f64], &mut [f64]) -> f64,
    ) -> f64;
    /// Batched input Jacobians (see [`Mlp::input_jacobian`] for the layout).
    fn input_jacobian(&mut self, x: &[f64], batch: usize, y: &mut [f64], jac: &mut [f64]);
    /// Scalar-output networks only: value, ∇ₓ and ∇²ₓ at one input.
    fn input_gradient_hessian(&mut self, x: &[f64], grad: &mut [f64], hess: &mut [f64]) -> f64;
    /// Value, the full ∇ₓ, and the Hessian of the inputs x[first..] only ((n − first)²).
    fn input_gradient_hessian_from(
        &mut self,
        x: &[f64],
        first: usize,
        grad: &mut [f64],
        hess: &mut [f64],
    ) -> f64 {
        let n = x.len();
        let k = n - first;
        let mut full = vec![0.0; n * n];
        let y = self.input_gradient_hessian(x, grad, &mut full);
        for j in 0..k {
            for i in 0..k {
                hess[j * k + i] = full[(first + j) * n + first + i];
            }
        }
        y
    }
    fn parameters(&self) -> &[f64];
    fn set_parameters(&mut self, params: &[f64]);
}

/// The native backend: an [`Mlp`], its workspace and its Adam state.
#[derive(Debug, Clone)]
pub struct NativeNetwork {
    pub mlp: Mlp,
    pub adam: Adam,
    ws: MlpWorkspace,
    grad: Vec<f64>,
    d_out: Vec<f64>,
    /// The f32 copy and buffers of [`super::train32::Trainer32`] (not part of the saved state).
    ws32: Workspace32,
}

impl NativeNetwork {
    pub fn new(spec: MlpSpec, adam: AdamConfig, rng: &mut Rng) -> Self {
        let mlp = Mlp::new(spec, rng);
        Self::from_mlp(mlp, adam)
    }

    pub fn from_mlp(mlp: Mlp, adam: AdamConfig) -> Self {
        let n = mlp.params().len();
        let ws = mlp.workspace();
        NativeNetwork {
            adam: Adam::new(adam, n),
            grad: vec![0.0; n],
            d_out: Vec::new(),
            ws32: Workspace32::default(),
            ws,
            mlp,
        }
    }

    /// Parameters and optimiser state without the buffers (what a background learning needs:
    /// copying grown workspaces would cost the caller milliseconds of page faults).
    pub fn without_buffers(&self) -> Self {
        let mut net = Self::from_mlp(self.mlp.clone(), self.adam.config);
        net.adam = self.adam.clone();
        net
    }

    /// Take `other`'s parameters and optimiser state into this network's allocations (the
    /// same shape; otherwise a copy without buffers replaces it).
    pub fn copy_state_from(&mut self, other: &NativeNetwork) {
        if self.mlp.spec() != other.mlp.spec() {
            *self = other.without_buffers();
            return;
        }
        self.mlp.params_mut().copy_from_slice(other.mlp.params());
        self.adam.config = other.adam.config;
        self.adam.step = other.adam.step;
        self.adam.m.copy_from_slice(&other.adam.m);
        self.adam.v.copy_from_slice(&other.adam.v);
    }

    pub fn workspace(&mut self) -> &mut MlpWorkspace {
        &mut self.ws
    }

    pub(super) fn f32_workspace(&mut self) -> &mut Workspace32 {
        &mut self.ws32
    }

    /// The shape and parameters beside the f32 buffers (disjoint borrows).
    pub(super) fn f32_parts(&mut self) -> (&MlpSpec, &[f64], &mut Workspace32) {
        (self.mlp.spec(), self.mlp.params(), &mut self.ws32)
    }

    /// The master weights, their optimiser and the f32 buffers (disjoint borrows).
    pub(super) fn f32_training_parts(&mut self) -> (&mut Mlp, &mut Adam, &mut Workspace32) {
        (&mut self.mlp, &mut self.adam, &mut self.ws32)
    }
}

impl Network for NativeNetwork {
    fn spec(&self) -> &MlpSpec {
        self.mlp.spec()
    }

    fn forward(&mut self, x: &[f64], batch: usize, y: &mut [f64]) {
        y.copy_from_slice(self.mlp.forward(&mut self.ws, x, batch));
    }

    fn train_step(
        &mut self,
        x: &[f64],
        batch: usize,
        loss: &mut dyn FnMut(&[f64], &mut [f64]) -> f64,
    ) -> f64 {
        let n_out = self.mlp.n_outputs() * batch;
        self.d_out.resize(n_out, 0.0);
        let out = self.mlp.forward_for_training(&mut self.ws, x, batch);
        let value = loss(out, &mut self.d_out[..n_out]);
        self.grad.fill(0.0);
        self.mlp
            .backward(&mut self.ws, x, batch, &self.d_out[..n_out], &mut self.grad);
        self.adam.update(self.mlp.params_mut(), &self.grad);
        value
    }

    /// Reverse mode where the network has fewer outputs than inputs (the critic in the DPG
    /// step), else forward mode (the ensemble's ∂f/∂(x, u)): whichever carries fewer vectors.
    fn input_jacobian(&mut self, x: &[f64], batch: usize, y: &mut [f64], jac: &mut [f64]) {
        let outputs = if self.mlp.n_outputs() < self.mlp.n_inputs() {
            self.mlp.input_jacobian_reverse(&mut self.ws, x, batch, jac)
        } else {
            self.mlp.input_jacobian(&mut self.ws, x, batch, jac)
        };
        y.copy_from_slice(outputs);
    }

    fn input_gradient_hessian(&mut self, x: &[f64], grad: &mut [f64], hess: &mut [f64]) -> f64 {
        self.mlp.input_gradient_hessian(&mut self.ws, x, grad, hess)
    }

    fn input_gradient_hessian_from(
        &mut self,
        x: &[f64],
        first: usize,
        grad: &mut [f64],
        hess: &mut [f64],
    ) -> f64 {
        self.mlp
            .input_gradient_hessian_from(&mut self.ws, x, first, grad, hess)
    }

    fn parameters(&self) -> &[f64] {
        self.mlp.params()
    }

    fn set_parameters(&mut self, params: &[f64]) {
        self.mlp.params_mut().copy_from_slice(params);
    }
}

impl crate::persist::Snapshot for NativeNetwork {
    fn save(&self, w: &mut crate::persist::Writer) {
        self.mlp.save(w);
        self.adam.save(w);
    }
    fn restore(
        &mut self,
        r: &mut crate::persist::Reader<'_>,
    ) -> Result<(), crate::error::PersistError> {
        self.mlp.restore(r)?;
        self.adam.restore(r)
    }
}
