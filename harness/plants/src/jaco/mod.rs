//! The Jaco reaching task of paper §V-B: a torque-controlled Kinova Jaco 2 arm (our model,
//! `models/jaco.json`) simulated by Bullet through the C++ shim `csrc/jaco_bullet.cpp`.
//!
//! The 21-dimensional observation (READING-NOTES §9: the paper names 15 of its dimensions) is
//! the six joint angles, the six joint velocities, the end-effector position, and — our
//! choice for the remaining six — the end-effector's linear velocity (J(q) q̇) and the hand's
//! axis (the last joint's axis, a unit vector): the velocity tells the model where the
//! end-effector goes next, the axis the orientation the position alone does not. Positions,
//! angles and velocities are read from Bullet; the velocity and axis are computed from them
//! with the arm's DH kinematics. The action is six torque commands in [−1, 1], times each
//! joint's peak torque, held for one control period (`control_dt / physics_dt` Bullet steps).
//! As in Kinova's torque-control mode, the arm adds gravity compensation to the command
//! (`gravity_compensation` in the model file): a zero command holds the arm where it is.

pub mod bullet;
pub mod kinematics;
pub mod model;

pub use bullet::{ArmReading, BulletArm, BulletError};
pub use kinematics::Kinematics;
pub use model::{JacoParams, JOINTS};

use super::{clamp_action, PlantError, Simulation};
use limbic_conventions::PlantTask;
use limbic_conventions::Rng;

pub struct JacoArm {
    task: PlantTask,
    params: JacoParams,
    kinematics: Kinematics,
    arm: BulletArm,
    substeps: usize,
    touched_limit: bool,
}

impl From<BulletError> for PlantError {
    fn from(e: BulletError) -> Self {
        match e {
            BulletError::Diverged => PlantError::Diverged,
            other => PlantError::Engine(other.to_string()),
        }
    }
}

/// How close (rad) to a joint stop counts as touching it.
const LIMIT_MARGIN: f64 = 1e-3;

impl JacoArm {
    pub fn new(task: PlantTask) -> Result<Self, PlantError> {
        let params = JacoParams::from_task(&task)?;
        if task.state_dim() != 21 || task.action_dim() != JOINTS {
            return Err(PlantError::Config(limbic_conventions::ConfigError::Invalid {
                file: task.source.clone(),
                field: "observation".into(),
                message: format!(
                    "the Jaco plant gives 21 observations and takes {JOINTS} actions (the task has {} and {})",
                    task.state_dim(),
                    task.action_dim()
                ),
            }));
        }
        let kinematics = Kinematics::new(&params);
        let mut arm = BulletArm::new(&params)?;
        arm.reset(&params.start_pose, &[0.0; JOINTS])?;
        let substeps = params.substeps(task.control_dt);
        Ok(JacoArm {
            task,
            params,
            kinematics,
            arm,
            substeps,
            touched_limit: false,
        })
    }

    pub fn params(&self) -> &JacoParams {
        &self.params
    }

    pub fn kinematics(&self) -> &Kinematics {
        &self.kinematics
    }

    /// Put the arm at joint angles q and velocities q̇ (a fresh Bullet world).
    pub fn set_state(&mut self, q: &[f64; JOINTS], qd: &[f64; JOINTS]) -> Result<(), PlantError> {
        self.arm.reset(q, qd)?;
        self.touched_limit = false;
        Ok(())
    }

    /// What Bullet reports now.
    pub fn reading(&self) -> ArmReading {
        self.arm.read()
    }

    /// Apply joint torques in N·m (not commands; no clamping) for `physics_steps` Bullet steps.
    pub fn apply_torques(
        &mut self,
        torque: &[f64; JOINTS],
        physics_steps: usize,
    ) -> Result<(), PlantError> {
        self.advance(torque, physics_steps).map(|_| ())
    }

    /// [`JacoArm::apply_torques`], returning the joint angles after the steps.
    fn advance(
        &mut self,
        torque: &[f64; JOINTS],
        physics_steps: usize,
    ) -> Result<[f64; JOINTS], PlantError> {
        self.arm.step(torque, physics_steps)?;
        let q = self.arm.read().q;
        self.touched_limit = (0..JOINTS).any(|i| {
            self.params
                .limits(i)
                .is_some_and(|(lo, hi)| q[i] <= lo + LIMIT_MARGIN || q[i] >= hi - LIMIT_MARGIN)
        });
        Ok(q)
    }

    /// The distance from the end-effector to the goal, m.
    pub fn distance_to_goal(&self) -> f64 {
        let p = self.arm.read().end_effector;
        (0..3)
            .map(|k| (p[k] - self.params.goal[k]).powi(2))
            .sum::<f64>()
            .sqrt()
    }

    pub fn substeps(&self) -> usize {
        self.substeps
    }
}

impl Simulation for JacoArm {
    fn task(&self) -> &PlantTask {
        &self.task
    }

    fn reconfigure(
        &mut self,
        patch: &serde_json::Map<String, serde_json::Value>,
    ) -> Result<(), PlantError> {
        *self = JacoArm::new(super::patched_task(&self.task, patch)?)?;
        Ok(())
    }

    fn reset(&mut self, seed: u64) {
        let mut rng = Rng::seed_from_u64(seed);
        let q: [f64; JOINTS] = std::array::from_fn(|i| {
            let mut q = self.params.start_pose[i] + self.params.initial_std * rng.normal();
            if let Some((lo, hi)) = self.params.limits(i) {
                q = q.clamp(lo + LIMIT_MARGIN, hi - LIMIT_MARGIN);
            }
            q
        });
        // A world that was built once builds again: the arm's description is unchanged.
        self.set_state(&q, &[0.0; JOINTS])
            .expect("rebuilding an arm that was built before");
    }

    fn observe(&self, obs: &mut [f64]) {
        let r = self.arm.read();
        obs[..JOINTS].copy_from_slice(&r.q);
        obs[JOINTS..2 * JOINTS].copy_from_slice(&r.qd);
        obs[12..15].copy_from_slice(&r.end_effector);
        let v = self.kinematics.jacobian(&r.q) * nalgebra::Vector6::from(r.qd);
        obs[15..18].copy_from_slice(v.as_slice());
        // The hand's axis is the last link frame's z axis (the last joint turns about it).
        obs[18..21].copy_from_slice(&[r.rotation[2], r.rotation[5], r.rotation[8]]);
    }

    fn step(&mut self, action: &[f64]) -> Result<(), PlantError> {
        let mut u = [0.0; JOINTS];
        clamp_action(&self.task, action, &mut u)?;
        let peak: [f64; JOINTS] = std::array::from_fn(|i| self.params.links[i].peak_torque);
        let command: [f64; JOINTS] = std::array::from_fn(|i| u[i] * peak[i]);
        if !self.params.gravity_compensation {
            return self.apply_torques(&command, self.substeps);
        }
        let mut touched = false;
        let mut q = self.arm.read().q;
        for _ in 0..self.substeps {
            let g = self.kinematics.gravity_torque(&q);
            let torque: [f64; JOINTS] =
                std::array::from_fn(|i| (command[i] + g[i]).clamp(-peak[i], peak[i]));
            q = self.advance(&torque, 1)?;
            touched |= self.touched_limit;
        }
        self.touched_limit = touched;
        Ok(())
    }

    fn touched_limit(&self) -> bool {
        self.touched_limit
    }

    fn physics_steps_per_control(&self) -> usize {
        self.substeps
    }
}
