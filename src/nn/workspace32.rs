//! The f32 buffers and passes of one network shape for training on the planner's kernel
//! ([`super::train32`] explains the numerics): the forward pass z = W a + b, and the reverse
//! pass δ_in = Wᵀ δ and ∂W = δ aᵀ, each product through [`super::kernel::gemm_acc`].

use super::activation32::apply_with_first;
use super::kernel::{gemm_acc, View};
use super::mlp::MlpSpec;
use super::transpose::transpose;
use super::Activation;

/// The f32 buffers of one network shape; grows to the largest batch, then allocates nothing.
#[derive(Debug, Clone, Default)]
pub struct Workspace32 {
    pub(super) activation: Option<Activation>,
    pub(super) layers: Vec<Layer32>,
    /// The parameters rounded to f32, laid out as the f64 ones (each W, then its b).
    pub(super) params: Vec<f32>,
    pub(super) input: Vec<f32>,
    /// Pre-activations (the last one is the output), activations and σ'(z) per layer.
    pub(super) z: Vec<Vec<f32>>,
    pub(super) a: Vec<Vec<f32>>,
    pub(super) d1: Vec<Vec<f32>>,
    /// A layer's input transposed (batch × n_in) for the weight gradient.
    pub(super) transposed: Vec<f32>,
    /// A narrow layer's product in the transposed layout before it is transposed back.
    pub(super) narrow: Vec<f32>,
    pub(super) delta: [Vec<f32>; 2],
    pub(super) grad32: Vec<f32>,
    pub(super) out: Vec<f64>,
    pub(super) d_out: Vec<f64>,
    pub(super) batch: usize,
}

#[derive(Debug, Clone, Default)]
pub(super) struct Layer32 {
    /// Offsets of W (n_out × n_in, column-major) and b in the parameter vector.
    pub(super) w_at: usize,
    pub(super) b_at: usize,
    pub(super) n_in: usize,
    pub(super) n_out: usize,
    /// Wᵀ (n_in × n_out, column-major), for δ_in = Wᵀ δ and narrow layers' forward pass.
    pub(super) wt: Vec<f32>,
}

impl Layer32 {
    /// Fewer outputs than the kernel's vector block of rows: such a layer's products run in
    /// the transposed layout (the batch along the rows), where the vectors are full. The same
    /// fused multiply-adds in the same order per element, so the same bits either way.
    fn is_narrow(&self, batch: usize) -> bool {
        self.n_out < 16 && batch > self.n_out
    }
}

impl Workspace32 {
    /// Round `params` (laid out as [`super::Mlp::params`] for `spec`) into the f32 weights.
    pub fn load(&mut self, spec: &MlpSpec, params: &[f64]) {
        let n_layers = spec.sizes.len() - 1;
        self.activation = Some(spec.activation);
        if self.layers.len() != n_layers {
            self.layers = vec![Layer32::default(); n_layers];
            self.z = vec![Vec::new(); n_layers];
            self.a = vec![Vec::new(); n_layers];
            self.d1 = vec![Vec::new(); n_layers];
            self.batch = 0;
        }
        let mut off = 0;
        for (layer, w) in self.layers.iter_mut().zip(spec.sizes.windows(2)) {
            let (n_in, n_out) = (w[0], w[1]);
            if (layer.n_in, layer.n_out) != (n_in, n_out) {
                self.batch = 0;
            }
            layer.w_at = off;
            layer.b_at = off + n_in * n_out;
            layer.n_in = n_in;
            layer.n_out = n_out;
            off = layer.b_at + n_out;
        }
        assert_eq!(off, params.len(), "parameters of another shape");
        self.params.clear();
        self.params.extend(params.iter().map(|&v| v as f32));
        self.grad32.resize(off, 0.0);
        self.refresh_transposes();
    }

    /// Wᵀ of every layer from the f32 parameters (after [`Workspace32::load`] or a step that
    /// rewrote them).
    pub(super) fn refresh_transposes(&mut self) {
        for layer in &mut self.layers {
            let (n_in, n_out) = (layer.n_in, layer.n_out);
            layer.wt.resize(n_in * n_out, 0.0);
            transpose(
                &self.params[layer.w_at..layer.b_at],
                n_out,
                n_in,
                &mut layer.wt,
            );
        }
    }

    fn reserve(&mut self, batch: usize) {
        if batch <= self.batch {
            return;
        }
        let widest = self
            .layers
            .iter()
            .map(|l| l.n_in.max(l.n_out))
            .max()
            .unwrap_or(0);
        for (l, layer) in self.layers.iter().enumerate() {
            self.z[l].resize(layer.n_out * batch, 0.0);
            self.a[l].resize(layer.n_out * batch, 0.0);
            self.d1[l].resize(layer.n_out * batch, 0.0);
        }
        self.input.resize(self.layers[0].n_in * batch, 0.0);
        self.transposed.resize(widest * batch, 0.0);
        self.narrow.resize(widest * batch, 0.0);
        for d in &mut self.delta {
            d.resize(widest * batch, 0.0);
        }
        self.batch = batch;
    }

    pub(super) fn n_outputs(&self) -> usize {
        self.layers.last().map_or(0, |l| l.n_out)
    }

    /// The last forward pass's outputs (`n_outputs · batch`, f32).
    pub(super) fn outputs(&self, batch: usize) -> &[f32] {
        let last = self.z.len() - 1;
        &self.z[last][..self.n_outputs() * batch]
    }

    /// The forward pass of `batch` inputs; the outputs (f32) stay in the last `z`.
    pub(super) fn forward(&mut self, x: &[f64], batch: usize) {
        let act = self
            .activation
            .expect("Workspace32 used before it was loaded");
        assert_eq!(x.len(), self.layers[0].n_in * batch, "input batch size");
        self.reserve(batch);
        for (dst, &v) in self.input.iter_mut().zip(x) {
            *dst = v as f32;
        }
        let last = self.layers.len() - 1;
        for l in 0..=last {
            let layer = &self.layers[l];
            let (n_in, n_out) = (layer.n_in, layer.n_out);
            let w = &self.params[layer.w_at..layer.b_at];
            let b = &self.params[layer.b_at..layer.b_at + n_out];
            let z = &mut self.z[l][..n_out * batch];
            let input: &[f32] = if l == 0 {
                &self.input[..n_in * batch]
            } else {
                &self.a[l - 1][..n_in * batch]
            };
            if l == last && layer.is_narrow(batch) {
                // zᵀ = aᵀ Wᵀ (batch × n_out), from the bias, then back to n_out × batch.
                let at = &mut self.transposed[..n_in * batch];
                transpose(input, n_in, batch, at);
                let zt = &mut self.narrow[..n_out * batch];
                for (col, &bias) in zt.chunks_exact_mut(batch).zip(b) {
                    col.fill(bias);
                }
                gemm_acc(
                    zt,
                    batch,
                    View::dense(at, batch, n_in),
                    View::dense(&layer.wt, n_in, n_out),
                );
                transpose(zt, batch, n_out, z);
            } else {
                for col in z.chunks_exact_mut(n_out) {
                    col.copy_from_slice(b);
                }
                gemm_acc(
                    z,
                    n_out,
                    View::dense(w, n_out, n_in),
                    View::dense(input, n_in, batch),
                );
            }
            if l < last {
                apply_with_first(
                    act,
                    &self.z[l][..n_out * batch],
                    &mut self.a[l][..n_out * batch],
                    &mut self.d1[l][..n_out * batch],
                );
            }
        }
    }

    /// The reverse pass after [`Workspace32::forward`], from ∂L/∂outputs in `delta[0]`.
    /// With `weights` it writes ∂L/∂params into `grad32`; with `to_input` it leaves ∂L/∂x
    /// (n_in × batch) in `delta[0]`.
    pub(super) fn backward(&mut self, batch: usize, weights: bool, to_input: bool) {
        let last = self.layers.len() - 1;
        if weights {
            self.grad32.fill(0.0);
        }
        for l in (0..=last).rev() {
            let layer = &self.layers[l];
            let (n_in, n_out) = (layer.n_in, layer.n_out);
            let [cur, next] = &mut self.delta;
            if weights {
                let input: &[f32] = if l == 0 {
                    &self.input[..n_in * batch]
                } else {
                    &self.a[l - 1][..n_in * batch]
                };
                let dw = &mut self.grad32[layer.w_at..layer.b_at];
                if layer.is_narrow(batch) {
                    // ∂Wᵀ = a · δᵀ: (n_in × batch) · (batch × n_out), then transposed back.
                    let dt = &mut self.transposed[..n_out * batch];
                    transpose(&cur[..n_out * batch], n_out, batch, dt);
                    let dwt = &mut self.narrow[..n_in * n_out];
                    dwt.fill(0.0);
                    gemm_acc(
                        dwt,
                        n_in,
                        View::dense(input, n_in, batch),
                        View::dense(dt, batch, n_out),
                    );
                    transpose(dwt, n_in, n_out, dw);
                } else {
                    let t = &mut self.transposed[..n_in * batch];
                    transpose(input, n_in, batch, t);
                    // ∂W = δ · aᵀ: (n_out × batch) · (batch × n_in), summed over the batch in
                    // order.
                    gemm_acc(
                        dw,
                        n_out,
                        View::dense(&cur[..n_out * batch], n_out, batch),
                        View::dense(t, batch, n_in),
                    );
                }
                let gb = &mut self.grad32[layer.b_at..layer.b_at + n_out];
                for col in cur[..n_out * batch].chunks_exact(n_out) {
                    gb.iter_mut().zip(col).for_each(|(g, &d)| *g += d);
                }
            }
            if l == 0 && !to_input {
                break;
            }
            // δ_in = Wᵀ δ, then ⊙ σ'(z) of the layer below.
            let dn = &mut next[..n_in * batch];
            dn.fill(0.0);
            gemm_acc(
                dn,
                n_in,
                View::dense(&layer.wt, n_in, n_out),
                View::dense(&cur[..n_out * batch], n_out, batch),
            );
            if l > 0 {
                dn.iter_mut()
                    .zip(&self.d1[l - 1][..n_in * batch])
                    .for_each(|(d, &s)| *d *= s);
            }
            std::mem::swap(cur, next);
        }
    }
}
