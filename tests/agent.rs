//! The agent's contract: bad input is a typed error that leaves its state unchanged, and the
//! same seed gives the same decisions.

use limbic::agent::{Agent, AgentError, InputPolicy, Method};
use limbic::task::TaskConfig;
use limbic::DataError;

fn task() -> TaskConfig {
    TaskConfig::from_json(
        include_str!("../models/cartpole.json"),
        "models/cartpole.json",
    )
    .unwrap()
}

#[test]
fn non_finite_observations_are_refused_and_change_nothing() {
    let mut agent = Agent::new(&task(), Method::Mb { horizon: 2 }, 1).unwrap();
    let x = [0.0, 0.0, 0.0, -1.0, 0.0];
    let before = agent.decide(&x).unwrap().action;
    agent.start_episode();
    let bad = [0.0, f64::NAN, 0.0, -1.0, 0.0];
    assert!(matches!(
        agent.decide(&bad),
        Err(AgentError::Data(DataError::NonFinite { index: 1, .. }))
    ));
    assert!(matches!(
        agent.act(&[0.0; 4], true),
        Err(AgentError::Data(DataError::Dimension { .. }))
    ));
    assert!(agent.record(&bad, &[0.0], &x, 0).is_err());
    assert_eq!(agent.replay.len(), 0);
    assert_eq!(
        agent.decide(&x).unwrap().action,
        before,
        "a refused call must not change the agent"
    );
}

#[test]
fn observations_outside_their_declared_range_are_refused_under_refuse_and_change_nothing() {
    let mut task = task();
    task.controller.input_policy = InputPolicy::Refuse;
    let mut agent = Agent::new(&task, Method::Mb { horizon: 2 }, 1).unwrap();
    let x = [0.0, 0.0, 0.0, -1.0, 0.0];
    let mut bad = x;
    bad[2] = task.observation[2].max * 1.5;
    assert!(matches!(
        agent.decide(&bad),
        Err(AgentError::Data(DataError::OutOfRange { index: 2, .. }))
    ));
    assert!(agent.record(&x, &[0.0], &bad, 0).is_err());
    assert_eq!(agent.replay.len(), 0);
    // The default, warn: the same value is decided on clamped and its transition not stored.
    let mut warned = Agent::new(&task, Method::Mb { horizon: 2 }, 1).unwrap();
    warned.set_input_policy(InputPolicy::Warn);
    let mut clamped = bad;
    clamped[2] = task.observation[2].max;
    let mut reference = Agent::new(&task, Method::Mb { horizon: 2 }, 1).unwrap();
    assert_eq!(
        warned.decide(&bad).unwrap().action,
        reference.decide(&clamped).unwrap().action
    );
    warned.record(&x, &[0.0], &bad, 0).unwrap();
    assert_eq!(warned.replay.len(), 0);
    assert_eq!(warned.gate.out_of_range_episode, 1);
    // A task file with no range for an observation: ±1e6.
    let text = include_str!("../models/cartpole.json")
        .replace(r#""unit": "m", "min": -1.5, "max": 1.5"#, r#""unit": "m""#);
    let open = TaskConfig::from_json(&text, "cartpole without a range for x").unwrap();
    assert_eq!(
        open.observation[0].min,
        -limbic::task::DEFAULT_OBSERVATION_BOUND
    );
    assert_eq!(
        open.observation[0].max,
        limbic::task::DEFAULT_OBSERVATION_BOUND
    );
}

/// A far glitch after the warm-up, in a stream the model (unfitted here) cannot judge: kept
/// out of the replay buffer and counted; the stream's own values are stored.
#[test]
fn a_far_glitch_is_kept_out_of_the_replay_buffer_and_counted() {
    let mut agent = Agent::new(&task(), Method::Mb { horizon: 2 }, 1).unwrap();
    let mut rng = limbic::rng::Rng::seed_from_u64(2);
    let mut x = vec![0.0, 0.0, 0.0, -1.0, 0.0];
    let steps = limbic::agent::outliers::WARMUP as usize + 50;
    for _ in 0..steps {
        let next: Vec<f64> = vec![
            0.1 * rng.normal(),
            0.1 * rng.normal(),
            rng.normal(),
            -1.0,
            0.0,
        ];
        agent.record(&x, &[0.0], &next, 0).unwrap();
        x = next;
    }
    assert_eq!(agent.replay.len(), steps);
    assert_eq!(agent.gate.kept_out_episode, 0);
    let mut glitch = x.clone();
    glitch[1] = 19.0; // inside v's range [-20, 20], 190 deviations out
    agent.record(&x, &[0.0], &glitch, 0).unwrap();
    agent.record(&glitch, &[0.0], &x, 0).unwrap();
    assert_eq!(agent.replay.len(), steps, "into and out of the glitch");
    assert_eq!(agent.gate.kept_out_episode, 2);
    agent.start_episode();
    assert_eq!(
        (agent.gate.kept_out_episode, agent.gate.kept_out_total),
        (0, 2)
    );
}

#[test]
fn bad_configurations_are_refused() {
    let mut t = task();
    assert!(matches!(
        Agent::new(&t, Method::Mb { horizon: 26 }, 0),
        Err(AgentError::Horizon {
            horizon: 26,
            max: 25
        })
    ));
    t.reward.r_diag[0] = 0.0;
    let e = Agent::new(&t, Method::Mb { horizon: 2 }, 0)
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("reward.r_diag[0]") && e.contains("positive-definite"),
        "{e}"
    );
    let mut t = task();
    t.controller.actor_critic.guide_std = 0.1;
    let e = Agent::new(&t, Method::Mb { horizon: 2 }, 0)
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("guide_std"), "{e}");
    let mut agent = Agent::new(&task(), Method::Mb { horizon: 2 }, 0).unwrap();
    assert!(matches!(
        agent.decide_with_horizon(&[0.0, 0.0, 0.0, -1.0, 0.0], 40),
        Err(AgentError::Horizon { .. })
    ));
}

#[test]
fn same_seed_same_decisions() {
    let run = || {
        let mut agent = Agent::new(&task(), Method::Mb { horizon: 3 }, 5).unwrap();
        let x = [0.1, 0.0, 0.5, -0.9, 0.3];
        (0..3)
            .map(|_| agent.act(&x, true).unwrap().action[0].to_bits())
            .collect::<Vec<_>>()
    };
    assert_eq!(run(), run());
}
