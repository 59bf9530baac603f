//! The arithmetic the planner evaluates its networks in (`controller.planning_precision`),
//! and the one learning trains them in (`controller.training_precision`).

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Precision {
    /// f32 copies rebuilt after each fit: the ensemble mean
    /// ([`crate::dynamics::PlanningEnsemble`]) and the actor and critic ([`super::Mlp32`]),
    /// within 1e-5 of f64.
    #[default]
    F32,
    /// The f64 networks themselves (the reference the f32 path is checked against).
    F64,
}
