//! Running a plant for an episode and recording what happened.

use crate::plant::{Plant, PlantError};
use limbic::dynamics::ReplayBuffer;
use limbic::{DataError, Rng};

/// One episode: T+1 observations, T actions, T rewards, and for each step whether the plant
/// touched a hard limit during it.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Episode {
    pub observations: Vec<Vec<f64>>,
    pub actions: Vec<Vec<f64>>,
    pub rewards: Vec<f64>,
    pub touched_limit: Vec<bool>,
}

impl Episode {
    pub fn steps(&self) -> usize {
        self.actions.len()
    }

    pub fn total_reward(&self) -> f64 {
        self.rewards.iter().sum()
    }

    /// Append this episode's transitions to `buffer`, tagged with `index`.
    pub fn store(&self, buffer: &mut ReplayBuffer, index: u32) -> Result<(), DataError> {
        for t in 0..self.steps() {
            buffer.push(
                &self.observations[t],
                &self.actions[t],
                self.rewards[t],
                &self.observations[t + 1],
                index,
            )?;
        }
        Ok(())
    }
}

/// Reset `plant` with `seed` and run `policy` for the task's episode length.
pub fn run_episode(
    plant: &mut dyn Plant,
    seed: u64,
    policy: &mut dyn FnMut(&[f64], &mut [f64]),
) -> Result<Episode, PlantError> {
    let steps = plant.task().episode_steps;
    let (d, a) = (plant.observation_dim(), plant.action_dim());
    plant.reset(seed);
    let mut obs = vec![0.0; d];
    plant.observe(&mut obs);
    let mut ep = Episode {
        observations: vec![obs.clone()],
        actions: Vec::with_capacity(steps),
        rewards: Vec::with_capacity(steps),
        touched_limit: Vec::with_capacity(steps),
    };
    let mut action = vec![0.0; a];
    for _ in 0..steps {
        policy(&obs, &mut action);
        // The plant clamps into the action box; record what it actually applied.
        for (u, spec) in action.iter_mut().zip(&plant.task().action) {
            *u = u.clamp(spec.min, spec.max);
        }
        plant.step(&action)?;
        ep.rewards.push(plant.reward(&obs, &action));
        ep.touched_limit.push(plant.touched_limit());
        plant.observe(&mut obs);
        ep.actions.push(action.clone());
        ep.observations.push(obs.clone());
    }
    Ok(ep)
}

/// Exploration noise for collecting data without a controller: a first-order autoregressive
/// process u_t = ρ u_{t−1} + √(1−ρ²) · scale · ξ_t, ξ ~ N(0, 1), clamped to the action box by
/// the plant. White noise (ρ = 0) at 20 Hz barely moves a hanging pole; correlated pushes swing
/// it and so cover more of the state space the controller will need.
#[derive(Debug, Clone)]
pub struct RandomPolicy {
    pub correlation: f64,
    pub scale: f64,
    previous: Vec<f64>,
    rng: Rng,
}

impl RandomPolicy {
    pub fn new(correlation: f64, scale: f64, action_dim: usize, rng: Rng) -> Self {
        RandomPolicy {
            correlation,
            scale,
            previous: vec![0.0; action_dim],
            rng,
        }
    }

    pub fn act(&mut self, action: &mut [f64]) {
        let innovation = (1.0 - self.correlation * self.correlation).sqrt() * self.scale;
        for (u, prev) in action.iter_mut().zip(&mut self.previous) {
            *prev = self.correlation * *prev + innovation * self.rng.normal();
            *u = *prev;
        }
    }
}
