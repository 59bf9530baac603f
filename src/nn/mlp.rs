//! A multilayer perceptron: affine layers with a smooth activation between them and a linear
//! output layer, evaluated on batches through faer.
//!
//! **Parameter format** (what [`Mlp::params`] holds, and what a second backend reads and writes):
//! for each layer in order, the weight matrix `W` of shape `[n_out, n_in]` in column-major
//! order (so PyTorch's `nn.Linear.weight.t()` in row-major order: a second backend transposes on
//! the way in and out), then the bias `b` of length `n_out`. All `f64`. Column-major weights
//! are what faer multiplies fastest at the small batches of planning (measured: 200×200 by
//! 200×6 runs at 18.6 GFLOP/s column-major against 11.9 row-major on one core).
//!
//! **Batch format**: a batch of B inputs is a slice of `B · n_in` numbers, sample after sample
//! (column-major `n_in × B`); outputs likewise.
//!
//! An `Mlp` is only the function and its parameters; buffers live in an [`MlpWorkspace`] that
//! grows to the largest batch seen and is then reused, so repeated calls allocate nothing.

use super::activation::Activation;
use crate::rng::Rng;
use faer::linalg::matmul::matmul;
use faer::{Accum, MatMut, MatRef, Par};
use serde::{Deserialize, Serialize};

/// Layer widths (input first, output last) and the hidden activation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MlpSpec {
    pub sizes: Vec<usize>,
    pub activation: Activation,
}

impl MlpSpec {
    pub fn new(sizes: Vec<usize>, activation: Activation) -> Self {
        assert!(
            sizes.len() >= 2 && sizes.iter().all(|&s| s > 0),
            "bad MLP sizes {sizes:?}"
        );
        MlpSpec { sizes, activation }
    }

    pub fn n_params(&self) -> usize {
        self.sizes.windows(2).map(|w| w[0] * w[1] + w[1]).sum()
    }

    /// Multiply–add count of one forward pass of one sample (2 flops per weight).
    pub fn forward_flops(&self) -> usize {
        self.sizes.windows(2).map(|w| 2 * w[0] * w[1]).sum()
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Layer {
    w: usize,
    b: usize,
    n_in: usize,
    n_out: usize,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Mlp {
    spec: MlpSpec,
    layers: Vec<Layer>,
    params: Vec<f64>,
}

/// Reusable buffers for one [`Mlp`] shape.
#[derive(Debug, Clone, Default)]
pub struct MlpWorkspace {
    batch_capacity: usize,
    tangent_capacity: usize,
    /// Pre-activations of every layer (the last one is the output).
    pub(super) z: Vec<Vec<f64>>,
    /// Activations of the hidden layers.
    pub(super) a: Vec<Vec<f64>>,
    pub(super) delta: [Vec<f64>; 2],
    /// Forward-mode tangents ∂z/∂x for the Jacobian (batched) and the Hessian (one sample).
    pub(super) tangent: [Vec<f64>; 2],
    pub(super) layer_tangents: Vec<Vec<f64>>,
    pub(super) scratch: Vec<f64>,
    /// σ'(z) and σ''(z) of one layer.
    pub(super) deriv: [Vec<f64>; 2],
    /// σ'(z) of every hidden layer, kept by [`Mlp::forward_for_training`] for the backward
    /// pass; `first_valid` says the last forward pass filled it.
    pub(super) first: Vec<Vec<f64>>,
    pub(super) first_valid: bool,
}

pub(super) fn col_major(s: &[f64], rows: usize, cols: usize) -> MatRef<'_, f64> {
    MatRef::from_column_major_slice(&s[..rows * cols], rows, cols)
}
pub(super) fn col_major_mut(s: &mut [f64], rows: usize, cols: usize) -> MatMut<'_, f64> {
    MatMut::from_column_major_slice_mut(&mut s[..rows * cols], rows, cols)
}

impl Mlp {
    /// PyTorch's default initialisation: W and b uniform in ±1/√n_in.
    pub fn new(spec: MlpSpec, rng: &mut Rng) -> Self {
        let mut mlp = Self::zeros(spec);
        for l in 0..mlp.layers.len() {
            let layer = mlp.layers[l];
            let bound = 1.0 / (layer.n_in as f64).sqrt();
            let end = layer.b + layer.n_out;
            for p in &mut mlp.params[layer.w..end] {
                *p = rng.uniform_in(-bound, bound);
            }
        }
        mlp
    }

    pub fn zeros(spec: MlpSpec) -> Self {
        let mut layers = Vec::new();
        let mut off = 0;
        for w in spec.sizes.windows(2) {
            let (n_in, n_out) = (w[0], w[1]);
            layers.push(Layer {
                w: off,
                b: off + n_in * n_out,
                n_in,
                n_out,
            });
            off += n_in * n_out + n_out;
        }
        Mlp {
            params: vec![0.0; off],
            spec,
            layers,
        }
    }

    pub fn spec(&self) -> &MlpSpec {
        &self.spec
    }
    pub fn n_inputs(&self) -> usize {
        self.spec.sizes[0]
    }
    pub fn n_outputs(&self) -> usize {
        *self.spec.sizes.last().expect("sizes has ≥ 2 entries")
    }
    pub fn params(&self) -> &[f64] {
        &self.params
    }
    pub fn params_mut(&mut self) -> &mut [f64] {
        &mut self.params
    }

    fn weight(&self, l: usize) -> MatRef<'_, f64> {
        let layer = self.layers[l];
        col_major(&self.params[layer.w..], layer.n_out, layer.n_in)
    }

    pub(super) fn n_layers(&self) -> usize {
        self.layers.len()
    }
    pub(super) fn layer_dims(&self, l: usize) -> (usize, usize) {
        (self.layers[l].n_in, self.layers[l].n_out)
    }
    pub(super) fn weight_of(&self, l: usize) -> MatRef<'_, f64> {
        self.weight(l)
    }

    pub fn workspace(&self) -> MlpWorkspace {
        let mut ws = MlpWorkspace::default();
        self.reserve(&mut ws, 1);
        ws
    }

    /// Make `ws` hold the forward and backward buffers for `batch` samples (no-op once large
    /// enough). The input-derivative buffers are separate ([`Mlp::reserve_tangents`]): they
    /// grow with batch × inputs, and training batches never need them.
    pub fn reserve(&self, ws: &mut MlpWorkspace, batch: usize) {
        let n_layers = self.layers.len();
        let widest = *self.spec.sizes.iter().max().expect("non-empty");
        if ws.z.len() != n_layers {
            ws.z = vec![Vec::new(); n_layers];
            ws.a = vec![Vec::new(); n_layers - 1];
            ws.first = vec![Vec::new(); n_layers - 1];
            ws.first_valid = false;
            ws.layer_tangents = vec![Vec::new(); n_layers - 1];
            ws.batch_capacity = 0;
            ws.tangent_capacity = 0;
        }
        if batch <= ws.batch_capacity {
            return;
        }
        for (l, layer) in self.layers.iter().enumerate() {
            ws.z[l].resize(layer.n_out * batch, 0.0);
            if l + 1 < n_layers {
                ws.a[l].resize(layer.n_out * batch, 0.0);
                ws.first[l].resize(layer.n_out * batch, 0.0);
            }
        }
        for d in &mut ws.delta {
            d.resize(widest * batch, 0.0);
        }
        for d in &mut ws.deriv {
            d.resize(widest * batch, 0.0);
        }
        ws.batch_capacity = batch;
    }

    /// The forward-mode tangent buffers of the input Jacobian (for `batch` samples) and of the
    /// scalar gradient/Hessian (`batch` = 1); call after [`Mlp::reserve`].
    pub(super) fn reserve_tangents(&self, ws: &mut MlpWorkspace, batch: usize) {
        if batch <= ws.tangent_capacity {
            return;
        }
        let widest = *self.spec.sizes.iter().max().expect("non-empty");
        let n_in = self.n_inputs();
        for (l, layer) in self.layers.iter().enumerate().take(self.layers.len() - 1) {
            ws.layer_tangents[l].resize(layer.n_out * n_in, 0.0);
        }
        for t in &mut ws.tangent {
            t.resize(widest * n_in * batch, 0.0);
        }
        ws.scratch.resize(widest * n_in.max(batch), 0.0);
        ws.tangent_capacity = batch;
    }

    /// Batched forward pass; returns the outputs (`n_out · batch`, sample after sample).
    /// The workspace keeps every layer's pre-activation for [`Mlp::backward`] and the
    /// input-derivative routines.
    pub fn forward<'w>(&self, ws: &'w mut MlpWorkspace, x: &[f64], batch: usize) -> &'w [f64] {
        self.forward_keeping(ws, x, batch, false)
    }

    /// [`Mlp::forward`] that also keeps σ'(z) of every hidden layer, computed with the
    /// activation from the same exponential, for the [`Mlp::backward`] that follows: a
    /// training step's backward pass then evaluates no activation (the same bits as without).
    pub fn forward_for_training<'w>(
        &self,
        ws: &'w mut MlpWorkspace,
        x: &[f64],
        batch: usize,
    ) -> &'w [f64] {
        self.forward_keeping(ws, x, batch, true)
    }

    fn forward_keeping<'w>(
        &self,
        ws: &'w mut MlpWorkspace,
        x: &[f64],
        batch: usize,
        keep_first: bool,
    ) -> &'w [f64] {
        assert_eq!(x.len(), self.n_inputs() * batch, "input batch size");
        self.reserve(ws, batch);
        let act = self.spec.activation;
        let last = self.layers.len() - 1;
        for (l, layer) in self.layers.iter().enumerate() {
            let (n_in, n_out) = (layer.n_in, layer.n_out);
            let input: &[f64] = if l == 0 { x } else { &ws.a[l - 1] };
            let z = &mut ws.z[l];
            let bias = &self.params[layer.b..layer.b + n_out];
            for col in z[..n_out * batch].chunks_exact_mut(n_out) {
                col.copy_from_slice(bias);
            }
            matmul(
                col_major_mut(z, n_out, batch),
                Accum::Add,
                self.weight(l),
                col_major(input, n_in, batch),
                1.0,
                Par::Seq,
            );
            if l < last {
                let n = n_out * batch;
                if keep_first {
                    act.apply_with_first(&ws.z[l][..n], &mut ws.a[l][..n], &mut ws.first[l][..n]);
                } else {
                    act.apply(&ws.z[l][..n], &mut ws.a[l][..n]);
                }
            }
        }
        ws.first_valid = keep_first;
        &ws.z[last][..self.n_outputs() * batch]
    }

    /// Backward pass after [`Mlp::forward`] on the same `x`: adds ∂L/∂params to `grad` (same
    /// layout as the parameters) given `d_out` = ∂L/∂outputs.
    pub fn backward(
        &self,
        ws: &mut MlpWorkspace,
        x: &[f64],
        batch: usize,
        d_out: &[f64],
        grad: &mut [f64],
    ) {
        assert_eq!(
            d_out.len(),
            self.n_outputs() * batch,
            "output gradient size"
        );
        assert_eq!(grad.len(), self.params.len(), "gradient buffer size");
        let act = self.spec.activation;
        let [cur, next] = &mut ws.delta;
        cur[..d_out.len()].copy_from_slice(d_out);
        for l in (0..self.layers.len()).rev() {
            let layer = self.layers[l];
            let (n_in, n_out) = (layer.n_in, layer.n_out);
            let input: &[f64] = if l == 0 { x } else { &ws.a[l - 1] };
            let delta = col_major(cur, n_out, batch);
            matmul(
                col_major_mut(&mut grad[layer.w..], n_out, n_in),
                Accum::Add,
                delta,
                col_major(input, n_in, batch).transpose(),
                1.0,
                Par::Seq,
            );
            let gb = &mut grad[layer.b..layer.b + n_out];
            for col in cur[..n_out * batch].chunks_exact(n_out) {
                gb.iter_mut().zip(col).for_each(|(g, d)| *g += d);
            }
            if l > 0 {
                matmul(
                    col_major_mut(next, n_in, batch),
                    Accum::Replace,
                    self.weight(l).transpose(),
                    delta,
                    1.0,
                    Par::Seq,
                );
                let n = n_in * batch;
                if ws.first_valid {
                    let first = &ws.first[l - 1][..n];
                    next[..n].iter_mut().zip(first).for_each(|(d, f)| *d *= f);
                } else {
                    act.scale_by_first(&ws.z[l - 1][..n], &mut next[..n]);
                }
                std::mem::swap(cur, next);
            }
        }
    }
}

/// The parameters only: the layer sizes come from the configuration the MLP was built from.
impl crate::persist::Snapshot for Mlp {
    fn save(&self, w: &mut crate::persist::Writer) {
        w.f64s(&self.params);
    }
    fn restore(
        &mut self,
        r: &mut crate::persist::Reader<'_>,
    ) -> Result<(), crate::error::PersistError> {
        r.f64s_into("network parameters", &mut self.params)
    }
}
