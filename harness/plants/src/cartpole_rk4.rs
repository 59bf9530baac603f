//! The cart-pole on its closed-form equations of motion ([`super::cartpole_analytic`]),
//! integrated by classical RK4, with viscous friction instead of rapier's joint damping: a
//! second physics engine (`"engine": "cartpole-rk4"`), so that a controller tuned on the rapier
//! plant can be tried on one it has never seen.
//!
//! Friction: the cart feels −`cart_damping` · v (N·s/m) and the pole −`pole_damping` · θ̇
//! (N·m·s/rad) about its pivot. The rail's ends are perfectly inelastic stops: a cart that
//! reaches ±`rail_limit` stops there, and the impulse that stops it changes θ̇ as the coupled
//! mass matrix says (Δθ̇ = m_p h cos θ · Δv / J, the pole's momentum about the pivot kept).

use super::cartpole_analytic::{derivative, wrap_angle};
use super::{clamp_action, CartPoleParams, PlantError, Simulation};
use limbic_conventions::PlantTask;

/// The engine name a task file gives this plant.
pub const ENGINE: &str = super::cartpole_params::ENGINE_RK4;

pub struct CartPoleRk4 {
    task: PlantTask,
    params: CartPoleParams,
    state: [f64; 4],
    touched_limit: bool,
}

impl CartPoleRk4 {
    pub fn new(task: PlantTask) -> Result<Self, PlantError> {
        let params = CartPoleParams::from_task(&task)?;
        params.require_engine(&task, ENGINE)?;
        let state = params.initial_mean;
        Ok(CartPoleRk4 {
            task,
            params,
            state,
            touched_limit: false,
        })
    }

    pub fn params(&self) -> &CartPoleParams {
        &self.params
    }

    /// The physical state [x, v, θ, θ̇] (θ wrapped to (−π, π]).
    pub fn state(&self) -> [f64; 4] {
        let [x, v, theta, omega] = self.state;
        [x, v, wrap_angle(theta), omega]
    }

    pub fn set_state(&mut self, state: [f64; 4]) {
        self.state = state;
        self.touched_limit = false;
    }

    /// One RK4 step of `dt` under `force`, with friction.
    fn rk4(&mut self, force: f64, dt: f64) {
        let p = &self.params;
        let f = |s: [f64; 4]| {
            let mut d = derivative(p, s, force - p.cart_damping * s[1]);
            // The pole's friction torque, through the same mass matrix as eq. of motion.
            let (m, h) = (p.pole_mass, p.com_distance());
            let big_m = p.cart_mass + m;
            let j = p.pole_inertia() + m * h * h;
            let a12 = -m * h * s[2].cos();
            let det = big_m * j - a12 * a12;
            let tau = -p.pole_damping * s[3];
            d[1] += -a12 * tau / det;
            d[3] += big_m * tau / det;
            d
        };
        let s = self.state;
        let add = |k: [f64; 4], c: f64| std::array::from_fn(|i| s[i] + c * k[i]);
        let k1 = f(s);
        let k2 = f(add(k1, dt / 2.0));
        let k3 = f(add(k2, dt / 2.0));
        let k4 = f(add(k3, dt));
        for i in 0..4 {
            self.state[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }

    /// Stop the cart at the rail's end (a perfectly inelastic impact): a cart at or past
    /// ±`rail_limit` is put back on it, and if it was moving outwards it stops there.
    fn stop_at_rail(&mut self) {
        let limit = self.params.rail_limit;
        let [x, v, theta, _] = self.state;
        if x.abs() < limit {
            return;
        }
        self.state[0] = x.clamp(-limit, limit);
        if x * v > 0.0 {
            let p = &self.params;
            let (m, h) = (p.pole_mass, p.com_distance());
            let j = p.pole_inertia() + m * h * h;
            self.state[1] = 0.0;
            self.state[3] -= m * h * theta.cos() * v / j;
        }
        self.touched_limit = true;
    }
}

impl Simulation for CartPoleRk4 {
    fn task(&self) -> &PlantTask {
        &self.task
    }

    fn reconfigure(
        &mut self,
        patch: &serde_json::Map<String, serde_json::Value>,
    ) -> Result<(), PlantError> {
        *self = CartPoleRk4::new(super::patched_task(&self.task, patch)?)?;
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
        obs.copy_from_slice(&super::CartPole::observation_of(self.state()));
    }

    fn step(&mut self, action: &[f64]) -> Result<(), PlantError> {
        let mut u = [0.0];
        clamp_action(&self.task, action, &mut u)?;
        let force = u[0] * self.params.force_scale;
        let dt = self.task.control_dt / self.params.substeps as f64;
        self.touched_limit = false;
        for _ in 0..self.params.substeps {
            self.rk4(force, dt);
            self.stop_at_rail();
        }
        if self.state.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(PlantError::Diverged)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The impact keeps the pole's generalised momentum ∂L/∂θ̇ = −m_p h cos θ · v + J θ̇ (the
    /// stop's impulse acts on the cart's coordinate only), computed here from the Lagrangian.
    #[test]
    fn the_stop_keeps_the_poles_momentum_about_the_pivot() {
        let text = include_str!("../../../models/cartpole.json")
            .replace("\"rapier2d-f64\"", "\"cartpole-rk4\"");
        let task = PlantTask::from_json(&text, "cartpole.json").unwrap();
        let mut p = CartPoleRk4::new(task).unwrap();
        let limit = p.params.rail_limit;
        let (v, theta, omega) = (1.3, 0.4, -0.7);
        p.set_state([limit + 1e-9, v, theta, omega]);
        let (m, h) = (p.params.pole_mass, p.params.com_distance());
        let j = p.params.pole_inertia() + m * h * h;
        let momentum = |s: [f64; 4]| -m * h * s[2].cos() * s[1] + j * s[3];
        let before = momentum(p.state);
        p.stop_at_rail();
        assert_eq!(p.state[0], limit);
        assert_eq!(p.state[1], 0.0);
        assert!(p.touched_limit);
        assert!((momentum(p.state) - before).abs() < 1e-12);
    }
}
