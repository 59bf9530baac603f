//! A plant's reading of a task file: the interface it shares with the controller (control
//! period, episode length, observations, actions) and its own `plant` section. The controller's
//! sections are the controller's business: a plant reads past them, so that a plant (and the
//! plant FMU) needs nothing of the controller to start.

use crate::config::{parse_json, Check};
use crate::declarations::{check_interface, ActionSpec, VariableSpec};
use crate::ConfigError;
use serde::Deserialize;

#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct PlantTask {
    pub name: String,
    /// Seconds between two decisions: the period a plant holds an action for.
    pub control_dt: f64,
    pub episode_steps: usize,
    pub observation: Vec<VariableSpec>,
    pub action: Vec<ActionSpec>,
    /// The physics, interpreted by the plant alone.
    pub plant: serde_json::Value,
    /// The file this came from (for error messages); not part of the JSON.
    #[serde(skip)]
    pub source: String,
}

impl PlantTask {
    /// Parse the text of a task file and check the interface as the controller checks it.
    pub fn from_json(text: &str, file: &str) -> Result<Self, ConfigError> {
        let mut task: PlantTask = parse_json(text, file)?;
        task.source = file.to_string();
        check_interface(
            &Check::new(file),
            &task.name,
            task.control_dt,
            task.episode_steps,
            &task.observation,
            &task.action,
        )?;
        Ok(task)
    }

    pub fn state_dim(&self) -> usize {
        self.observation.len()
    }

    pub fn action_dim(&self) -> usize {
        self.action.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TASK: &str = r#"{
        "name": "t", "description": "d", "control_dt": 0.05, "episode_steps": 10,
        "observation": [{"name": "x", "description": "position", "min": -1, "max": 1}],
        "action": [{"name": "u", "description": "force", "min": -1, "max": 1}],
        "controller": {"anything": "the controller's"},
        "plant": {"engine": "e"}
    }"#;

    #[test]
    fn a_plant_reads_its_part_and_past_the_controllers() {
        let t = PlantTask::from_json(TASK, "t.json").unwrap();
        assert_eq!((t.state_dim(), t.action_dim()), (1, 1));
        assert_eq!(t.plant["engine"], "e");
        assert_eq!(t.source, "t.json");
    }

    #[test]
    fn the_interface_is_checked_as_the_controller_checks_it() {
        let bad = TASK.replace(
            r#""min": -1, "max": 1}],
        "action""#,
            r#""min": 1, "max": -1}],
        "action""#,
        );
        let e = PlantTask::from_json(&bad, "t.json")
            .unwrap_err()
            .to_string();
        assert!(e.contains("observation[0].max"), "{e}");
        let unknown = TASK.replace(r#""name": "x","#, r#""name": "x", "colour": 1,"#);
        let e = PlantTask::from_json(&unknown, "t.json")
            .unwrap_err()
            .to_string();
        assert!(e.contains("colour"), "{e}");
    }
}
