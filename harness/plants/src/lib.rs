//! Plants: the simulated systems that the harness couples a controller to — the rapier
//! cart-pole, the same cart-pole on its closed-form equations with friction (RK4,
//! [`cartpole_rk4`]: a second engine for plants the controller was not tuned on), and the
//! Kinova Jaco arm in Bullet (through the C++ shim of `csrc/`, feature
//! `bullet`) — and the cart-pole as an FMU model ([`fmu`]). A crate of its own so that the
//! plant FMU's library depends on the plants and the FMI layer only (no command line, no
//! archives, no dynamic loading, no libtorch, and without the `bullet` feature no C++).
//!
//! A plant is driven through [`Simulation`]: reset it with a seed, read its observation, step
//! it with an action. Its variables, action box and episode length are those of its task file,
//! which the controller reads too; it reads that file as a [`PlantTask`] (`limbic-conventions`),
//! so that this crate — and the plant FMU's library — carries nothing of the controller. The
//! harness adds the controller's view (the reward) in its `plant::Plant`.

pub mod cartpole;
pub mod cartpole_analytic;
mod cartpole_params;
pub mod cartpole_rk4;
pub mod fmu;
pub mod jaco;

pub use cartpole::CartPole;
pub use cartpole_params::CartPoleParams;
pub use cartpole_rk4::CartPoleRk4;
pub use jaco::JacoArm;

pub use limbic_conventions::PlantTask;
use thiserror::Error;

#[derive(Debug, Error)]
pub enum PlantError {
    #[error(transparent)]
    Config(#[from] limbic_conventions::ConfigError),
    #[error("action has {got} components, the plant takes {expected}")]
    ActionSize { expected: usize, got: usize },
    #[error("action component {index} is {value}: actions must be finite")]
    NonFiniteAction { index: usize, value: f64 },
    #[error("the simulation diverged (non-finite state)")]
    Diverged,
    #[error("physics engine: {0}")]
    Engine(String),
}

/// A simulated plant, driven by the harness (whose `plant::Plant` adds the controller's view of
/// the task: its reward) and by the plant FMU.
pub trait Simulation {
    /// The task this plant belongs to: its control period, episode length, observation and
    /// action specs, and physics.
    fn task(&self) -> &PlantTask;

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

    /// Whether the last step touched a hard limit (the rail's end, a joint stop). There the
    /// dynamics are not smooth — an impact changes velocities within one control period — and
    /// reports separate those transitions from the rest.
    fn touched_limit(&self) -> bool {
        false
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
    task: &PlantTask,
    patch: &serde_json::Map<String, serde_json::Value>,
) -> Result<PlantTask, PlantError> {
    let mut t = task.clone();
    patch_plant_section(&mut t.plant, &task.source, patch)?;
    Ok(t)
}

/// Replace fields of a task file's `plant` section (of the file `source`) by `patch`'s: a
/// field the section does not have is refused, and then nothing is changed.
pub fn patch_plant_section(
    section: &mut serde_json::Value,
    source: &str,
    patch: &serde_json::Map<String, serde_json::Value>,
) -> Result<(), PlantError> {
    let Some(plant) = section.as_object_mut() else {
        return Err(PlantError::Engine(
            "the task's plant section is not an object".into(),
        ));
    };
    if let Some(k) = patch.keys().find(|k| !plant.contains_key(*k)) {
        return Err(PlantError::Config(
            limbic_conventions::ConfigError::Invalid {
                file: source.to_string(),
                field: format!("plant.{k}"),
                message: "a plant change names a field the plant does not have".into(),
            },
        ));
    }
    for (k, v) in patch {
        plant.insert(k.clone(), v.clone());
    }
    Ok(())
}

/// Check an action and clamp it into the task's box; used by every plant's `step`.
pub fn clamp_action(task: &PlantTask, action: &[f64], out: &mut [f64]) -> Result<(), PlantError> {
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
