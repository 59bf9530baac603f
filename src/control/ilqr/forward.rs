//! The forward passes: the cost of a rolled-out trajectory, and the line search's candidate
//! passes, evaluated side by side.

use super::{Ilqr, IlqrTimings, Terminal};
use crate::control::Dynamics;
use crate::reward::QuadraticReward;
use std::time::Instant;

impl Ilqr {
    pub(super) fn stage_cost(reward: &QuadraticReward, x: &[f64], u: &[f64]) -> f64 {
        -reward.reward(x, u)
    }

    /// c_H(x): the discounted state cost, or −γ^H V(x) (no derivatives: `grad` and `hess`
    /// are scratch); the time spent in a value function is added to `timings`.
    pub(super) fn timed_terminal_cost(
        reward: &QuadraticReward,
        scale: f64,
        terminal: &mut Terminal,
        x: &[f64],
        grad: &mut [f64],
        hess: &mut [f64],
        timings: &mut IlqrTimings,
    ) -> f64 {
        match terminal {
            Terminal::RunningReward => scale * reward.state_cost(x),
            Terminal::Value(v) => {
                let t = Instant::now();
                let c = -scale * v.value_only(x, grad, hess);
                let s = t.elapsed().as_secs_f64();
                timings.terminal += s;
                timings.terminal_forward += s;
                c
            }
        }
    }

    /// The cost of the states in `xs` under the controls `us` (the rollout already done).
    pub(super) fn trajectory_cost(
        &mut self,
        reward: &QuadraticReward,
        discount: f64,
        terminal: &mut Terminal,
        us: &[f64],
    ) -> f64 {
        let (n, m) = (self.n, self.m);
        let h = us.len() / m;
        let mut cost = 0.0;
        let mut scale = 1.0;
        for k in 0..h {
            let x = &self.xs[k * n..(k + 1) * n];
            cost += scale * Self::stage_cost(reward, x, &us[k * m..(k + 1) * m]);
            scale *= discount;
        }
        cost + Self::timed_terminal_cost(
            reward,
            scale,
            terminal,
            &self.xs[h * n..(h + 1) * n],
            &mut self.term_grad,
            &mut self.term_hess,
            &mut self.timings,
        )
    }

    /// Line-search candidates side by side: for each step size α in `alphas` the closed-loop
    /// forward pass u = clamp(ū + α k + K (x − x̄)) through the model, all candidates in one
    /// batched model evaluation per step (each equals its own pass bit for bit). Returns the
    /// cost of each in `costs`; [`Ilqr::take_candidate`] keeps one.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn forward_batch(
        &mut self,
        model: &mut dyn Dynamics,
        reward: &QuadraticReward,
        discount: f64,
        terminal: &mut Terminal,
        us: &[f64],
        lower: &[f64],
        upper: &[f64],
        h: usize,
        alphas: &[f64],
        costs: &mut [f64],
    ) {
        let (n, m) = (self.n, self.m);
        let b = alphas.len();
        self.cand_xs.resize((h + 1) * b * n, 0.0);
        self.cand_us.resize(h * b * m, 0.0);
        for c in 0..b {
            self.cand_xs[c * n..(c + 1) * n].copy_from_slice(&self.xs[..n]);
        }
        costs[..b].fill(0.0);
        let mut scale = 1.0;
        for k in 0..h {
            // Controls depend on the new states, so build them while stepping.
            for (c, &alpha) in alphas.iter().enumerate() {
                let x_new = &self.cand_xs[(k * b + c) * n..(k * b + c + 1) * n];
                let u_new = &mut self.cand_us[(k * b + c) * m..(k * b + c + 1) * m];
                for j in 0..m {
                    let mut v = us[k * m + j] + alpha * self.k[k * m + j];
                    for i in 0..n {
                        v += self.gain[k * m * n + i * m + j] * (x_new[i] - self.xs[k * n + i]);
                    }
                    u_new[j] = v.clamp(lower[j], upper[j]);
                }
                costs[c] += scale * Self::stage_cost(reward, x_new, u_new);
            }
            let (done, rest) = self.cand_xs.split_at_mut((k + 1) * b * n);
            model.step_batch(
                &done[k * b * n..],
                &self.cand_us[k * b * m..(k + 1) * b * m],
                b,
                &mut rest[..b * n],
            );
            scale *= discount;
        }
        for (c, cost) in costs[..b].iter_mut().enumerate() {
            let x_h = &self.cand_xs[(h * b + c) * n..(h * b + c + 1) * n];
            *cost += Self::timed_terminal_cost(
                reward,
                scale,
                terminal,
                x_h,
                &mut self.term_grad,
                &mut self.term_hess,
                &mut self.timings,
            );
        }
        self.cand_count = b;
    }

    /// Candidate `c` of the last [`Ilqr::forward_batch`] into `new_xs`, `new_us`.
    pub(super) fn take_candidate(&mut self, c: usize, h: usize) {
        let (n, m, b) = (self.n, self.m, self.cand_count);
        for k in 0..=h {
            self.new_xs[k * n..(k + 1) * n]
                .copy_from_slice(&self.cand_xs[(k * b + c) * n..(k * b + c + 1) * n]);
        }
        for k in 0..h {
            self.new_us[k * m..(k + 1) * m]
                .copy_from_slice(&self.cand_us[(k * b + c) * m..(k * b + c + 1) * m]);
        }
    }
}
