//! The planner's copy of the ensemble mean μ̄(x, u) (eq 2 from a known state) in f32.
//!
//! Planning evaluates the learned model hundreds of times per decision, one state (or a few)
//! at a time, where the f64 members' weights (1.7 MB for the cart-pole) are streamed from cache
//! for every prediction. This copy is built from the f64 ensemble after each fit and holds:
//!
//! * the members side by side: their first layers stacked into one matrix (one product for all
//!   members), the hidden layers member by member, the last layers' mean rows side by side
//!   (so the sum over members of eq (2)'s mean is one product);
//! * the normalisations folded in: W₀ ← W₀ diag(1/s_in), b₀ ← b₀ − W₀ (m_in/s_in), and
//!   the output rows scaled by s_Δ/N, so that μ̄ = x + c + W_L h with c = m_Δ + s_Δ ⊙ mean(b_L);
//! * only the mean rows of the last layer (the log-variance is not planned with), in f32.
//!
//! Jacobians come from the same pass as the prediction: each hidden layer multiplies the
//! primal column and the n_in tangent columns ∂z/∂(x, u) together (forward mode), so its
//! weights are read once per point. The residual x + Δ is added in f64.
//!
//! **Accuracy** (checked by `tests/planning_f32.rs` against the f64 ensemble): next states and
//! Jacobian entries agree to 1e-4 relative to their scale (the f64 values' largest magnitude
//! per output, at least 1) — f32's 6e-8 rounding accumulated over 200-term sums.
//! **Determinism**: the kernels ([`crate::nn::kernel`]) fix each element's order of operations,
//! so one state alone or in a batch, on any CPU, gives the same bits.

use super::normalizer::Normalizer;
use crate::nn::activation32::{apply, apply_with_first};
use crate::nn::kernel::{gemm_acc, View};
use crate::nn::NativeNetwork;
use crate::nn::{Activation, Network};

/// One hidden layer after the first: N member blocks (h × h_prev each, column-major).
#[derive(Debug, Clone, Default)]
struct Hidden {
    w: Vec<f32>,
    b: Vec<f32>,
    width: usize,
    prev: usize,
}

#[derive(Debug, Clone, Default)]
pub struct PlanningEnsemble {
    d: usize,
    a: usize,
    members: usize,
    activation: Option<Activation>,
    /// First layer of all members stacked: (N·h₀) × n_in, normalisation folded in.
    first_w: Vec<f32>,
    first_b: Vec<f32>,
    first_width: usize,
    hidden: Vec<Hidden>,
    /// Mean rows of the last layers side by side: d_pad × (N·h_last), scaled by s_Δ/N.
    last_w: Vec<f32>,
    last_c: Vec<f64>,
    d_pad: usize,
    /// The ensemble version this copy was built from (None: never built).
    built_from: Option<u64>,
    ws: Workspace,
}

#[derive(Debug, Clone, Default)]
struct Workspace {
    input: Vec<f32>,
    z: Vec<Vec<f32>>,
    act: Vec<Vec<f32>>,
    deriv: Vec<f32>,
    y: Vec<f32>,
}

/// Layer l's weight offset, bias offset and (n_in, n_out) in the parameter layout of
/// [`crate::nn::mlp`].
fn layer_offsets(sizes: &[usize]) -> Vec<(usize, usize, usize, usize)> {
    let mut off = 0;
    sizes
        .windows(2)
        .map(|w| {
            let (n_in, n_out) = (w[0], w[1]);
            let entry = (off, off + n_in * n_out, n_in, n_out);
            off += n_in * n_out + n_out;
            entry
        })
        .collect()
}

/// What a rebuild reads of the ensemble ([`super::Ensemble::planning_model`] lends it): the
/// copy depends on the members and normalisers, not on the ensemble's type.
pub struct Source<'a> {
    /// The ensemble's version (it changes with every fit or restore).
    pub version: u64,
    pub state_dim: usize,
    pub action_dim: usize,
    pub members: &'a [NativeNetwork],
    pub input_norm: &'a Normalizer,
    pub output_norm: &'a Normalizer,
}

impl PlanningEnsemble {
    /// Forget what this copy was built from (its buffers stay for the next rebuild).
    pub(super) fn invalidate(&mut self) {
        self.built_from = None;
    }

    /// Whether this copy reflects the ensemble's parameters at `version`.
    pub fn is_current(&self, version: u64) -> bool {
        self.built_from == Some(version)
    }

    /// Rebuild from the ensemble's members and normalisers (after each fit).
    pub fn rebuild(&mut self, src: &Source<'_>) {
        let (d, a) = (src.state_dim, src.action_dim);
        let n_in = d + a;
        let spec = src.members[0].spec().clone();
        let sizes = &spec.sizes;
        let offsets = layer_offsets(sizes);
        let n = src.members.len();
        let (inorm, onorm) = (src.input_norm, src.output_norm);
        let inv_n = 1.0 / n as f64;
        self.d = d;
        self.a = a;
        self.members = n;
        self.d_pad = d.div_ceil(8) * 8;
        self.built_from = Some(src.version);
        let last = offsets.len() - 1;
        // With no hidden layer the whole member is one affine map: fold it all into `last`.
        self.activation = (last > 0).then_some(spec.activation);
        let last_in = if last > 0 { sizes[last] } else { n_in };
        self.last_w = vec![0.0; self.d_pad * n * last_in];
        self.last_c = onorm.mean.clone();
        let mut last_sum = vec![0.0f64; d * last_in];
        for m in 0..n {
            let p = src.members[m].parameters();
            let (w_off, b_off, l_in, _) = offsets[last];
            let l_out = sizes[last + 1];
            for i in 0..d {
                let s = onorm.std[i] * inv_n;
                self.last_c[i] += s * p[b_off + i];
                for j in 0..l_in {
                    let w = s * p[w_off + j * l_out + i];
                    if last > 0 {
                        self.last_w[(m * last_in + j) * self.d_pad + i] = w as f32;
                    } else {
                        last_sum[j * d + i] += w;
                    }
                }
            }
        }
        if last == 0 {
            // x′ = x + c + W (z-scored input): fold the input normalisation in too.
            self.last_w = vec![0.0; self.d_pad * n_in];
            for j in 0..n_in {
                for i in 0..d {
                    let w = last_sum[j * d + i];
                    self.last_c[i] -= w * inorm.mean[j] / inorm.std[j];
                    self.last_w[j * self.d_pad + i] = (w / inorm.std[j]) as f32;
                }
            }
            self.hidden.clear();
            self.first_width = 0;
            return;
        }
        let h0 = sizes[1];
        self.first_width = h0;
        self.first_w = vec![0.0; n * h0 * n_in];
        self.first_b = vec![0.0; n * h0];
        for m in 0..n {
            let p = src.members[m].parameters();
            let (w_off, b_off, _, _) = offsets[0];
            for i in 0..h0 {
                let mut b = p[b_off + i];
                for j in 0..n_in {
                    let w = p[w_off + j * h0 + i] / inorm.std[j];
                    b -= w * inorm.mean[j];
                    self.first_w[j * n * h0 + m * h0 + i] = w as f32;
                }
                self.first_b[m * h0 + i] = b as f32;
            }
        }
        self.hidden = (1..last)
            .map(|l| {
                let (w_off, b_off, l_in, l_out) = offsets[l];
                let mut layer = Hidden {
                    w: Vec::with_capacity(n * l_in * l_out),
                    b: Vec::with_capacity(n * l_out),
                    width: l_out,
                    prev: l_in,
                };
                for m in 0..n {
                    let p = src.members[m].parameters();
                    layer
                        .w
                        .extend(p[w_off..w_off + l_in * l_out].iter().map(|&v| v as f32));
                    layer
                        .b
                        .extend(p[b_off..b_off + l_out].iter().map(|&v| v as f32));
                }
                layer
            })
            .collect();
        let widths: Vec<usize> = sizes[1..=last].to_vec();
        self.ws.z = widths.iter().map(|_| Vec::new()).collect();
        self.ws.act = widths.iter().map(|_| Vec::new()).collect();
    }

    pub fn state_dim(&self) -> usize {
        self.d
    }
    /// Width of the last hidden layer.
    fn top_width(&self) -> usize {
        self.hidden.last().map_or(self.first_width, |h| h.width)
    }
    pub fn action_dim(&self) -> usize {
        self.a
    }

    /// Multiply-adds of one prediction (for GFLOP/s figures).
    pub fn step_flops(&self) -> f64 {
        let n_in = (self.d + self.a) as f64;
        let n = self.members as f64;
        let mut f = 2.0 * self.d_pad as f64 * (self.last_w.len() / self.d_pad) as f64;
        if self.activation.is_some() {
            f += 2.0 * n * self.first_width as f64 * n_in;
            for h in &self.hidden {
                f += 2.0 * n * (h.width * h.prev) as f64;
            }
        }
        f
    }

    /// Multiply-adds of one prediction with its Jacobian (primal and n_in tangent columns).
    pub fn jacobian_flops(&self) -> f64 {
        let g = (1 + self.d + self.a) as f64;
        let n_in = (self.d + self.a) as f64;
        let n = self.members as f64;
        let mut f = 2.0 * self.d_pad as f64 * (self.last_w.len() / self.d_pad) as f64 * g;
        if self.activation.is_some() {
            f += 2.0 * n * self.first_width as f64 * n_in;
            for h in &self.hidden {
                f += 2.0 * n * (h.width * h.prev) as f64 * g;
            }
        }
        f
    }

    fn load_inputs(&mut self, xs: &[f64], us: &[f64], batch: usize) {
        let (d, a) = (self.d, self.a);
        let n_in = d + a;
        self.ws.input.resize(n_in * batch, 0.0);
        for s in 0..batch {
            let col = &mut self.ws.input[s * n_in..(s + 1) * n_in];
            for k in 0..d {
                col[k] = xs[s * d + k] as f32;
            }
            for k in 0..a {
                col[d + k] = us[s * a + k] as f32;
            }
        }
    }

    /// x′ = μ̄(x, u) for `batch` states at once (sample after sample).
    pub fn step_batch(&mut self, xs: &[f64], us: &[f64], batch: usize, next: &mut [f64]) {
        let n_in = self.d + self.a;
        assert!(
            self.built_from.is_some(),
            "planning model used before it was built"
        );
        self.load_inputs(xs, us, batch);
        let Some(act) = self.activation else {
            return self.finish_affine(xs, batch, next);
        };
        let rows0 = self.members * self.first_width;
        let ws = &mut self.ws;
        let z0 = &mut ws.z[0];
        z0.resize(rows0 * batch, 0.0);
        for col in z0.chunks_exact_mut(rows0) {
            col.copy_from_slice(&self.first_b);
        }
        gemm_acc(
            z0,
            rows0,
            View::dense(&self.first_w, rows0, n_in),
            View::dense(&ws.input, n_in, batch),
        );
        ws.act[0].resize(rows0 * batch, 0.0);
        apply(act, &ws.z[0], &mut ws.act[0]);
        for (l, layer) in self.hidden.iter().enumerate() {
            let rows = self.members * layer.width;
            let z = &mut ws.z[l + 1];
            z.resize(rows * batch, 0.0);
            for col in z.chunks_exact_mut(rows) {
                col.copy_from_slice(&layer.b);
            }
            hidden_products(layer, self.members, &ws.act[l], z, batch);
            ws.act[l + 1].resize(rows * batch, 0.0);
            apply(act, &ws.z[l + 1], &mut ws.act[l + 1]);
        }
        self.finish(xs, batch, next);
    }

    fn finish_affine(&mut self, xs: &[f64], batch: usize, next: &mut [f64]) {
        let n_in = self.d + self.a;
        let ws = &mut self.ws;
        ws.y.clear();
        ws.y.resize(self.d_pad * batch, 0.0);
        gemm_acc(
            &mut ws.y,
            self.d_pad,
            View::dense(&self.last_w, self.d_pad, n_in),
            View::dense(&ws.input, n_in, batch),
        );
        self.write_next(xs, batch, 1, next);
    }

    /// The last layer over the top activations, then x′ = x + c + y.
    fn finish(&mut self, xs: &[f64], batch: usize, next: &mut [f64]) {
        let top = self.ws.act.len() - 1;
        let rows = self.members * self.top_width();
        let ws = &mut self.ws;
        ws.y.clear();
        ws.y.resize(self.d_pad * batch, 0.0);
        gemm_acc(
            &mut ws.y,
            self.d_pad,
            View::dense(&self.last_w, self.d_pad, rows),
            View::dense(&ws.act[top], rows, batch),
        );
        self.write_next(xs, batch, 1, next);
    }

    /// x′ for `points` points whose primal output sits every `stride` columns of y.
    fn write_next(&self, xs: &[f64], points: usize, stride: usize, next: &mut [f64]) {
        let d = self.d;
        for p in 0..points {
            let y = &self.ws.y[p * stride * self.d_pad..];
            for i in 0..d {
                next[p * d + i] = xs[p * d + i] + self.last_c[i] + y[i] as f64;
            }
        }
    }

    /// x′ = μ̄(x, u) and the Jacobians f_x (d × d) and f_u (d × a), column-major, at one point.
    pub fn step_with_jacobian(
        &mut self,
        x: &[f64],
        u: &[f64],
        next: &mut [f64],
        fx: &mut [f64],
        fu: &mut [f64],
    ) {
        let (d, a) = (self.d, self.a);
        let n_in = d + a;
        let g = 1 + n_in;
        assert!(
            self.built_from.is_some(),
            "planning model used before it was built"
        );
        self.load_inputs(x, u, 1);
        match self.activation {
            None => self.finish_affine(x, 1, next),
            Some(act) => {
                self.dual_hidden(act);
                let top = self.ws.act.len() - 1;
                let rows = self.members * self.top_width();
                let ws = &mut self.ws;
                ws.y.clear();
                ws.y.resize(self.d_pad * g, 0.0);
                gemm_acc(
                    &mut ws.y,
                    self.d_pad,
                    View::dense(&self.last_w, self.d_pad, rows),
                    View::dense(&ws.act[top], rows, g),
                );
                self.write_next(x, 1, g, next);
            }
        }
        // Column j of the tangent block is ∂y/∂(x, u)_j (for the affine model: W itself).
        let (tangents, pad) = match self.activation {
            Some(_) => (&self.ws.y[self.d_pad..], self.d_pad),
            None => (&self.last_w[..], self.d_pad),
        };
        for j in 0..n_in {
            for i in 0..d {
                let v = tangents[j * pad + i] as f64;
                if j < d {
                    fx[j * d + i] = v + if i == j { 1.0 } else { 0.0 };
                } else {
                    fu[(j - d) * d + i] = v;
                }
            }
        }
    }

    /// The hidden layers of one point with its tangent columns: act[l] holds g = 1 + n_in
    /// columns, the primal activation then ∂a_l/∂(x, u)_j.
    fn dual_hidden(&mut self, act: Activation) {
        let n_in = self.d + self.a;
        let g = 1 + n_in;
        let rows0 = self.members * self.first_width;
        let ws = &mut self.ws;
        let z0 = &mut ws.z[0];
        z0.resize(rows0, 0.0);
        z0.copy_from_slice(&self.first_b);
        gemm_acc(
            z0,
            rows0,
            View::dense(&self.first_w, rows0, n_in),
            View::dense(&ws.input, n_in, 1),
        );
        // The first layer's tangents are its (folded) weight columns times σ'(z₀).
        ws.act[0].resize(rows0 * g, 0.0);
        ws.deriv.resize(rows0, 0.0);
        apply_with_first(act, &ws.z[0], &mut ws.act[0][..rows0], &mut ws.deriv);
        for j in 0..n_in {
            let w = &self.first_w[j * rows0..(j + 1) * rows0];
            let t = &mut ws.act[0][(1 + j) * rows0..(2 + j) * rows0];
            for ((t, &w), &s) in t.iter_mut().zip(w).zip(&ws.deriv) {
                *t = w * s;
            }
        }
        for (l, layer) in self.hidden.iter().enumerate() {
            let rows = self.members * layer.width;
            let z = &mut ws.z[l + 1];
            z.clear();
            z.resize(rows * g, 0.0);
            z[..rows].copy_from_slice(&layer.b);
            hidden_products(layer, self.members, &ws.act[l], z, g);
            ws.act[l + 1].resize(rows * g, 0.0);
            ws.deriv.resize(rows, 0.0);
            let (z, a) = (&ws.z[l + 1], &mut ws.act[l + 1]);
            apply_with_first(act, &z[..rows], &mut a[..rows], &mut ws.deriv);
            for c in 1..g {
                let (zt, at) = (
                    &z[c * rows..(c + 1) * rows],
                    &mut a[c * rows..(c + 1) * rows],
                );
                for ((a, &z), &s) in at.iter_mut().zip(zt).zip(&ws.deriv) {
                    *a = z * s;
                }
            }
        }
    }
}

/// z[member block, c] += W_member · a[member block, c] for all members and columns.
fn hidden_products(layer: &Hidden, members: usize, a_prev: &[f32], z: &mut [f32], cols: usize) {
    let (h, hp) = (layer.width, layer.prev);
    let (rows, rows_prev) = (members * h, members * hp);
    for m in 0..members {
        gemm_acc(
            &mut z[m * h..],
            rows,
            View::dense(&layer.w[m * h * hp..(m + 1) * h * hp], h, hp),
            View::new(&a_prev[m * hp..], hp, cols, rows_prev),
        );
    }
}
