//! Open-loop prediction: a known start state and a sequence of actions are pushed through the
//! ensemble by eq (2) step after step, p(x_{t+1}) = N(μ̄, diag σ̄²) becoming the distribution
//! the next step's particles are drawn from (particle propagation as in PETS, moment-matched
//! as the paper does after each step).

use super::Ensemble;
use crate::rng::Rng;

impl Ensemble {
    /// Predict `actions.len() / action_dim` steps from `x0`. `means` and `vars` receive one
    /// state-sized vector per step (the predicted distribution of x_1, x_2, ...).
    pub fn rollout(
        &mut self,
        x0: &[f64],
        actions: &[f64],
        rng: &mut Rng,
        means: &mut [f64],
        vars: &mut [f64],
    ) {
        let (d, a) = (self.state_dim(), self.action_dim());
        let steps = actions.len() / a;
        assert_eq!(means.len(), steps * d, "rollout mean buffer");
        assert_eq!(vars.len(), steps * d, "rollout variance buffer");
        let mut mu = x0.to_vec();
        let mut var = vec![0.0; d];
        for t in 0..steps {
            let (m_out, v_out) = (
                &mut means[t * d..(t + 1) * d],
                &mut vars[t * d..(t + 1) * d],
            );
            self.propagate(&mu, &var, &actions[t * a..(t + 1) * a], rng, m_out, v_out);
            mu.copy_from_slice(m_out);
            var.copy_from_slice(v_out);
        }
    }
}
