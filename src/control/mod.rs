//! Model-based control (paper §IV-A, Algorithm 1): iLQR with box-constrained controls.

pub mod box_qp;
pub mod linalg;

pub use box_qp::{BoxQp, QpError, QpSolver};
