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

pub use limbic_conventions::declarations::{
    ActionSpec, VariableSpec, DEFAULT_OBSERVATION_BOUND, MAX_COMPONENTS,
};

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
        limbic_conventions::declarations::check_interface(
            &check,
            &self.name,
            self.control_dt,
            self.episode_steps,
            &self.observation,
            &self.action,
        )?;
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

/// The plant's part of the task (`limbic-conventions`): what a plant reads of this file.
impl From<&TaskConfig> for limbic_conventions::PlantTask {
    fn from(t: &TaskConfig) -> Self {
        limbic_conventions::PlantTask {
            name: t.name.clone(),
            control_dt: t.control_dt,
            episode_steps: t.episode_steps,
            observation: t.observation.clone(),
            action: t.action.clone(),
            plant: t.plant.clone(),
            source: t.source.clone(),
        }
    }
}

impl From<TaskConfig> for limbic_conventions::PlantTask {
    fn from(t: TaskConfig) -> Self {
        (&t).into()
    }
}
