//! iLQR with the *true* cart-pole dynamics (the closed-form equations, RK4) plugged in instead
//! of the learned ensemble: with H = 25 and the running reward as terminal cost it swings the
//! rapier pole up and holds it. This separates the planner from the learning.

use limbic::control::{Dynamics, Ilqr, Terminal};
use limbic_harness::plant::{cartpole_analytic, CartPole, CartPoleParams, Plant};
use limbic_harness::tasks;

/// The analytic model in observation space x = [x, v, θ̇, cos θ, sin θ], one control period
/// per step; Jacobians by central differences.
struct TrueCartPole {
    params: CartPoleParams,
    dt: f64,
}

impl TrueCartPole {
    fn step_obs(&self, x: &[f64], u: f64) -> [f64; 5] {
        let theta = x[4].atan2(x[3]);
        let s = [x[0], x[1], theta, x[2]];
        let s = cartpole_analytic::integrate(
            &self.params,
            s,
            u.clamp(-1.0, 1.0) * self.params.force_scale,
            self.dt,
            2.5e-3,
        );
        [s[0], s[1], s[3], s[2].cos(), s[2].sin()]
    }
}

impl Dynamics for TrueCartPole {
    fn state_dim(&self) -> usize {
        5
    }
    fn action_dim(&self) -> usize {
        1
    }
    fn step(&mut self, x: &[f64], u: &[f64], next: &mut [f64]) {
        next.copy_from_slice(&self.step_obs(x, u[0]));
    }
    fn linearize(
        &mut self,
        xs: &[f64],
        us: &[f64],
        steps: usize,
        next: &mut [f64],
        fx: &mut [f64],
        fu: &mut [f64],
    ) {
        let h = 1e-6;
        for s in 0..steps {
            let x = &xs[s * 5..(s + 1) * 5];
            let u = us[s];
            next[s * 5..(s + 1) * 5].copy_from_slice(&self.step_obs(x, u));
            for j in 0..5 {
                let (mut xp, mut xm) = ([0.0; 5], [0.0; 5]);
                xp.copy_from_slice(x);
                xm.copy_from_slice(x);
                xp[j] += h;
                xm[j] -= h;
                let (p, m) = (self.step_obs(&xp, u), self.step_obs(&xm, u));
                for i in 0..5 {
                    fx[s * 25 + j * 5 + i] = (p[i] - m[i]) / (2.0 * h);
                }
            }
            let (p, m) = (self.step_obs(x, u + h), self.step_obs(x, u - h));
            for i in 0..5 {
                fu[s * 5 + i] = (p[i] - m[i]) / (2.0 * h);
            }
        }
    }
}

#[test]
fn ilqr_h25_on_the_true_dynamics_swings_the_pole_up() {
    let task = tasks::load("cartpole").unwrap();
    let mut plant = CartPole::new(task.clone()).unwrap();
    let mut model = TrueCartPole {
        params: plant.params().clone(),
        dt: task.control_dt,
    };
    let mut config = task.controller.ilqr.clone();
    config.max_iterations = 10;
    let mut ilqr = Ilqr::new(config, 5, 1);
    let h = 25;
    let mut us = vec![0.0; h];
    plant.reset(0);
    let mut obs = [0.0; 5];
    plant.observe(&mut obs);
    let (mut run, mut longest, mut total) = (0, 0, 0.0);
    for _ in 0..task.episode_steps {
        ilqr.solve(
            &mut model,
            &task.reward,
            1.0,
            &mut Terminal::RunningReward,
            &obs,
            &[-1.0],
            &[1.0],
            &mut us,
        )
        .unwrap();
        let u = us[0];
        us.copy_within(1.., 0);
        plant.step(&[u]).unwrap();
        total += plant.reward(&obs, &[u]);
        plant.observe(&mut obs);
        run = if obs[3] > 0.95 && !plant.touched_limit() {
            run + 1
        } else {
            0
        };
        longest = longest.max(run);
    }
    println!("return {total:.1}, longest upright stretch {longest} steps");
    assert!(
        longest >= 50,
        "the pole was upright for only {longest} consecutive steps"
    );
}
