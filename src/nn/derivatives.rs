//! Exact derivatives of an [`Mlp`] with respect to its *inputs*.
//!
//! These feed the planner: the dynamics Jacobians ∂f/∂(x, u) for iLQR, and the critic's
//! ∇Q and ∇²Q for the terminal value (eqs 17–19, 52–53).
//!
//! * Jacobian — forward mode: the tangent ∂z_l/∂x of every layer is carried along,
//!   T₀ = W₀, T_{l+1} = W_{l+1} · diag(σ'(z_l)) · T_l. Batched, the tangents of all samples sit
//!   side by side so that each layer costs one matrix product.
//! * Jacobian — reverse mode, for networks with fewer outputs than inputs (the critic's one
//!   against n + m, in every DPG step of eq 9): one backward pass per output,
//!   g_L = e_o, g_{l−1} = diag(σ'(z_{l−1})) W_lᵀ g_l, so it costs n_out passes where forward mode
//!   carries n_in tangents (27 of them for the Jaco arm's critic).
//! * Hessian of a scalar output — since affine maps have no curvature, only the activations
//!   contribute: ∇²y = Σ_l T_lᵀ · diag(g_l ⊙ σ''(z_l)) · T_l with g_l = ∂y/∂a_l, the
//!   reverse-mode adjoint of layer l.

use super::mlp::{col_major, col_major_mut, Mlp, MlpWorkspace};
use faer::linalg::matmul::matmul;
use faer::{Accum, Par};

impl Mlp {
    /// Jacobians ∂y/∂x at each of `batch` inputs. `jac` receives `batch` matrices of shape
    /// `n_out × n_in`, each column-major (entry (i, j) of sample s at `s·n_out·n_in + j·n_out + i`).
    /// Also leaves the forward pass in `ws`; returns the outputs.
    pub fn input_jacobian<'w>(
        &self,
        ws: &'w mut MlpWorkspace,
        x: &[f64],
        batch: usize,
        jac: &mut [f64],
    ) -> &'w [f64] {
        let n = self.n_inputs();
        let n_out = self.n_outputs();
        assert_eq!(jac.len(), n_out * n * batch, "Jacobian buffer size");
        self.forward(ws, x, batch);
        self.reserve_tangents(ws, batch);
        let act = self.spec().activation;
        let last = self.n_layers() - 1;
        if last == 0 {
            let w = self.weight_of(0);
            for s in 0..batch {
                col_major_mut(&mut jac[s * n_out * n..], n_out, n).copy_from(w);
            }
            return &ws.z[0][..n_out * batch];
        }
        // S₀ = diag(σ'(z₀)) W₀ for every sample, then T_{l+1} = W_{l+1} S_l.
        let (_, w0) = self.layer_dims(0);
        {
            let w = self.weight_of(0);
            let s_all = &mut ws.tangent[0];
            let d = &mut ws.deriv[0][..w0 * batch];
            act.first_into(&ws.z[0][..w0 * batch], d);
            for s in 0..batch {
                let d = &d[s * w0..(s + 1) * w0];
                let mut block = col_major_mut(&mut s_all[s * w0 * n..], w0, n);
                for j in 0..n {
                    for i in 0..w0 {
                        block[(i, j)] = w[(i, j)] * d[i];
                    }
                }
            }
        }
        for l in 1..=last {
            let (n_in, n_out_l) = self.layer_dims(l);
            let [s_prev, t_next] = &mut ws.tangent;
            let dst: &mut [f64] = if l == last { jac } else { t_next };
            matmul(
                col_major_mut(dst, n_out_l, n * batch),
                Accum::Replace,
                self.weight_of(l),
                col_major(s_prev, n_in, n * batch),
                1.0,
                Par::Seq,
            );
            if l < last {
                for s in 0..batch {
                    let z = &ws.z[l][s * n_out_l..(s + 1) * n_out_l];
                    for col in
                        t_next[s * n_out_l * n..(s + 1) * n_out_l * n].chunks_exact_mut(n_out_l)
                    {
                        col.iter_mut().zip(z).for_each(|(t, &z)| *t *= act.first(z));
                    }
                }
                ws.tangent.swap(0, 1);
            }
        }
        &ws.z[last][..n_out * batch]
    }

    /// [`Mlp::input_jacobian`] in reverse mode: the same layout and the same values to
    /// rounding (not the same bits: each entry's sums run in another order), at n_out backward
    /// passes instead of n_in forward tangents. Also leaves the forward pass in `ws`; returns
    /// the outputs.
    pub fn input_jacobian_reverse<'w>(
        &self,
        ws: &'w mut MlpWorkspace,
        x: &[f64],
        batch: usize,
        jac: &mut [f64],
    ) -> &'w [f64] {
        let n = self.n_inputs();
        let n_out = self.n_outputs();
        assert_eq!(jac.len(), n_out * n * batch, "Jacobian buffer size");
        self.forward(ws, x, batch);
        let act = self.spec().activation;
        let last = self.n_layers() - 1;
        for o in 0..n_out {
            let [cur, next] = &mut ws.delta;
            let seed = &mut cur[..n_out * batch];
            seed.fill(0.0);
            seed.iter_mut()
                .skip(o)
                .step_by(n_out)
                .for_each(|v| *v = 1.0);
            for l in (0..=last).rev() {
                let (n_in_l, n_out_l) = self.layer_dims(l);
                matmul(
                    col_major_mut(next, n_in_l, batch),
                    Accum::Replace,
                    self.weight_of(l).transpose(),
                    col_major(cur, n_out_l, batch),
                    1.0,
                    Par::Seq,
                );
                if l > 0 {
                    act.scale_by_first(&ws.z[l - 1][..n_in_l * batch], &mut next[..n_in_l * batch]);
                }
                std::mem::swap(cur, next);
            }
            // `cur` holds ∂y_o/∂x of every sample now (n × batch, column-major).
            for s in 0..batch {
                for j in 0..n {
                    jac[s * n_out * n + j * n_out + o] = cur[s * n + j];
                }
            }
        }
        &ws.z[last][..n_out * batch]
    }

    /// Value, gradient ∇ₓy (length n_in) and Hessian ∇²ₓy (n_in × n_in, symmetric, column-major)
    /// of a scalar-output network at one input.
    pub fn input_gradient_hessian(
        &self,
        ws: &mut MlpWorkspace,
        x: &[f64],
        grad: &mut [f64],
        hess: &mut [f64],
    ) -> f64 {
        self.input_gradient_hessian_from(ws, x, 0, grad, hess)
    }

    /// [`Mlp::input_gradient_hessian`] with the Hessian of the trailing inputs x[first..] only
    /// ((n_in − first)², column-major); the gradient is still the full ∇ₓy. Forward tangents are
    /// carried for those directions alone, so the guide policy's ∇²ᵤQ costs m tangent columns
    /// instead of n + m.
    pub fn input_gradient_hessian_from(
        &self,
        ws: &mut MlpWorkspace,
        x: &[f64],
        first: usize,
        grad: &mut [f64],
        hess: &mut [f64],
    ) -> f64 {
        let n_all = self.n_inputs();
        assert_eq!(
            self.n_outputs(),
            1,
            "gradient/Hessian need a scalar-output network"
        );
        assert!(first < n_all, "Hessian block start beyond the inputs");
        let n = n_all - first;
        assert_eq!(grad.len(), n_all, "gradient buffer size");
        assert_eq!(hess.len(), n * n, "Hessian buffer size");
        let y = self.forward(ws, x, 1)[0];
        self.reserve_tangents(ws, 1);
        let act = self.spec().activation;
        let last = self.n_layers() - 1;
        hess.fill(0.0);
        if last == 0 {
            for (j, g) in grad.iter_mut().enumerate() {
                *g = self.weight_of(0)[(0, j)];
            }
            return y;
        }
        // Forward tangents T_l = ∂z_l/∂x of the hidden layers.
        for l in 0..last {
            let (n_in, n_out) = self.layer_dims(l);
            if l == 0 {
                col_major_mut(&mut ws.layer_tangents[0], n_out, n)
                    .copy_from(self.weight_of(0).subcols(first, n));
            } else {
                let (before, after) = ws.layer_tangents.split_at_mut(l);
                let s_prev = &mut ws.scratch;
                let t_prev = &before[l - 1];
                let d = &mut ws.deriv[0][..n_in];
                act.first_into(&ws.z[l - 1][..n_in], d);
                for j in 0..n {
                    for i in 0..n_in {
                        s_prev[j * n_in + i] = t_prev[j * n_in + i] * d[i];
                    }
                }
                matmul(
                    col_major_mut(&mut after[0], n_out, n),
                    Accum::Replace,
                    self.weight_of(l),
                    col_major(s_prev, n_in, n),
                    1.0,
                    Par::Seq,
                );
            }
        }
        // Reverse adjoints g_l = ∂y/∂a_l, accumulating the Hessian terms on the way down.
        let (_, w_top) = self.layer_dims(last - 1);
        let [g, g_next] = &mut ws.tangent;
        for i in 0..w_top {
            g[i] = self.weight_of(last)[(0, i)];
        }
        for l in (0..last).rev() {
            let (n_in, n_out) = self.layer_dims(l);
            let t = &ws.layer_tangents[l];
            let [d1, d2] = &mut ws.deriv;
            act.first_into(&ws.z[l][..n_out], &mut d1[..n_out]);
            act.second_into(&ws.z[l][..n_out], &mut d2[..n_out]);
            // U = diag(g ⊙ σ''(z)) T_l, then H += T_lᵀ U.
            let u = &mut ws.scratch;
            for i in 0..n_out {
                d2[i] *= g[i];
            }
            for j in 0..n {
                for i in 0..n_out {
                    u[j * n_out + i] = t[j * n_out + i] * d2[i];
                }
            }
            matmul(
                col_major_mut(hess, n, n),
                Accum::Add,
                col_major(t, n_out, n).transpose(),
                col_major(u, n_out, n),
                1.0,
                Par::Seq,
            );
            // ∂y/∂z_l = g ⊙ σ'(z_l), then g_{l-1} = W_lᵀ ∂y/∂z_l (or the input gradient).
            for i in 0..n_out {
                g[i] *= d1[i];
            }
            let dst: &mut [f64] = if l == 0 { grad } else { g_next };
            matmul(
                col_major_mut(dst, n_in, 1),
                Accum::Replace,
                self.weight_of(l).transpose(),
                col_major(g, n_out, 1),
                1.0,
                Par::Seq,
            );
            if l > 0 {
                std::mem::swap(g, g_next);
            }
        }
        y
    }
}
