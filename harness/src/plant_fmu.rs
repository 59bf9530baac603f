//! The cart-pole plant FMU's conventions (`limbic_plants::fmu`), taking the harness's task.

use limbic::task::TaskConfig;
use limbic_fmi::Variable;

pub use limbic_plants::fmu::*;

/// The plant FMU's variables for `task` (as its model declares them).
pub fn plant_variables(task: &TaskConfig) -> Vec<Variable> {
    limbic_plants::fmu::plant_variables(&task.into())
}
