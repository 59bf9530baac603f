//! Plants: the simulated systems that the harness couples a controller to — the rapier
//! cart-pole and the Kinova Jaco arm in Bullet (through the C++ shim of `csrc/`, feature
//! `bullet`) — and the cart-pole as an FMU model ([`fmu`]). A crate of its own so that the
//! plant FMU's library depends on the plants and the FMI layer only (no command line, no
//! archives, no dynamic loading, no libtorch, and without the `bullet` feature no C++).
//!
//! A plant is driven through [`Plant`]: reset it with a seed, read its observation, step it
//! with an action. Its variables, action box, reward and episode length are those of its task
//! configuration, which the controller reads too.

pub mod cartpole;
pub mod cartpole_analytic;
mod cartpole_params;
pub mod fmu;
pub mod jaco;

pub use cartpole::CartPole;
pub use cartpole_params::CartPoleParams;
pub use jaco::JacoArm;

use limbic::task::TaskConfig;
use thiserror::Error;

#[derive(Debug, Error)]
pub enum PlantError {
    #[error(transparent)]
    Config(#[from] limbic::ConfigError),
    #[error("action has {got} components, the plant takes {expected}")]
    ActionSize { expected: usize, got: usize },
    #[error("action component {index} is {value}: actions must be finite")]
    NonFiniteAction { index: usize, value: f64 },
    #[error("the simulation diverged (non-finite state)")]
    Diverged,
    #[error("physics engine: {0}")]
    Engine(String),
}

/// The plant that simulates `task`, chosen by its `plant.engine`.
pub fn plant_for(task: TaskConfig) -> Result<Box<dyn Plant>, PlantError> {
    let engine = task
        .plant
        .get("engine")
        .and_then(|e| e.as_str())
        .unwrap_or("");
    match engine {
        "rapier2d-f64" => Ok(Box::new(CartPole::new(task)?)),
        "bullet-float64" => Ok(Box::new(JacoArm::new(task)?)),
        other => Err(PlantError::Config(limbic::ConfigError::Invalid {
            file: task.source.clone(),
            field: "plant.engine".into(),
            message: format!("no plant for engine {other:?}"),
        })),
    }
}

pub trait Plant {
    /// The task this plant belongs to: observation and action specs, reward, episode length.
    fn task(&self) -> &TaskConfig;

    /// Start a new episode; the initial state is drawn from the plant's initial-state
    /// distribution by a generator seeded with `seed`.
    fn reset(&mut self, seed: u64);

    /// Current observation (length `task().state_dim()`).
    fn observe(&self, obs: &mut [f64]);

    /// Apply `action` (clamped into the task's action box) for one control period.
    fn step(&mut self, action: &[f64]) -> Result<(), PlantError>;

    /// Physics-engine steps in one control period (for the plant benchmark).
    fn physics_steps_per_control(&self) -> usize {
        1
    }

    fn observation_dim(&self) -> usize {
        self.task().state_dim()
    }

    fn action_dim(&self) -> usize {
        self.task().action_dim()
    }

    /// Whether the last step touched a hard limit (the rail's end, a joint stop). There the
    /// dynamics are not smooth — an impact changes velocities within one control period — and
    /// reports separate those transitions from the rest.
    fn touched_limit(&self) -> bool {
        false
    }

    /// The task's reward r(x, u) (eq 12 with READING-NOTES §1's sign).
    fn reward(&self, obs: &[f64], action: &[f64]) -> f64 {
        self.task().reward.reward(obs, action)
    }

    /// Change the plant's physics: `patch` replaces fields of the task's `plant` section (the
    /// change experiment: a longer, heavier pole; a payload in the hand). The controller is
    /// not told. Takes effect at the next `reset`.
    fn reconfigure(
        &mut self,
        patch: &serde_json::Map<String, serde_json::Value>,
    ) -> Result<(), PlantError>;
}

/// `task` with `patch` applied to its `plant` section.
pub fn patched_task(
    task: &TaskConfig,
    patch: &serde_json::Map<String, serde_json::Value>,
) -> Result<TaskConfig, PlantError> {
    let mut t = task.clone();
    let Some(plant) = t.plant.as_object_mut() else {
        return Err(PlantError::Engine(
            "the task's plant section is not an object".into(),
        ));
    };
    for (k, v) in patch {
        if !plant.contains_key(k) {
            return Err(PlantError::Config(limbic::ConfigError::Invalid {
                file: task.source.clone(),
                field: format!("plant.{k}"),
                message: "a plant change names a field the plant does not have".into(),
            }));
        }
        plant.insert(k.clone(), v.clone());
    }
    Ok(t)
}

/// Check an action and clamp it into the task's box; used by every plant's `step`.
pub fn clamp_action(task: &TaskConfig, action: &[f64], out: &mut [f64]) -> Result<(), PlantError> {
    if action.len() != task.action_dim() {
        return Err(PlantError::ActionSize {
            expected: task.action_dim(),
            got: action.len(),
        });
    }
    for (i, (&a, spec)) in action.iter().zip(&task.action).enumerate() {
        if !a.is_finite() {
            return Err(PlantError::NonFiniteAction { index: i, value: a });
        }
        out[i] = a.clamp(spec.min, spec.max);
    }
    Ok(())
}
