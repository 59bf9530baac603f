//! The cart-pole of paper §V-A, simulated by rapier (2-D, f64, reduced-coordinate multibody).
//!
//! A cart slides on a prismatic joint limited to [−rail_limit, rail_limit]; a uniform pole
//! hangs from it on a free revolute joint. θ is the pole's angle from upright,
//! counter-clockwise positive, so the pole's centre of mass is at (x − h sin θ, h cos θ).
//! The action u ∈ [−1, 1] is a horizontal force u · force_scale on the cart, held for one
//! control period (`substeps` physics steps).
//!
//! rapier pitfalls handled here: multibody joints get a default angular damping of 0.1 (we set
//! every joint's damping from the model file); link velocities lag the joint state by a step
//! (we read joint coordinates and joint velocities, not body velocities); forces persist (we
//! reset them before applying each action); bodies can fall asleep when still (sleeping is off).

use super::cartpole_analytic::wrap_angle;
use super::{clamp_action, CartPoleParams, PlantError, Simulation};
use limbic_conventions::PlantTask;
use rapier2d_f64::prelude::*;

/// The engine name a task file gives this plant.
pub const ENGINE: &str = super::cartpole_params::ENGINE_RAPIER;

pub struct CartPole {
    task: PlantTask,
    params: CartPoleParams,
    world: PhysicsWorld,
    cart: RigidBodyHandle,
    rail_joint: MultibodyJointHandle,
    pole_joint: MultibodyJointHandle,
    touched_limit: bool,
}

impl CartPole {
    pub fn new(task: PlantTask) -> Result<Self, PlantError> {
        let params = CartPoleParams::from_task(&task)?;
        params.require_engine(&task, ENGINE)?;
        let start = params.initial_mean;
        let (world, cart, rail_joint, pole_joint) = build_world(&params, &task, start);
        Ok(CartPole {
            task,
            params,
            world,
            cart,
            rail_joint,
            pole_joint,
            touched_limit: false,
        })
    }

    pub fn params(&self) -> &CartPoleParams {
        &self.params
    }

    /// Put the plant in the physical state [x, v, θ, θ̇] (a fresh world, forces cleared).
    pub fn set_state(&mut self, state: [f64; 4]) {
        let (world, cart, rail, pole) = build_world(&self.params, &self.task, state);
        self.world = world;
        self.cart = cart;
        self.rail_joint = rail;
        self.pole_joint = pole;
        self.touched_limit = false;
    }

    /// The physical state [x, v, θ, θ̇], read from the joints (θ wrapped to (−π, π]).
    pub fn state(&self) -> [f64; 4] {
        let joints = &self.world.multibody_joints;
        let (mb, rail_link) = joints.get(self.rail_joint).expect("rail joint exists");
        let (_, pole_link) = joints.get(self.pole_joint).expect("pole joint exists");
        let rail = mb.link(rail_link).expect("rail link");
        let pole = mb.link(pole_link).expect("pole link");
        let x = rail.joint().coords()[0];
        let theta = pole.joint().coords()[2];
        let v = mb.joint_velocity(rail)[0];
        let omega = mb.joint_velocity(pole)[0];
        [x, v, wrap_angle(theta), omega]
    }

    /// The observation of the paper: [x, v, θ̇, cos θ, sin θ].
    pub fn observation_of(state: [f64; 4]) -> [f64; 5] {
        let [x, v, theta, omega] = state;
        [x, v, omega, theta.cos(), theta.sin()]
    }
}

fn build_world(
    p: &CartPoleParams,
    task: &PlantTask,
    state: [f64; 4],
) -> (
    PhysicsWorld,
    RigidBodyHandle,
    MultibodyJointHandle,
    MultibodyJointHandle,
) {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, -p.gravity);
    world.integration_parameters.dt = task.control_dt / p.substeps as f64;
    world.integration_parameters.num_solver_iterations = p.solver_iterations;
    let ground = world.insert_body(RigidBodyBuilder::fixed());
    // The cart's rotational inertia is irrelevant (the prismatic joint locks rotation) but
    // must be positive for the solver.
    let cart = world.insert_body(
        RigidBodyBuilder::dynamic()
            .can_sleep(false)
            .additional_mass_properties(MassProperties::new(
                Vector::ZERO,
                p.cart_mass,
                p.cart_mass * 1e-2,
            )),
    );
    let pole = world.insert_body(
        RigidBodyBuilder::dynamic()
            .can_sleep(false)
            .additional_mass_properties(MassProperties::new(
                Vector::new(0.0, p.com_distance()),
                p.pole_mass,
                p.pole_inertia(),
            )),
    );
    let rail = PrismaticJointBuilder::new(Vector::X).limits([-p.rail_limit, p.rail_limit]);
    let rail_joint = world
        .insert_multibody_joint(ground, cart, rail)
        .expect("ground→cart forms a tree");
    let pole_joint = world
        .insert_multibody_joint(cart, pole, RevoluteJointBuilder::new())
        .expect("cart→pole forms a tree");
    let [x, v, theta, omega] = state;
    let (mb, _) = world
        .multibody_joints
        .get_mut(rail_joint)
        .expect("just inserted");
    // The root is created free (3 dofs); forward kinematics makes it fixed like the ground,
    // leaving the two joint dofs [x, θ].
    mb.forward_kinematics(&world.bodies, true);
    assert_eq!(
        mb.ndofs(),
        2,
        "cart-pole multibody has the rail and the pole dof"
    );
    mb.damping_mut()
        .copy_from_slice(&[p.cart_damping, p.pole_damping]);
    mb.apply_displacements(&[x, theta]);
    mb.generalized_velocity_mut().copy_from_slice(&[v, omega]);
    mb.forward_kinematics(&world.bodies, false);
    mb.update_rigid_bodies(&mut world.bodies, true);
    (world, cart, rail_joint, pole_joint)
}

impl Simulation for CartPole {
    fn task(&self) -> &PlantTask {
        &self.task
    }

    fn reconfigure(
        &mut self,
        patch: &serde_json::Map<String, serde_json::Value>,
    ) -> Result<(), PlantError> {
        *self = CartPole::new(super::patched_task(&self.task, patch)?)?;
        Ok(())
    }

    fn touched_limit(&self) -> bool {
        self.touched_limit
    }

    fn physics_steps_per_control(&self) -> usize {
        self.params.substeps
    }

    fn reset(&mut self, seed: u64) {
        self.set_state(self.params.initial_state(seed));
    }

    fn observe(&self, obs: &mut [f64]) {
        obs.copy_from_slice(&Self::observation_of(self.state()));
    }

    fn step(&mut self, action: &[f64]) -> Result<(), PlantError> {
        let mut u = [0.0];
        clamp_action(&self.task, action, &mut u)?;
        let force = u[0] * self.params.force_scale;
        let cart = &mut self.world.bodies[self.cart];
        cart.reset_forces(true);
        cart.add_force(Vector::new(force, 0.0), true);
        // Within this tolerance of the rail's end the limit constraint is (about to be) active.
        let contact = self.params.rail_limit - 1e-3;
        self.touched_limit = false;
        for _ in 0..self.params.substeps {
            self.world.step();
            self.touched_limit |= self.state()[0].abs() >= contact;
        }
        if self.state().iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(PlantError::Diverged)
        }
    }
}
