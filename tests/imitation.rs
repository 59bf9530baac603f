//! The critic-filtered imitation of the executed action (`actor_critic.imitation`,
//! `limbic::actor_critic::imitation`): its gradient against finite differences of its value, the
//! filter, and that it teaches the actor the executed actions faster than eq (9) alone.

mod common;

use limbic::actor_critic::{imitation, ActorCritic};
use limbic::dynamics::ReplayBuffer;
use limbic::task::TaskConfig;
use limbic::Rng;

#[test]
fn the_gradient_is_the_derivative_of_the_term() {
    let (b, m) = (4, 2);
    let y = [0.3, -1.2, 0.8, 0.1, -0.4, 2.0, 1.5, -0.7];
    let taken = [0.5, -0.9, -0.2, 0.4, 0.9, 0.9, -1.0, 0.0];
    let q_actor = [-3.0, -1.0, -2.5, 4.0];
    let q_taken = [-2.0, -1.5, -2.0, 4.5];
    let weight = 0.7;
    let mut d = vec![0.0; b * m];
    let share = imitation::add_gradient(weight, &y, &taken, &q_actor, &q_taken, &mut d);
    assert_eq!(
        share, 0.75,
        "rows 0, 2 and 3 rate the executed action higher"
    );
    let h = 1e-6;
    for i in 0..b * m {
        let (mut up, mut down) = (y, y);
        up[i] += h;
        down[i] -= h;
        let fd = (imitation::value(weight, &up, &taken, &q_actor, &q_taken)
            - imitation::value(weight, &down, &taken, &q_actor, &q_taken))
            / (2.0 * h);
        assert!(
            (fd - d[i]).abs() < 1e-8,
            "output {i}: finite difference {fd}, gradient {}",
            d[i]
        );
    }
    assert_eq!(d[2], 0.0, "row 1 is filtered out");
    assert_eq!(d[3], 0.0, "row 1 is filtered out");
}

#[test]
fn the_filter_keeps_only_actions_the_critic_rates_higher() {
    let y = [0.2, -0.3, 1.5];
    let taken = [0.8, 0.8, 0.8];
    let q_actor = [1.0, 1.0, 1.0];
    let mut d = [0.0; 3];
    let share = imitation::add_gradient(1.0, &y, &taken, &q_actor, &[1.0, 0.5, 1.0], &mut d);
    assert_eq!(share, 0.0, "ties and worse actions teach nothing");
    assert_eq!(d, [0.0; 3]);
    let share = imitation::add_gradient(0.0, &y, &taken, &q_actor, &[2.0; 3], &mut d);
    assert_eq!(share, 0.0, "a weight of 0 is off");
    assert_eq!(d, [0.0; 3]);
    imitation::add_gradient(1.0, &y, &taken, &q_actor, &[2.0; 3], &mut d);
    assert!(
        d[0] < 0.0 && d[1] < 0.0,
        "below the executed action: pushed up"
    );
    assert!(d[2] > 0.0, "above it: pushed down");
}

/// One-step transitions whose executed actions sit near 0.6, the best action of the reward
/// −(u − 0.6)²: a planner that already acts well, an actor that starts elsewhere.
fn good_plans() -> ReplayBuffer {
    let mut rng = Rng::seed_from_u64(5);
    let mut data = ReplayBuffer::new(5, 1, 10_000);
    for ep in 0..20 {
        let th: f64 = 3.0 + rng.normal() * 0.3;
        let mut x = vec![0.0, 0.0, 0.0, th.cos(), th.sin()];
        for _ in 0..50 {
            let u = (0.6 + 0.05 * rng.normal()).clamp(-1.0, 1.0);
            let next = common::world(&x, u);
            data.push(&x, &[u], -(u - 0.6) * (u - 0.6), &next, ep)
                .unwrap();
            x = next;
        }
    }
    data
}

fn distance_to_plans(weight: f64) -> f64 {
    let task = TaskConfig::from_json(
        include_str!("../models/cartpole.json"),
        "models/cartpole.json",
    )
    .unwrap();
    let mut cfg = task.controller.actor_critic.clone();
    cfg.hidden = vec![32, 32];
    cfg.updates_per_episode = 600;
    cfg.batch_size = 64;
    cfg.imitation = weight;
    let data = good_plans();
    let mut rng = Rng::seed_from_u64(9);
    let mut ac = ActorCritic::new(cfg, 5, &[-1.0], &[1.0], &mut rng);
    ac.train(&data, &mut rng);
    let mut u = [0.0];
    let mut sum = 0.0;
    for t in data.iter() {
        ac.policy(t.state, &mut u);
        sum += (u[0] - 0.6).abs();
    }
    sum / data.len() as f64
}

#[test]
fn imitation_teaches_the_actor_the_executed_actions_faster() {
    let alone = distance_to_plans(0.0);
    let imitating = distance_to_plans(1.0);
    assert!(
        imitating < 0.5 * alone,
        "mean |μ(x) − 0.6|: {imitating:.3} with imitation against {alone:.3} without"
    );
}
