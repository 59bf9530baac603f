//! What one solve takes and gives: the settings, the errors, the terminal value, and where
//! the time went.

use super::super::box_qp::{QpError, QpSolver};
use crate::config::Check;
use crate::error::ConfigError;
use serde::{Deserialize, Serialize};
use thiserror::Error;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IlqrConfig {
    pub max_iterations: usize,
    /// Stop when an accepted step improves the cost by less than this fraction.
    pub tolerance: f64,
    /// Regularisation schedule: start, floor (below it μ snaps to 0), ceiling, factor.
    pub mu_init: f64,
    pub mu_min: f64,
    pub mu_max: f64,
    pub mu_factor: f64,
    /// Line-search step sizes tried: 1, 1/2, ..., 2^-(n-1).
    pub line_search_steps: usize,
    pub qp_solver: QpSolver,
}

impl IlqrConfig {
    pub fn validate(&self, c: &Check) -> Result<(), ConfigError> {
        c.count("max_iterations", self.max_iterations, 1, 10_000)?;
        c.in_range("tolerance", self.tolerance, 0.0, 1.0)?;
        c.in_range("mu_init", self.mu_init, 0.0, 1e12)?;
        c.in_range("mu_min", self.mu_min, 0.0, 1e12)?;
        c.in_range("mu_max", self.mu_max, self.mu_min, 1e20)?;
        c.in_range("mu_factor", self.mu_factor, 1.0001, 1e3)?;
        c.count("line_search_steps", self.line_search_steps, 1, 64)
    }
}

#[derive(Debug, Error, PartialEq)]
pub enum ControlError {
    #[error("planning horizon must be at least 1 step for iLQR")]
    EmptyHorizon,
    #[error("{what}: expected length {expected}, got {got}")]
    Dimension {
        what: &'static str,
        expected: usize,
        got: usize,
    },
    #[error("{what} has a non-finite value at index {index}")]
    NonFinite { what: &'static str, index: usize },
    #[error(transparent)]
    Qp(#[from] QpError),
    #[error("the control cost R must be positive definite: r_diag[{index}] = {value}")]
    ControlCostNotPositive { index: usize, value: f64 },
    #[error("the backward pass failed even at the largest regularisation")]
    Regularisation,
}

/// A value function for the terminal state: V(x), ∇V and ∇²V (column-major, negative
/// semi-definite), to be maximised.
pub trait TerminalValue {
    fn value(&mut self, x: &[f64], grad: &mut [f64], hess: &mut [f64]) -> f64;
    /// V(x) alone, for rollouts and line searches that need no derivatives (`grad` and
    /// `hess` are scratch). Implementations may skip the derivative work; the value must be
    /// the one `value` returns.
    fn value_only(&mut self, x: &[f64], grad: &mut [f64], hess: &mut [f64]) -> f64 {
        self.value(x, grad, hess)
    }
}

pub enum Terminal<'a> {
    /// The state term of the running cost at x_H, discounted (the traditional iLQR baseline).
    RunningReward,
    /// −γ^H V(x_H) (eq 13).
    Value(&'a mut dyn TerminalValue),
}

/// Where the time of one solve went (seconds).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct IlqrTimings {
    pub jacobians: f64,
    pub terminal: f64,
    pub backward: f64,
    pub qp: f64,
    /// Forward passes (rollouts and line search), including their terminal values.
    pub forward: f64,
    /// The part of `forward` and `terminal` spent evaluating the terminal value in rollouts.
    pub terminal_forward: f64,
}

#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct IlqrStats {
    pub iterations: usize,
    pub converged: bool,
    /// The solve stopped early because the next phase would not have fitted its deadline.
    pub budget_stopped: bool,
    /// Line-search trials (forward passes after the initial rollout).
    pub trials: usize,
    pub initial_cost: f64,
    pub cost: f64,
    pub timings: IlqrTimings,
}
