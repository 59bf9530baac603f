//! The guide policy of guide actor-critic (GAC, Tangkaratt et al. 2018), as the paper uses it
//! for the terminal value (eqs 14–16) and for H = 0 (eq 37), with the closed forms of its
//! appendix (eqs 50–61).
//!
//! With the actor's Gaussian πθ = N(μ, Σ) (eq 51) and Q expanded to second order around
//! u₀ = μ (eqs 52–53: gradient g₀, Hessian H₀ ≺ 0), the maximiser of E[Q] under
//! KL(π̂‖πθ) ≤ ε and H(π̂) ≥ κ is π̂ = N(μ̂, Σ̂) (eqs 54–55) with
//!
//!   F = (ηΣ⁻¹ − H₀)⁻¹,  μ̂ = F L = μ + F g₀,  Σ̂ = (η + ω) F,
//!
//! where (η, ω) ≥ 0 minimise the dual of eq (58). Written with L = F⁻¹μ + g₀, the terms
//! LᵀFL − ημᵀΣ⁻¹μ of eq (58) equal g₀ᵀFg₀ up to a constant, which avoids cancelling two large
//! numbers when η is large:
//!
//!   g(η, ω) = ηε − ωκ + ½[(η+ω) log|2π(η+ω)F| − η log|2πΣ| + g₀ᵀFg₀].
//!
//! Its gradient is ∂g/∂η = ε − KL(π̂‖πθ) (eq 60) and ∂g/∂ω = H(π̂) − κ (eq 61, whose "1" is
//! the action dimension N_u in general), so at the optimum an active KL bound holds with
//! equality and so does an active entropy bound. The duals are found by projected Newton on
//! the analytic gradient and Hessian with η ∈ [η_min, η_max], ω ∈ [0, ω_max].
//!
//! Feasibility: as η grows π̂ approaches πθ, so the bounds can only both hold if the actor's
//! own entropy H(πθ) = ½ log|2πeΣ| is at least about κ. Otherwise the dual is unbounded below;
//! [`crate::actor_critic::guide_entropy`] lets configurations check this, and the upper bounds stop the solver
//! (`Guide::feasible` is then false).

use crate::actor_critic::GacConfig;
use crate::control::linalg::{cholesky, cholesky_log_det, cholesky_solve};

/// The solved guide policy.
#[derive(Debug, Clone, PartialEq)]
pub struct Guide {
    pub eta: f64,
    pub omega: f64,
    pub kl: f64,
    pub entropy: f64,
    pub iterations: usize,
    /// False if a dual variable reached its upper bound (the two constraints conflict).
    pub feasible: bool,
}

const ETA_MIN: f64 = 1e-10;
const DUAL_MAX: f64 = 1e12;
use crate::actor_critic::config::LOG_2PI;

/// The quantities of one (η, ω): dual value, gradient, Hessian, and the policy's KL/entropy.
#[derive(Debug, Clone, Copy)]
pub struct DualPoint {
    pub value: f64,
    pub grad: [f64; 2],
    pub hess: [f64; 3],
    pub kl: f64,
    pub entropy: f64,
}

/// Reusable buffers for actions of dimension m.
#[derive(Debug, Clone)]
pub struct GuideProblem {
    m: usize,
    /// μ, diag Σ, g₀, H₀ (made ≼ −δI by the caller or by [`make_negative_definite`]).
    pub mu: Vec<f64>,
    pub sigma2: Vec<f64>,
    pub g0: Vec<f64>,
    pub h0: Vec<f64>,
    f: Vec<f64>,
    chol: Vec<f64>,
    col: Vec<f64>,
    fg: Vec<f64>,
    /// π̂'s μ̂ and Σ̂ (column-major m × m) after [`GuideProblem::solve`]: kept here, so that a
    /// solve allocates nothing.
    pub mean: Vec<f64>,
    pub cov: Vec<f64>,
}

impl GuideProblem {
    pub fn new(m: usize) -> Self {
        GuideProblem {
            m,
            mu: vec![0.0; m],
            sigma2: vec![1.0; m],
            g0: vec![0.0; m],
            h0: vec![0.0; m * m],
            f: vec![0.0; m * m],
            chol: vec![0.0; m * m],
            col: vec![0.0; m],
            fg: vec![0.0; m],
            mean: vec![0.0; m],
            cov: vec![0.0; m * m],
        }
    }

    /// F = (ηΣ⁻¹ − H₀)⁻¹ and log|F|.
    fn factor(&mut self, eta: f64) -> f64 {
        let m = self.m;
        for j in 0..m {
            for i in 0..m {
                self.chol[j * m + i] =
                    -self.h0[j * m + i] + if i == j { eta / self.sigma2[i] } else { 0.0 };
            }
        }
        assert!(
            cholesky(&mut self.chol, m),
            "ηΣ⁻¹ − H₀ must be positive definite (H₀ ≺ 0)"
        );
        for j in 0..m {
            self.col.fill(0.0);
            self.col[j] = 1.0;
            cholesky_solve(&self.chol, m, &mut self.col);
            self.f[j * m..(j + 1) * m].copy_from_slice(&self.col);
        }
        for i in 0..m {
            self.fg[i] = (0..m).map(|j| self.f[j * m + i] * self.g0[j]).sum();
        }
        -cholesky_log_det(&self.chol, m)
    }

    /// The dual of eq (58) (without its constant), its gradient (eqs 60–61) and Hessian.
    pub fn dual(&mut self, eta: f64, omega: f64, cfg: &GacConfig) -> DualPoint {
        let m = self.m;
        let mf = m as f64;
        let s = eta + omega;
        let log_det_f = self.factor(eta);
        let log_det_sigma: f64 = self.sigma2.iter().map(|v| v.ln()).sum();
        let log_det_2pi_sf = mf * (LOG_2PI + s.ln()) + log_det_f;
        let g_f_g: f64 = (0..m).map(|i| self.g0[i] * self.fg[i]).sum();
        // tr(Σ⁻¹F), tr((Σ⁻¹F)²), (Fg)ᵀΣ⁻¹(Fg), (Fg)ᵀΣ⁻¹FΣ⁻¹(Fg)
        let tr1: f64 = (0..m).map(|i| self.f[i * m + i] / self.sigma2[i]).sum();
        let mut tr2 = 0.0;
        for i in 0..m {
            for j in 0..m {
                tr2 += self.f[j * m + i] / self.sigma2[j] * self.f[i * m + j] / self.sigma2[i];
            }
        }
        let q1: f64 = (0..m)
            .map(|i| self.fg[i] * self.fg[i] / self.sigma2[i])
            .sum();
        let mut q2 = 0.0;
        for i in 0..m {
            for j in 0..m {
                q2 += self.fg[i] / self.sigma2[i] * self.f[j * m + i] * self.fg[j] / self.sigma2[j];
            }
        }
        let value = eta * cfg.kl_bound - omega * cfg.entropy_bound
            + 0.5 * (s * log_det_2pi_sf - eta * (mf * LOG_2PI + log_det_sigma) + g_f_g);
        let entropy = 0.5 * (mf + log_det_2pi_sf);
        let kl = 0.5 * (s * tr1 + q1 - mf + log_det_sigma - (mf * s.ln() + log_det_f));
        DualPoint {
            value,
            grad: [cfg.kl_bound - kl, entropy - cfg.entropy_bound],
            hess: [
                0.5 * (mf / s - 2.0 * tr1 + s * tr2 + 2.0 * q2),
                0.5 * (mf / s - tr1),
                0.5 * mf / s,
            ],
            kl,
            entropy,
        }
    }

    /// Minimise the dual over η ≥ η_min, ω ≥ 0 by projected Newton from (η₀, ω₀), then form π̂
    /// (into [`GuideProblem::mean`] and [`GuideProblem::cov`]).
    pub fn solve(&mut self, cfg: &GacConfig, start: (f64, f64)) -> Guide {
        let m = self.m;
        let (mut eta, mut omega) = (start.0.max(ETA_MIN), start.1.max(0.0));
        let mut point = self.dual(eta, omega, cfg);
        let mut iterations = 0;
        for _ in 0..100 {
            iterations += 1;
            // Variables at their bound with the gradient pushing outward stay there.
            let eta_fixed =
                (eta <= ETA_MIN && point.grad[0] > 0.0) || (eta >= DUAL_MAX && point.grad[0] < 0.0);
            let omega_fixed =
                (omega <= 0.0 && point.grad[1] > 0.0) || (omega >= DUAL_MAX && point.grad[1] < 0.0);
            let [h11, h12, h22] = point.hess;
            let [g1, g2] = point.grad;
            let (d1, d2) = match (eta_fixed, omega_fixed) {
                (true, true) => break,
                (true, false) => (0.0, -g2 / h22),
                (false, true) => (-g1 / h11.max(1e-300), 0.0),
                (false, false) => {
                    let det = h11 * h22 - h12 * h12;
                    if det > 0.0 && h11 > 0.0 {
                        ((-h22 * g1 + h12 * g2) / det, (h12 * g1 - h11 * g2) / det)
                    } else {
                        (-g1 / h11.abs().max(1e-12), -g2 / h22)
                    }
                }
            };
            let slope = d1 * g1 + d2 * g2;
            if slope >= 0.0 || slope.is_nan() {
                break;
            }
            // Projected backtracking (Armijo) line search.
            let mut step = 1.0;
            let mut accepted = false;
            for _ in 0..60 {
                let (e, o) = (
                    (eta + step * d1).clamp(ETA_MIN, DUAL_MAX),
                    (omega + step * d2).clamp(0.0, DUAL_MAX),
                );
                let trial = self.dual(e, o, cfg);
                // Near the optimum the dual's changes drown in rounding; a step that still
                // shrinks the (scaled) gradient is taken then.
                let roundoff = 1e-12 * (1.0 + point.value.abs());
                if trial.value <= point.value + 1e-4 * step * slope
                    || (trial.value <= point.value + roundoff
                        && free_gradient(e, o, &trial, cfg)
                            < 0.5 * free_gradient(eta, omega, &point, cfg))
                {
                    eta = e;
                    omega = o;
                    point = trial;
                    accepted = true;
                    break;
                }
                step *= 0.5;
            }
            if !accepted || free_gradient(eta, omega, &point, cfg) < 1e-10 {
                break;
            }
        }
        // π̂ at the optimum.
        self.factor(eta);
        let s = eta + omega;
        for i in 0..m {
            self.mean[i] = self.mu[i] + self.fg[i];
        }
        for (c, v) in self.cov.iter_mut().zip(&self.f) {
            *c = s * v;
        }
        Guide {
            eta,
            omega,
            kl: point.kl,
            entropy: point.entropy,
            iterations,
            feasible: eta < DUAL_MAX && omega < DUAL_MAX,
        }
    }
}

/// The size of the gradient components not held by a bound: |KL − ε|/ε and |H − κ|.
fn free_gradient(eta: f64, omega: f64, p: &DualPoint, cfg: &GacConfig) -> f64 {
    let held = |x: f64, lo: f64, g: f64| (x <= lo && g > 0.0) || (x >= DUAL_MAX && g < 0.0);
    let a = if held(eta, ETA_MIN, p.grad[0]) {
        0.0
    } else {
        p.grad[0] / cfg.kl_bound.max(1e-300)
    };
    let b = if held(omega, 0.0, p.grad[1]) {
        0.0
    } else {
        p.grad[1]
    };
    a.abs().max(b.abs())
}

/// Replace the symmetric m × m matrix by its nearest matrix with eigenvalues ≤ −δ, so that the
/// quadratic models of eqs 52–53 and 18–19 curve the right way. Up to 5 × 5 (the cart-pole's
/// state and action) it runs on nalgebra's fixed-size matrices, which allocate nothing and give
/// the same bits as the dynamic ones (the same algorithm; nalgebra's dynamic product switches to
/// matrixmultiply only above 5 × 5; a test compares them); larger ones (the Jaco arm's) take
/// the dynamic path, which allocates.
pub fn make_negative_definite(a: &mut [f64], m: usize, delta: f64) {
    macro_rules! fixed {
        ($n:literal) => {{
            use nalgebra::SMatrix;
            let mat = SMatrix::<f64, $n, $n>::from_fn(|i, j| 0.5 * (a[j * $n + i] + a[i * $n + j]));
            let eig = mat.symmetric_eigen();
            let clamped = eig.eigenvalues.map(|l| l.min(-delta));
            let out = eig.eigenvectors
                * SMatrix::<f64, $n, $n>::from_diagonal(&clamped)
                * eig.eigenvectors.transpose();
            a.copy_from_slice(out.as_slice());
        }};
    }
    match m {
        1 => fixed!(1),
        2 => fixed!(2),
        3 => fixed!(3),
        4 => fixed!(4),
        5 => fixed!(5),
        _ => make_negative_definite_dynamic(a, m, delta),
    }
}

/// [`make_negative_definite`] on nalgebra's dynamic matrices (any size).
pub fn make_negative_definite_dynamic(a: &mut [f64], m: usize, delta: f64) {
    use nalgebra::DMatrix;
    let mat = DMatrix::from_fn(m, m, |i, j| 0.5 * (a[j * m + i] + a[i * m + j]));
    let eig = mat.symmetric_eigen();
    let clamped = eig.eigenvalues.map(|l| l.min(-delta));
    let out = &eig.eigenvectors * DMatrix::from_diagonal(&clamped) * eig.eigenvectors.transpose();
    a.copy_from_slice(out.as_slice());
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fixed-size path gives the dynamic path's bits (so the cart-pole's results did not
    /// move when it stopped allocating), on random symmetric matrices of every fixed size,
    /// definite, indefinite and near-singular.
    #[test]
    fn fixed_sizes_give_the_dynamic_bits() {
        let mut rng = crate::Rng::seed_from_u64(7);
        for m in 1..=5 {
            for case in 0..200 {
                let scale = [1e-6, 1.0, 1e3][case % 3];
                let mut a: Vec<f64> = (0..m * m).map(|_| scale * rng.normal()).collect();
                if case % 7 == 0 {
                    a.iter_mut().for_each(|v| *v = v.abs());
                }
                let mut fixed = a.clone();
                let mut dynamic = a.clone();
                make_negative_definite(&mut fixed, m, 1e-3);
                make_negative_definite_dynamic(&mut dynamic, m, 1e-3);
                let same = fixed
                    .iter()
                    .zip(&dynamic)
                    .all(|(x, y)| x.to_bits() == y.to_bits());
                assert!(same, "m = {m}, case {case}: {fixed:?} vs {dynamic:?}");
            }
        }
    }
}
