//! The plants as the harness drives them: a plant of `limbic-plants` (which reads only its part
//! of the task file) with the whole task beside it, so that jobs see the controller's view too —
//! the reward (eq 12) a run scores and learns from.

use limbic::task::TaskConfig;
use limbic_plants::Simulation;
use std::ops::{Deref, DerefMut};

pub use limbic_plants::{
    cartpole_analytic, clamp_action, patch_plant_section, CartPoleParams, PlantError, PlantTask,
};

/// The rapier cart-pole (`plant.engine` = "rapier2d-f64").
pub type CartPole = Simulated<limbic_plants::CartPole>;

/// The cart-pole on its closed-form equations with friction, RK4 (`plant.engine` =
/// "cartpole-rk4").
pub type CartPoleRk4 = Simulated<limbic_plants::CartPoleRk4>;

/// The Kinova Jaco arm in Bullet, and what its tests and experiments use of it.
pub mod jaco {
    pub use limbic_plants::jaco::*;

    /// The arm (`plant.engine` = "bullet-float64").
    pub type JacoArm = super::Simulated<limbic_plants::JacoArm>;
}

pub use jaco::JacoArm;

/// The plant that simulates `task`, chosen by its `plant.engine`.
pub fn plant_for(task: TaskConfig) -> Result<Box<dyn Plant>, PlantError> {
    let engine = task
        .plant
        .get("engine")
        .and_then(|e| e.as_str())
        .unwrap_or("");
    match engine {
        "rapier2d-f64" => Ok(Box::new(CartPole::new(task)?)),
        limbic_plants::cartpole_rk4::ENGINE => Ok(Box::new(CartPoleRk4::new(task)?)),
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

/// A simulation and the task it was made from. Dereferences to the simulation, for what a
/// particular plant offers beyond [`Plant`] (the cart-pole's state, the arm's kinematics).
pub struct Simulated<S> {
    simulation: S,
    task: TaskConfig,
}

impl Simulated<limbic_plants::CartPole> {
    pub fn new(task: TaskConfig) -> Result<Self, PlantError> {
        let simulation = limbic_plants::CartPole::new((&task).into())?;
        Ok(Simulated { simulation, task })
    }
}

impl Simulated<limbic_plants::CartPoleRk4> {
    pub fn new(task: TaskConfig) -> Result<Self, PlantError> {
        let simulation = limbic_plants::CartPoleRk4::new((&task).into())?;
        Ok(Simulated { simulation, task })
    }
}

impl Simulated<limbic_plants::JacoArm> {
    pub fn new(task: TaskConfig) -> Result<Self, PlantError> {
        let simulation = limbic_plants::JacoArm::new((&task).into())?;
        Ok(Simulated { simulation, task })
    }
}

impl<S> Deref for Simulated<S> {
    type Target = S;
    fn deref(&self) -> &S {
        &self.simulation
    }
}

impl<S> DerefMut for Simulated<S> {
    fn deref_mut(&mut self) -> &mut S {
        &mut self.simulation
    }
}

impl<S: Simulation> Plant for Simulated<S> {
    fn task(&self) -> &TaskConfig {
        &self.task
    }

    fn reset(&mut self, seed: u64) {
        self.simulation.reset(seed)
    }

    fn observe(&self, obs: &mut [f64]) {
        self.simulation.observe(obs)
    }

    fn step(&mut self, action: &[f64]) -> Result<(), PlantError> {
        self.simulation.step(action)
    }

    fn physics_steps_per_control(&self) -> usize {
        self.simulation.physics_steps_per_control()
    }

    fn touched_limit(&self) -> bool {
        self.simulation.touched_limit()
    }

    /// The simulation checks and applies the patch first: if it refuses, nothing changes.
    fn reconfigure(
        &mut self,
        patch: &serde_json::Map<String, serde_json::Value>,
    ) -> Result<(), PlantError> {
        self.simulation.reconfigure(patch)?;
        patch_plant_section(&mut self.task.plant, &self.task.source, patch)
    }
}
