//! A task configuration (`models/<task>.json`): the plant's variables as the controller sees
//! them, the reward, the episode length and the dynamics model's hyper-parameters.
//!
//! The file also carries a `plant` section (physics for the harness's simulator) and an
//! `experiments` section (settings of the harness's jobs). The controller core keeps both as
//! opaque JSON: it must not depend on how a plant is simulated, and the harness checks those
//! sections itself with the same strictness (unknown or missing fields name file and field).

use crate::config::{parse_json, Check};
use crate::controller::ControllerConfig;
use crate::dynamics::EnsembleConfig;
use crate::error::ConfigError;
use crate::reward::QuadraticReward;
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

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskConfig {
    pub name: String,
    pub description: String,
    /// Seconds between two decisions.
    pub control_dt: f64,
    pub episode_steps: usize,
    pub observation: Vec<VariableSpec>,
    pub action: Vec<ActionSpec>,
    pub reward: QuadraticReward,
    pub dynamics: EnsembleConfig,
    pub controller: ControllerConfig,
    /// Interpreted by the harness's plant only.
    pub plant: serde_json::Value,
    /// Interpreted by the harness's jobs only.
    pub experiments: serde_json::Value,
    /// The file this configuration came from (for error messages); not part of the JSON.
    #[serde(skip)]
    pub source: String,
}

impl TaskConfig {
    /// Parse and validate the text of a task file.
    pub fn from_json(text: &str, file: &str) -> Result<Self, ConfigError> {
        let mut cfg: TaskConfig = parse_json(text, file)?;
        cfg.source = file.to_string();
        cfg.validate()?;
        Ok(cfg)
    }

    pub fn from_path(path: &std::path::Path) -> Result<Self, ConfigError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Io {
            file: file.clone(),
            source,
        })?;
        Self::from_json(&text, &file)
    }

    pub fn state_dim(&self) -> usize {
        self.observation.len()
    }
    pub fn action_dim(&self) -> usize {
        self.action.len()
    }

    pub fn validate(&self) -> Result<(), ConfigError> {
        let check = Check::new(&self.source);
        if self.name.is_empty()
            || !self
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_')
        {
            return Err(check.fail("name", "must be a non-empty identifier ([A-Za-z0-9_])"));
        }
        check.in_range("control_dt", self.control_dt, 1e-6, 10.0)?;
        check.count("episode_steps", self.episode_steps, 1, 1_000_000)?;
        check.count("observation", self.observation.len(), 1, MAX_COMPONENTS)?;
        check.count("action", self.action.len(), 1, MAX_COMPONENTS)?;
        let observed = self.observation.iter().map(|o| (o.min, o.max));
        let acted = self.action.iter().map(|a| (a.min, a.max));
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
        self.reward.validate(
            &check.section("reward"),
            self.state_dim(),
            self.action_dim(),
        )?;
        self.dynamics.validate(&check.section("dynamics"))?;
        self.controller
            .validate(&check.section("controller"), self.action_dim())?;
        Ok(())
    }

    /// Observation ranges as (min, max) vectors.
    pub fn observation_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (
            self.observation.iter().map(|o| o.min).collect(),
            self.observation.iter().map(|o| o.max).collect(),
        )
    }

    /// Action bounds as (min, max) vectors.
    pub fn action_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (
            self.action.iter().map(|a| a.min).collect(),
            self.action.iter().map(|a| a.max).collect(),
        )
    }
}
