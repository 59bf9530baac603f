//! The box-constrained QP of control-limited DDP (Tassa, Mansard & Todorov 2014):
//!
//!   min_x ½ xᵀ H x + gᵀ x   subject to   l ≤ x ≤ u,
//!
//! solved by projected Newton — Newton steps on the free variables, a projected Armijo line
//! search, and the clamped set {x_i at a bound with the gradient pushing outward}. Its result
//! carries the free set and the Cholesky factor of H restricted to it, which is exactly what
//! the feedback gain of the backward pass needs. The same problem can be handed to clarabel
//! (an interior-point conic solver), selectable in the configuration; the tests hold the two
//! against each other.

use super::linalg::{cholesky, cholesky_solve};
use serde::{Deserialize, Serialize};
use thiserror::Error;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum QpSolver {
    ProjectedNewton,
    Clarabel,
}

#[derive(Debug, Error, PartialEq)]
pub enum QpError {
    #[error("the QP Hessian is not positive definite on the free set")]
    NotPositiveDefinite,
    #[error("inverted bounds: lower {lower} > upper {upper} at {index}")]
    InvertedBounds {
        index: usize,
        lower: f64,
        upper: f64,
    },
    #[error("clarabel failed: {0}")]
    Clarabel(String),
}

/// Workspace and result of one solve.
#[derive(Debug, Clone, Default)]
pub struct BoxQp {
    n: usize,
    /// `free[i]`: x_i is not clamped at the solution.
    pub free: Vec<bool>,
    /// Cholesky factor of H on the free set (n_free × n_free, column-major).
    pub factor: Vec<f64>,
    pub n_free: usize,
    pub iterations: usize,
    grad: Vec<f64>,
    dir: Vec<f64>,
    trial: Vec<f64>,
    sub: Vec<f64>,
    /// Scratch: the indices of the free set (no allocation per solve).
    free_index: Vec<usize>,
}

const MAX_ITERATIONS: usize = 100;
const GRADIENT_TOLERANCE: f64 = 1e-10;
const ARMIJO: f64 = 0.1;
const STEP_DECREASE: f64 = 0.6;
const MIN_STEP: f64 = 1e-22;

fn objective(h: &[f64], g: &[f64], x: &[f64], n: usize) -> f64 {
    let mut v = 0.0;
    for j in 0..n {
        let mut hx = 0.0;
        for i in 0..n {
            hx += h[j * n + i] * x[i];
        }
        v += x[j] * (0.5 * hx + g[j]);
    }
    v
}

impl BoxQp {
    pub fn new(n: usize) -> Self {
        BoxQp {
            n,
            free: vec![true; n],
            factor: vec![0.0; n * n],
            n_free: n,
            iterations: 0,
            grad: vec![0.0; n],
            dir: vec![0.0; n],
            trial: vec![0.0; n],
            sub: vec![0.0; n * n],
            free_index: Vec::with_capacity(n),
        }
    }

    fn gradient(&mut self, h: &[f64], g: &[f64], x: &[f64]) {
        let n = self.n;
        for i in 0..n {
            let mut s = g[i];
            for j in 0..n {
                s += h[j * n + i] * x[j];
            }
            self.grad[i] = s;
        }
    }

    /// Classify variables (clamped: at a bound with the gradient pointing out) and factor H on
    /// the free ones.
    fn classify_and_factor(
        &mut self,
        h: &[f64],
        x: &[f64],
        lower: &[f64],
        upper: &[f64],
    ) -> Result<(), QpError> {
        let n = self.n;
        for i in 0..n {
            let at_lower = x[i] <= lower[i] && self.grad[i] > 0.0;
            let at_upper = x[i] >= upper[i] && self.grad[i] < 0.0;
            self.free[i] = !(at_lower || at_upper);
        }
        let mut f = std::mem::take(&mut self.free_index);
        f.clear();
        f.extend((0..n).filter(|&i| self.free[i]));
        let nf = f.len();
        self.n_free = nf;
        for (b, &j) in f.iter().enumerate() {
            for (a, &i) in f.iter().enumerate() {
                self.factor[b * nf + a] = h[j * n + i];
            }
        }
        self.free_index = f;
        if nf > 0 && !cholesky(&mut self.factor[..nf * nf], nf) {
            return Err(QpError::NotPositiveDefinite);
        }
        Ok(())
    }

    /// Solve with the chosen solver. `x` holds the warm start on entry and the solution on exit.
    pub fn solve(
        &mut self,
        solver: QpSolver,
        h: &[f64],
        g: &[f64],
        lower: &[f64],
        upper: &[f64],
        x: &mut [f64],
    ) -> Result<(), QpError> {
        let n = self.n;
        for i in 0..n {
            if lower[i] > upper[i] {
                return Err(QpError::InvertedBounds {
                    index: i,
                    lower: lower[i],
                    upper: upper[i],
                });
            }
        }
        match solver {
            QpSolver::ProjectedNewton => self.projected_newton(h, g, lower, upper, x),
            QpSolver::Clarabel => {
                self.iterations = clarabel_box_qp(h, g, lower, upper, x)?;
                // Snap to bounds within the interior-point tolerance, then classify as above.
                for i in 0..n {
                    let tol = 1e-7 * (1.0 + lower[i].abs().max(upper[i].abs()));
                    if x[i] - lower[i] < tol {
                        x[i] = lower[i];
                    } else if upper[i] - x[i] < tol {
                        x[i] = upper[i];
                    }
                }
                self.gradient(h, g, x);
                self.classify_and_factor(h, x, lower, upper)
            }
        }
    }

    fn projected_newton(
        &mut self,
        h: &[f64],
        g: &[f64],
        lower: &[f64],
        upper: &[f64],
        x: &mut [f64],
    ) -> Result<(), QpError> {
        let n = self.n;
        for i in 0..n {
            x[i] = x[i].clamp(lower[i], upper[i]);
        }
        let mut value = objective(h, g, x, n);
        self.iterations = 0;
        for iter in 1..=MAX_ITERATIONS {
            self.iterations = iter;
            self.gradient(h, g, x);
            self.classify_and_factor(h, x, lower, upper)?;
            let nf = self.n_free;
            if nf == 0 {
                break;
            }
            let grad_norm: f64 = (0..n)
                .filter(|&i| self.free[i])
                .map(|i| self.grad[i].powi(2))
                .sum::<f64>()
                .sqrt();
            if grad_norm < GRADIENT_TOLERANCE * (1.0 + value.abs()) {
                break;
            }
            // Newton direction on the free set, zero on the clamped set.
            let mut k = 0;
            for i in 0..n {
                if self.free[i] {
                    self.sub[k] = self.grad[i];
                    k += 1;
                }
            }
            cholesky_solve(&self.factor[..nf * nf], nf, &mut self.sub[..nf]);
            let mut k = 0;
            for i in 0..n {
                self.dir[i] = if self.free[i] {
                    k += 1;
                    -self.sub[k - 1]
                } else {
                    0.0
                };
            }
            let slope: f64 = (0..n).map(|i| self.dir[i] * self.grad[i]).sum();
            if slope >= 0.0 {
                break;
            }
            let mut step = 1.0;
            let accepted = loop {
                for i in 0..n {
                    self.trial[i] = (x[i] + step * self.dir[i]).clamp(lower[i], upper[i]);
                }
                let v = objective(h, g, &self.trial, n);
                if (v - value) / (step * slope) > ARMIJO {
                    break Some(v);
                }
                step *= STEP_DECREASE;
                if step < MIN_STEP {
                    break None;
                }
            };
            let Some(v) = accepted else { break };
            x.copy_from_slice(&self.trial);
            let improvement = value - v;
            value = v;
            if improvement < 1e-14 * (1.0 + value.abs()) {
                // Re-classify at the final point before leaving.
                self.gradient(h, g, x);
                self.classify_and_factor(h, x, lower, upper)?;
                break;
            }
        }
        Ok(())
    }

    /// Solve H_ff y = b on the free set (b and y indexed by the free variables in order).
    pub fn solve_free(&self, b: &mut [f64]) {
        cholesky_solve(&self.factor[..self.n_free * self.n_free], self.n_free, b);
    }
}

/// The same QP through clarabel: min ½xᵀHx + gᵀx s.t. [I; −I] x + s = [u; −l], s ≥ 0.
fn clarabel_box_qp(
    h: &[f64],
    g: &[f64],
    lower: &[f64],
    upper: &[f64],
    x: &mut [f64],
) -> Result<usize, QpError> {
    use clarabel::algebra::CscMatrix;
    use clarabel::solver::{
        DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
    };
    let n = x.len();
    // Upper triangle of H in CSC.
    let (mut colptr, mut rowval, mut nzval) = (vec![0], Vec::new(), Vec::new());
    for j in 0..n {
        for i in 0..=j {
            rowval.push(i);
            nzval.push(0.5 * (h[j * n + i] + h[i * n + j]));
        }
        colptr.push(rowval.len());
    }
    let p = CscMatrix::new(n, n, colptr, rowval, nzval);
    let (mut colptr, mut rowval, mut nzval) = (vec![0], Vec::new(), Vec::new());
    for j in 0..n {
        rowval.extend([j, n + j]);
        nzval.extend([1.0, -1.0]);
        colptr.push(rowval.len());
    }
    let a = CscMatrix::new(2 * n, n, colptr, rowval, nzval);
    let mut b = upper.to_vec();
    b.extend(lower.iter().map(|l| -l));
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(1e-10)
        .tol_gap_rel(1e-10)
        .tol_feas(1e-10)
        .build()
        .map_err(|e| QpError::Clarabel(e.to_string()))?;
    let cones = [SupportedConeT::NonnegativeConeT(2 * n)];
    let mut solver = DefaultSolver::new(&p, g, &a, &b, &cones, settings)
        .map_err(|e| QpError::Clarabel(e.to_string()))?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {
            x.copy_from_slice(&solver.solution.x);
            Ok(solver.info.iterations as usize)
        }
        s => Err(QpError::Clarabel(format!("{s:?}"))),
    }
}
