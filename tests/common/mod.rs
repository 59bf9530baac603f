//! Shared by the core's state tests: the cart-pole task with networks small enough to learn in
//! milliseconds, and a closed-form world on its observation layout to learn from.
#![allow(dead_code)]

use limbic::task::TaskConfig;

/// The cart-pole task with small networks (and 30-step episodes).
pub fn small_task() -> TaskConfig {
    let mut t = TaskConfig::from_json(
        include_str!("../../models/cartpole.json"),
        "models/cartpole.json",
    )
    .unwrap();
    t.dynamics.hidden = vec![24, 24];
    t.controller.actor_critic.hidden = vec![16, 16];
    t.controller.actor_critic.updates_per_episode = 20;
    t.controller.model_steps_per_episode = 20;
    t.controller.emotion.h_max = 3;
    t.controller.mb_horizon = 2;
    t.episode_steps = 30;
    t
}

/// A damped, driven pendulum on the cart-pole's observation layout; enough to learn from.
pub fn world(x: &[f64], u: f64) -> Vec<f64> {
    let (th, w) = (x[4].atan2(x[3]), x[2]);
    let w2 = 0.98 * w + 0.05 * (9.8 * th.sin() + 3.0 * u);
    let th2 = th + 0.05 * w2;
    vec![
        x[0] + 0.05 * x[1],
        0.9 * x[1] + 0.1 * u,
        w2,
        th2.cos(),
        th2.sin(),
    ]
}
