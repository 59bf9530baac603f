//! An f32 inference copy of an [`Mlp`] for the planner: the actor's action and the critic's
//! value, gradient and Hessian at one input, through the deterministic kernel of
//! [`super::kernel`]. Training stays f64 on the `Mlp`; this copy is rebuilt after each change.
//!
//! The derivatives are those of [`Mlp::input_gradient_hessian_from`]: forward tangents
//! T₀ = W₀[:, first..], T_l = W_l diag(σ'(z_{l−1})) T_{l−1} for the Hessian's directions, the
//! reverse adjoint g_{l−1} = W_lᵀ (g_l ⊙ σ'(z_l)) for the full gradient, and
//! ∇² = Σ_l T_lᵀ diag(g_l ⊙ σ''(z_l)) T_l. Each layer keeps a transposed copy of its weights so
//! that the reverse products are column-major products too.

use super::activation32::{apply_with_first, first_and_second_into};
use super::kernel::{gemm_acc, View};
use super::{Activation, Mlp};

#[derive(Debug, Clone, Default)]
struct Layer32 {
    /// n_out × n_in and its transpose n_in × n_out, both column-major.
    w: Vec<f32>,
    wt: Vec<f32>,
    b: Vec<f32>,
    n_in: usize,
    n_out: usize,
}

#[derive(Debug, Clone, Default)]
pub struct Mlp32 {
    activation: Option<Activation>,
    layers: Vec<Layer32>,
    input: Vec<f32>,
    z: Vec<Vec<f32>>,
    a: Vec<Vec<f32>>,
    d1: Vec<Vec<f32>>,
    d2: Vec<f32>,
    tangents: Vec<Vec<f32>>,
    scaled: Vec<f32>,
    transposed: Vec<f32>,
    adjoint: [Vec<f32>; 2],
    hess: Vec<f32>,
}

impl Mlp32 {
    pub fn from_mlp(mlp: &Mlp) -> Self {
        let mut m = Mlp32::default();
        m.refresh(mlp);
        m
    }

    /// Copy `mlp`'s parameters (same shape: buffers are reused).
    pub fn refresh(&mut self, mlp: &Mlp) {
        let sizes = &mlp.spec().sizes;
        let p = mlp.params();
        self.activation = Some(mlp.spec().activation);
        self.layers.resize_with(sizes.len() - 1, Layer32::default);
        let mut off = 0;
        for (l, w) in sizes.windows(2).enumerate() {
            let (n_in, n_out) = (w[0], w[1]);
            let layer = &mut self.layers[l];
            layer.n_in = n_in;
            layer.n_out = n_out;
            layer.w.clear();
            layer
                .w
                .extend(p[off..off + n_in * n_out].iter().map(|&v| v as f32));
            layer.wt.resize(n_in * n_out, 0.0);
            for j in 0..n_in {
                for i in 0..n_out {
                    layer.wt[i * n_in + j] = layer.w[j * n_out + i];
                }
            }
            off += n_in * n_out;
            layer.b.clear();
            layer
                .b
                .extend(p[off..off + n_out].iter().map(|&v| v as f32));
            off += n_out;
        }
        let hidden = self.layers.len() - 1;
        self.z.resize_with(self.layers.len(), Vec::new);
        self.a.resize_with(hidden, Vec::new);
        self.d1.resize_with(hidden, Vec::new);
        self.tangents.resize_with(hidden, Vec::new);
    }

    fn act(&self) -> Activation {
        self.activation.expect("Mlp32 used before it was built")
    }

    /// The forward pass of one input; returns the outputs. Keeps z, a and σ'(z) of every layer.
    pub fn forward(&mut self, x: &[f64]) -> &[f32] {
        let act = self.act();
        let last = self.layers.len() - 1;
        assert_eq!(x.len(), self.layers[0].n_in, "input size");
        self.input.clear();
        self.input.extend(x.iter().map(|&v| v as f32));
        for l in 0..=last {
            let layer = &self.layers[l];
            let z = &mut self.z[l];
            z.clear();
            z.extend_from_slice(&layer.b);
            let input = if l == 0 { &self.input } else { &self.a[l - 1] };
            gemm_acc(
                z,
                layer.n_out,
                View::dense(&layer.w, layer.n_out, layer.n_in),
                View::dense(input, layer.n_in, 1),
            );
            if l < last {
                self.a[l].resize(layer.n_out, 0.0);
                self.d1[l].resize(layer.n_out, 0.0);
                apply_with_first(act, &self.z[l], &mut self.a[l], &mut self.d1[l]);
            }
        }
        &self.z[last]
    }

    /// Value, full gradient ∇ₓy (n_in) and the Hessian of the inputs x[first..] only
    /// ((n_in − first)², column-major, symmetrised) of a scalar-output network at one input.
    pub fn gradient_hessian_from(
        &mut self,
        x: &[f64],
        first: usize,
        grad: &mut [f64],
        hess: &mut [f64],
    ) -> f64 {
        let act = self.act();
        let n_all = self.layers[0].n_in;
        let last = self.layers.len() - 1;
        assert_eq!(self.layers[last].n_out, 1, "a scalar-output network");
        assert!(first < n_all, "Hessian block start beyond the inputs");
        let nd = n_all - first;
        assert_eq!(grad.len(), n_all, "gradient buffer size");
        assert_eq!(hess.len(), nd * nd, "Hessian buffer size");
        let y = self.forward(x)[0] as f64;
        hess.fill(0.0);
        if last == 0 {
            for (g, &w) in grad.iter_mut().zip(&self.layers[0].w) {
                *g = w as f64;
            }
            return y;
        }
        // Forward tangents of the hidden layers in the Hessian's directions.
        for l in 1..last {
            let (prev, layer) = (&self.layers[l - 1], &self.layers[l]);
            let h_prev = prev.n_out;
            self.scaled.resize(h_prev * nd, 0.0);
            let t_prev: &[f32] = if l == 1 {
                &prev.w[first * h_prev..]
            } else {
                &self.tangents[l - 1]
            };
            for j in 0..nd {
                for i in 0..h_prev {
                    self.scaled[j * h_prev + i] = t_prev[j * h_prev + i] * self.d1[l - 1][i];
                }
            }
            let t = &mut self.tangents[l];
            t.clear();
            t.resize(layer.n_out * nd, 0.0);
            gemm_acc(
                t,
                layer.n_out,
                View::dense(&layer.w, layer.n_out, h_prev),
                View::dense(&self.scaled, h_prev, nd),
            );
        }
        // Reverse adjoints from the output, adding each hidden layer's curvature term.
        self.hess.clear();
        self.hess.resize(nd * nd, 0.0);
        let [g, g_next] = &mut self.adjoint;
        g.clear();
        g.extend_from_slice(&self.layers[last].w);
        for l in (0..last).rev() {
            let h = self.layers[l].n_out;
            self.d2.resize(h, 0.0);
            self.scaled.resize(h, 0.0);
            first_and_second_into(act, &self.z[l], &mut self.scaled[..h], &mut self.d2);
            for (d2, &g) in self.d2.iter_mut().zip(g.iter()) {
                *d2 *= g;
            }
            // U = diag(g ⊙ σ'') T_l into `scaled`, Tᵀ into `transposed`, H += Tᵀ U.
            let t: &[f32] = if l == 0 {
                &self.layers[0].w[first * h..]
            } else {
                &self.tangents[l]
            };
            self.scaled.resize(h * nd, 0.0);
            self.transposed.resize(nd * h, 0.0);
            for j in 0..nd {
                for i in 0..h {
                    let v = t[j * h + i];
                    self.scaled[j * h + i] = v * self.d2[i];
                    self.transposed[i * nd + j] = v;
                }
            }
            gemm_acc(
                &mut self.hess,
                nd,
                View::dense(&self.transposed, nd, h),
                View::dense(&self.scaled, h, nd),
            );
            // g_{l−1} = W_lᵀ (g ⊙ σ'(z_l)): the adjoint of the layer's input.
            for i in 0..h {
                g[i] *= self.d1[l][i];
            }
            let layer = &self.layers[l];
            g_next.clear();
            g_next.resize(layer.n_in, 0.0);
            gemm_acc(
                g_next,
                layer.n_in,
                View::dense(&layer.wt, layer.n_in, h),
                View::dense(g, h, 1),
            );
            std::mem::swap(g, g_next);
        }
        for (out, &v) in grad.iter_mut().zip(g.iter()) {
            *out = v as f64;
        }
        for j in 0..nd {
            for i in 0..nd {
                hess[j * nd + i] =
                    0.5 * (self.hess[j * nd + i] as f64 + self.hess[i * nd + j] as f64);
            }
        }
        y
    }
}
