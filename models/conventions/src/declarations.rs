//! The variables a task file declares: the observations a plant produces and the controller
//! reads, and the actions the controller produces and the plant takes, each with its range.

use crate::config::Check;
use crate::ConfigError;
use serde::{Deserialize, Serialize};

/// The most observation (and action) components a task may declare.
pub const MAX_COMPONENTS: usize = 1024;

/// The range an observation has when its task file declares none: any value a sensor in SI
/// units produces. A task should declare its plant's physical range (it becomes the min/max
/// of the FMU's input, and a value outside it is refused before it reaches learning).
pub const DEFAULT_OBSERVATION_BOUND: f64 = 1e6;

fn default_min() -> f64 {
    -DEFAULT_OBSERVATION_BOUND
}
fn default_max() -> f64 {
    DEFAULT_OBSERVATION_BOUND
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VariableSpec {
    pub name: String,
    pub description: String,
    #[serde(default)]
    pub unit: Option<String>,
    /// The physical range of the observation (default ±[`DEFAULT_OBSERVATION_BOUND`]).
    #[serde(default = "default_min")]
    pub min: f64,
    #[serde(default = "default_max")]
    pub max: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActionSpec {
    pub name: String,
    pub description: String,
    #[serde(default)]
    pub unit: Option<String>,
    pub min: f64,
    pub max: f64,
}

/// The checks of a task's interface: an identifier for a name, a control period, an episode
/// length, and between 1 and [`MAX_COMPONENTS`] observations and actions, each with finite
/// bounds, min below max. The controller's task file and a plant's reading of it both apply them.
pub fn check_interface(
    check: &Check,
    name: &str,
    control_dt: f64,
    episode_steps: usize,
    observation: &[VariableSpec],
    action: &[ActionSpec],
) -> Result<(), ConfigError> {
    if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return Err(check.fail("name", "must be a non-empty identifier ([A-Za-z0-9_])"));
    }
    check.in_range("control_dt", control_dt, 1e-6, 10.0)?;
    check.count("episode_steps", episode_steps, 1, 1_000_000)?;
    check.count("observation", observation.len(), 1, MAX_COMPONENTS)?;
    check.count("action", action.len(), 1, MAX_COMPONENTS)?;
    let observed = observation.iter().map(|o| (o.min, o.max));
    let acted = action.iter().map(|a| (a.min, a.max));
    let named = std::iter::repeat("observation")
        .zip(observed.enumerate())
        .chain(std::iter::repeat("action").zip(acted.enumerate()));
    for (section, (i, (min, max))) in named {
        let c = check.section(&format!("{section}[{i}]"));
        c.all_finite("min", &[min])?;
        c.all_finite("max", &[max])?;
        if min >= max {
            return Err(c.fail("max", format!("{max} must exceed min {min}")));
        }
    }
    Ok(())
}
