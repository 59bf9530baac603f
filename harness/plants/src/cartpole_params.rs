//! The `plant` section of `models/cartpole.json`: the cart-pole's physics.

use limbic_conventions::config::{parse_value, Check};
use limbic_conventions::ConfigError;
use serde::{Deserialize, Serialize};

/// The engine names a task file gives the cart-pole: rapier ([`crate::CartPole`]) and the
/// closed-form equations with friction ([`crate::CartPoleRk4`]).
pub const ENGINE_RAPIER: &str = "rapier2d-f64";
pub const ENGINE_RK4: &str = "cartpole-rk4";

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CartPoleParams {
    /// Which simulator implements this plant: "rapier2d-f64", or "cartpole-rk4" (the
    /// closed-form equations with viscous friction, [`crate::cartpole_rk4`]).
    pub engine: String,
    /// kg.
    pub cart_mass: f64,
    /// kg; the pole is a uniform rod pivoting at one end.
    pub pole_mass: f64,
    /// m.
    pub pole_length: f64,
    /// m/s², downwards.
    pub gravity: f64,
    /// N at u = 1.
    pub force_scale: f64,
    /// The cart's rail is [−rail_limit, rail_limit] m (a prismatic joint limit).
    pub rail_limit: f64,
    /// rapier multibody joint damping of the cart's and the pole's joint (rapier applies a
    /// default of 0.1 to angular joints; limbic sets both from here). On "cartpole-rk4":
    /// viscous friction, N·s/m on the cart and N·m·s/rad on the pole.
    pub cart_damping: f64,
    pub pole_damping: f64,
    /// Physics steps per control step (RK4 steps on "cartpole-rk4"; it has no solver, and
    /// ignores `solver_iterations`).
    pub substeps: usize,
    pub solver_iterations: usize,
    /// Mean and standard deviation of the initial [x, v, θ, θ̇] (θ = 0 upright, π hanging).
    pub initial_mean: [f64; 4],
    pub initial_std: [f64; 4],
}

impl CartPoleParams {
    pub fn from_task(task: &limbic_conventions::PlantTask) -> Result<Self, ConfigError> {
        let p: CartPoleParams = parse_value(&task.plant, &task.source, "plant")?;
        p.validate(&Check::new(&task.source).section("plant"))?;
        Ok(p)
    }

    pub fn validate(&self, c: &Check) -> Result<(), ConfigError> {
        if self.engine != ENGINE_RAPIER && self.engine != ENGINE_RK4 {
            return Err(c.fail(
                "engine",
                format!(
                    "unknown engine {:?} (expected {:?} or {:?})",
                    self.engine, ENGINE_RAPIER, ENGINE_RK4
                ),
            ));
        }
        c.in_range("cart_mass", self.cart_mass, 1e-3, 1e3)?;
        c.in_range("pole_mass", self.pole_mass, 1e-3, 1e3)?;
        c.in_range("pole_length", self.pole_length, 1e-2, 1e2)?;
        c.in_range("gravity", self.gravity, 0.0, 100.0)?;
        c.in_range("force_scale", self.force_scale, 0.0, 1e4)?;
        c.in_range("rail_limit", self.rail_limit, 1e-2, 1e3)?;
        c.in_range("cart_damping", self.cart_damping, 0.0, 1e3)?;
        c.in_range("pole_damping", self.pole_damping, 0.0, 1e3)?;
        c.count("substeps", self.substeps, 1, 10_000)?;
        c.count("solver_iterations", self.solver_iterations, 1, 1_000)?;
        c.all_finite("initial_mean", &self.initial_mean)?;
        for (i, &s) in self.initial_std.iter().enumerate() {
            c.non_negative(&format!("initial_std[{i}]"), s)?;
        }
        if self.initial_mean[0].abs() >= self.rail_limit {
            return Err(c.fail("initial_mean[0]", "the cart must start inside the rail"));
        }
        Ok(())
    }

    /// An error unless the task names `engine` (each plant type simulates one engine: a task
    /// for the other must not run on this one unnoticed).
    pub fn require_engine(
        &self,
        task: &limbic_conventions::PlantTask,
        engine: &str,
    ) -> Result<(), ConfigError> {
        if self.engine == engine {
            return Ok(());
        }
        Err(Check::new(&task.source).section("plant").fail(
            "engine",
            format!(
                "this plant simulates {engine:?}, the task asks for {:?}",
                self.engine
            ),
        ))
    }

    /// An episode's initial [x, v, θ, θ̇]: N(initial_mean, initial_std²) drawn by a generator
    /// seeded with `seed`, the cart kept on the rail.
    pub fn initial_state(&self, seed: u64) -> [f64; 4] {
        let mut rng = limbic_conventions::Rng::seed_from_u64(seed);
        let mut s = [0.0; 4];
        for (i, s) in s.iter_mut().enumerate() {
            *s = self.initial_mean[i] + self.initial_std[i] * rng.normal();
        }
        s[0] = s[0].clamp(-self.rail_limit, self.rail_limit);
        s
    }

    /// Distance from the pivot to the pole's centre of mass.
    pub fn com_distance(&self) -> f64 {
        0.5 * self.pole_length
    }

    /// The pole's moment of inertia about its centre of mass (uniform rod).
    pub fn pole_inertia(&self) -> f64 {
        self.pole_mass * self.pole_length * self.pole_length / 12.0
    }
}
