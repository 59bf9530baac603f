//! Model-based control (paper §IV-A, Algorithm 1): iLQR with box-constrained controls.

pub mod box_qp;
pub mod dynamics;
pub mod ilqr;
pub mod linalg;

pub use box_qp::{BoxQp, QpError, QpSolver};
pub use dynamics::{Dynamics, LinearDynamics};
pub use ilqr::{
    ControlError, Ilqr, IlqrConfig, IlqrStats, IlqrTimings, PhaseCosts, SolveLimits, Terminal,
    TerminalValue,
};
