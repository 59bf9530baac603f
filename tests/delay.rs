//! `Agent::act_after`: the decision for the state after the pending action is the decision at
//! the model's prediction x̂ = μ̄(x, pending); before the model has learned anything it is the
//! ordinary decision at x.

mod common;

use limbic::agent::{Agent, Method};
use limbic::control::Dynamics;

fn learned(seed: u64) -> Agent {
    let mut task = common::small_task();
    // A dearer control keeps the decisions inside the box, where they can differ.
    task.reward.r_diag = vec![2.0];
    let mut agent = Agent::new(&task, Method::Mb { horizon: 2 }, seed).unwrap();
    for ep in 0..2u32 {
        agent.start_episode();
        let mut x = vec![0.0, 0.0, 0.0, -1.0, 0.0];
        for _ in 0..task.episode_steps {
            let u = agent.act(&x, true).unwrap().action;
            let next = common::world(&x, u[0]);
            agent.record(&x, &u, &next, ep).unwrap();
            x = next;
        }
        agent.end_episode().unwrap();
    }
    agent.start_episode();
    agent
}

#[test]
fn the_decision_is_made_for_the_predicted_state() {
    let (mut a, mut b) = (learned(4), learned(4));
    let x = [0.1, -0.2, 0.5, -0.95, 0.3];
    let pending = [0.7];
    let after = a.act_after(&x, &pending, false).unwrap();
    let mut ahead = vec![0.0; 5];
    b.ensemble.planning_model().step(&x, &pending, &mut ahead);
    let direct = b.decide(&ahead).unwrap();
    assert_eq!(after.action, direct.action);
    let at_x = learned(4).decide(&x).unwrap();
    assert_ne!(after.action, at_x.action, "the pending action matters");
}

#[test]
fn before_any_learning_it_is_the_ordinary_decision() {
    let task = common::small_task();
    let mut a = Agent::new(&task, Method::Mb { horizon: 2 }, 5).unwrap();
    let mut b = Agent::new(&task, Method::Mb { horizon: 2 }, 5).unwrap();
    let x = [0.0, 0.0, 0.0, -1.0, 0.0];
    assert_eq!(
        a.act_after(&x, &[0.3], true).unwrap().action,
        b.act(&x, true).unwrap().action
    );
    assert!(a.act_after(&x, &[f64::NAN], true).is_err());
    assert!(a.act_after(&x, &[0.1, 0.2], true).is_err());
}
