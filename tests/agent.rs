//! The agent's contract: bad input is a typed error that leaves its state unchanged, and the
//! same seed gives the same decisions.

use limbic::agent::{Agent, AgentError, Method};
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
