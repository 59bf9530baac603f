//! The iLQR backward pass with a box QP per step (Tassa, Mansard & Todorov 2014): the
//! quadratic model of the Q function around the nominal trajectory, the feed-forward step and
//! free set from the box QP, the feedback gain on the free set, and the value update.

use super::{ControlError, Ilqr, IlqrTimings, Terminal};
use crate::control::linalg::{a_b, at_b, at_x, symmetrize};
use crate::reward::QuadraticReward;
use std::time::Instant;

impl Ilqr {
    /// The backward pass; returns the expected-improvement coefficients (ΔV₁, ΔV₂).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn backward(
        &mut self,
        reward: &QuadraticReward,
        discount: f64,
        terminal: &mut Terminal,
        us: &[f64],
        lower: &[f64],
        upper: &[f64],
        h: usize,
        timings: &mut IlqrTimings,
    ) -> Result<(f64, f64), ControlError> {
        let (n, m) = (self.n, self.m);
        let t0 = Instant::now();
        let scale_h = discount.powi(h as i32);
        // Terminal derivatives into vx, vxx.
        let x_h = &self.xs[h * n..(h + 1) * n];
        match terminal {
            Terminal::RunningReward => {
                self.vxx.fill(0.0);
                for i in 0..n {
                    self.vx[i] = scale_h * 2.0 * reward.q_diag[i] * (x_h[i] - reward.goal[i]);
                    self.vxx[i * n + i] = scale_h * 2.0 * reward.q_diag[i];
                }
            }
            Terminal::Value(v) => {
                let t = Instant::now();
                v.value(x_h, &mut self.vx, &mut self.vxx);
                // (the value's Hessian is negative semi-definite, so −γ^H ∇²V is PSD)
                timings.terminal += t.elapsed().as_secs_f64();
                for i in 0..n {
                    self.vx[i] *= -scale_h;
                }
                for i in 0..n * n {
                    self.vxx[i] *= -scale_h;
                }
            }
        }
        let (mut dv1, mut dv2) = (0.0, 0.0);
        let mut qp_time = 0.0;
        for k in (0..h).rev() {
            let scale = discount.powi(k as i32);
            let x = &self.xs[k * n..(k + 1) * n];
            let u = &us[k * m..(k + 1) * m];
            let a = &self.fx[k * n * n..(k + 1) * n * n];
            let b = &self.fu[k * n * m..(k + 1) * n * m];
            // Qx = lx + Aᵀ Vx,  Qu = lu + Bᵀ Vx
            at_x(a, &self.vx, n, n, 0.0, &mut self.qx);
            at_x(b, &self.vx, n, m, 0.0, &mut self.qu);
            for i in 0..n {
                self.qx[i] += scale * 2.0 * reward.q_diag[i] * (x[i] - reward.goal[i]);
            }
            for j in 0..m {
                self.qu[j] += scale * 2.0 * reward.r_diag[j] * u[j];
            }
            // Qxx = lxx + Aᵀ Vxx A, Quu = luu + Bᵀ Vxx B, Qux = Bᵀ Vxx A.
            a_b(&self.vxx, a, n, n, n, 0.0, &mut self.tmp);
            at_b(a, &self.tmp, n, n, n, 0.0, &mut self.qxx);
            at_b(b, &self.tmp, n, m, n, 0.0, &mut self.qux);
            a_b(&self.vxx, b, n, n, m, 0.0, &mut self.tmp2);
            at_b(b, &self.tmp2, n, m, m, 0.0, &mut self.quu);
            for i in 0..n {
                self.qxx[i * n + i] += scale * 2.0 * reward.q_diag[i];
            }
            for j in 0..m {
                self.quu[j * m + j] += scale * 2.0 * reward.r_diag[j];
            }
            self.quu_reg.copy_from_slice(&self.quu);
            self.qux_reg.copy_from_slice(&self.qux);
            if self.mu > 0.0 {
                // Tassa's regularisation V_xx + μI: Quu + μ BᵀB and Qux + μ BᵀA.
                at_b(b, b, n, m, m, 0.0, &mut self.reg[..m * m]);
                for i in 0..m * m {
                    self.quu_reg[i] += self.mu * self.reg[i];
                }
                at_b(b, a, n, m, n, 0.0, &mut self.reg[..m * n]);
                for i in 0..m * n {
                    self.qux_reg[i] += self.mu * self.reg[i];
                }
            }
            symmetrize(&mut self.quu_reg, m);
            // Feed-forward step by the box QP; warm-started from the last iteration's step.
            for j in 0..m {
                self.lower_k[j] = lower[j] - u[j];
                self.upper_k[j] = upper[j] - u[j];
            }
            let t = Instant::now();
            let kk = &mut self.k[k * m..(k + 1) * m];
            self.qp.solve(
                self.config.qp_solver,
                &self.quu_reg,
                &self.qu,
                &self.lower_k,
                &self.upper_k,
                kk,
            )?;
            qp_time += t.elapsed().as_secs_f64();
            // Feedback gain on the free set: K_f = −Quu_ff⁻¹ Qux_f; clamped rows are zero.
            let gain = &mut self.gain[k * m * n..(k + 1) * m * n];
            gain.fill(0.0);
            let nf = self.qp.n_free;
            if nf > 0 {
                for col in 0..n {
                    let mut r = 0;
                    for j in 0..m {
                        if self.qp.free[j] {
                            self.free_rhs[r] = self.qux_reg[col * m + j];
                            r += 1;
                        }
                    }
                    self.qp.solve_free(&mut self.free_rhs[..nf]);
                    let mut r = 0;
                    for j in 0..m {
                        if self.qp.free[j] {
                            gain[col * m + j] = -self.free_rhs[r];
                            r += 1;
                        }
                    }
                }
            }
            let kk = &self.k[k * m..(k + 1) * m];
            // Expected improvement and the value update (with the unregularised Q terms).
            for j in 0..m {
                dv1 += kk[j] * self.qu[j];
                for i in 0..m {
                    dv2 += 0.5 * kk[i] * self.quu[j * m + i] * kk[j];
                }
            }
            // Vx = Qx + Kᵀ Quu k + Kᵀ Qu + Quxᵀ k
            a_b(&self.quu, kk, m, m, 1, 0.0, &mut self.quu_k);
            for i in 0..n {
                let mut v = self.qx[i];
                for j in 0..m {
                    v += gain[i * m + j] * (self.quu_k[j] + self.qu[j])
                        + self.qux[i * m + j] * kk[j];
                }
                self.vx[i] = v;
            }
            // Vxx = Qxx + Kᵀ Quu K + Kᵀ Qux + Quxᵀ K
            a_b(&self.quu, gain, m, m, n, 0.0, &mut self.reg[..m * n]);
            self.vxx.copy_from_slice(&self.qxx);
            at_b(gain, &self.reg[..m * n], m, n, n, 1.0, &mut self.vxx);
            at_b(gain, &self.qux, m, n, n, 1.0, &mut self.vxx);
            at_b(&self.qux, gain, m, n, n, 1.0, &mut self.vxx);
            symmetrize(&mut self.vxx, n);
        }
        timings.qp += qp_time;
        timings.backward += t0.elapsed().as_secs_f64() - qp_time;
        Ok((dv1, dv2))
    }
}
