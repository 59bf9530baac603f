//! Imitation of the executed action, filtered by the critic: a term limbic adds to the actor's
//! objective (eq 9), off by default (`actor_critic.imitation = 0`, the paper's actor).
//!
//! Why: the replay buffer holds the actions the controller *executed*, and while it plans these
//! are the planner's, not the actor's. Eq (9) lets the actor learn from them only through the
//! critic's slope at μθ(x), so a habit that cannot balance the pole stays one long after the plans
//! balance it, and an emotion that plans less as the plant calms down falls back on it. The term
//! pulls μθ(x) toward the executed action a, but only where the critic rates that action higher
//! than the actor's own, Q(x, a) > Q(x, μθ(x)) (the "Q-filter" of Nair et al. 2018,
//! *Overcoming exploration in reinforcement learning with demonstrations*): the plans teach the
//! habit what they do better, and an old or poor plan in the buffer teaches nothing.
//!
//! The actor minimises, over a batch of b transitions,
//!   L = −(1/b) Σ_i Q(x_i, μθ(x_i)) + β · |Q|‾ · (1/b) Σ_i 1[Q(x_i, a_i) > Q(x_i, μθ(x_i))] ‖μ̃θ(x_i) − ã_i‖²,
//! with μ̃ = tanh(y) and ã the actions in the box's normalised units [−1, 1], and |Q|‾ the batch's
//! mean |Q(x_i, μθ(x_i))|, held constant: it makes β free of the reward's scale, as TD3+BC's
//! normalisation does (Fujimoto & Gu 2021; their α = 2.5 is β = 0.4 here).

/// Adds ∂/∂y of the imitation term to `d` (the actor's output gradient, batch-major b × m) and
/// returns the share of the batch that passed the filter.
///
/// `y` are the actor's pre-squash outputs, `taken` the executed actions in normalised units
/// (b × m), `q_actor` = Q(x_i, μθ(x_i)) and `q_taken` = Q(x_i, a_i), both from the same critic.
pub fn add_gradient(
    weight: f64,
    y: &[f64],
    taken: &[f64],
    q_actor: &[f64],
    q_taken: &[f64],
    d: &mut [f64],
) -> f64 {
    let b = q_actor.len();
    if b == 0 || weight == 0.0 {
        return 0.0;
    }
    let m = y.len() / b;
    let scale = q_actor.iter().map(|q| q.abs()).sum::<f64>() / b as f64;
    let coefficient = weight * scale * 2.0 / b as f64;
    let mut passed = 0usize;
    for i in 0..b {
        if q_taken[i] <= q_actor[i] {
            continue;
        }
        passed += 1;
        for j in 0..m {
            let t = y[i * m + j].tanh();
            d[i * m + j] += coefficient * (t - taken[i * m + j]) * (1.0 - t * t);
        }
    }
    passed as f64 / b as f64
}

/// The imitation term's value, for checks of [`add_gradient`] (|Q|‾ and the filter held fixed,
/// as the gradient holds them).
pub fn value(weight: f64, y: &[f64], taken: &[f64], q_actor: &[f64], q_taken: &[f64]) -> f64 {
    let b = q_actor.len();
    if b == 0 {
        return 0.0;
    }
    let m = y.len() / b;
    let scale = q_actor.iter().map(|q| q.abs()).sum::<f64>() / b as f64;
    let mut sum = 0.0;
    for i in 0..b {
        if q_taken[i] > q_actor[i] {
            for j in 0..m {
                let e = y[i * m + j].tanh() - taken[i * m + j];
                sum += e * e;
            }
        }
    }
    weight * scale * sum / b as f64
}
