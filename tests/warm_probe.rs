//! A probe of the value of deliberation that keeps the warm start (`emotion.deliberation_warm`):
//! its J(habit) is the cost a cold probe's solve starts from (a second computation of the same
//! rollout), its solve is the one an H_max decision without a probe makes from the same plan,
//! and on a held step it ends the hold and solves.

use limbic::agent::{Agent, Decision, Method};
use limbic::task::TaskConfig;

const EVERY: usize = 5;

fn task(warm: bool, replan_every: Option<usize>) -> TaskConfig {
    let mut t = TaskConfig::from_json(
        include_str!("../models/cartpole.json"),
        "models/cartpole.json",
    )
    .unwrap();
    t.controller.emotion.deliberation_every = EVERY;
    t.controller.emotion.deliberation_gain = 10.0;
    t.controller.emotion.deliberation_warm = warm;
    t.controller.emotion.replan_every = replan_every;
    t
}

fn state(k: usize) -> [f64; 5] {
    let a = 0.1 * k as f64;
    [0.05 + 0.01 * a, 0.02, a.sin(), a.cos() - 0.5, 0.1]
}

/// The episode's first decision (a probe, with no plan yet to keep), then H_max decisions that
/// leave a warm start, the emotion's clock moving with them; the agent stands at the next probe.
fn up_to_the_second_probe(t: &TaskConfig) -> Agent {
    let mut agent = Agent::new(t, Method::Emotion, 3).unwrap();
    let d = agent.decide(&state(0)).unwrap();
    assert_eq!(
        d.horizon, t.controller.emotion.h_max,
        "the first decision is a probe"
    );
    for k in 1..EVERY {
        agent.emotion.as_mut().unwrap().step(t.control_dt);
        agent
            .decide_with_horizon(&state(k), t.controller.emotion.h_max)
            .unwrap();
    }
    agent
}

fn magnitude(agent: &Agent) -> f64 {
    agent
        .emotion
        .as_ref()
        .unwrap()
        .habit_cost_magnitude
        .unwrap()
}

#[test]
fn a_warm_probe_prices_the_habit_as_a_cold_probe_starts_and_solves_on_from_the_plan() {
    let h_max = task(false, None).controller.emotion.h_max;
    let mut cold = up_to_the_second_probe(&task(false, None));
    let mut warm = up_to_the_second_probe(&task(true, None));
    let mut twin = up_to_the_second_probe(&task(true, None));
    let x = state(EVERY);
    let c: Decision = cold.decide(&x).unwrap();
    let w: Decision = warm.decide(&x).unwrap();
    let plain = twin.decide_with_horizon(&x, h_max).unwrap();
    assert_eq!((c.horizon, w.horizon), (h_max, h_max), "both are probes");
    // The warm probe's solve is the plain H_max decision from the same plan, bit for bit...
    assert_eq!(
        w.action.iter().map(|a| a.to_bits()).collect::<Vec<_>>(),
        plain.action.iter().map(|a| a.to_bits()).collect::<Vec<_>>()
    );
    assert_eq!(w.cost.to_bits(), plain.cost.to_bits());
    // ...and not the cold probe's, which started from the habit's rollout.
    assert_ne!(w.start_cost.to_bits(), c.start_cost.to_bits());
    // Both probes saw the same J(habit): the cold one as its solve's start, the warm one from
    // pricing the habit's rollout on its own (batched there, so equal to rounding). The
    // magnitudes were equal after the first probe, so they are equal now iff J(habit) is.
    let (mc, mw) = (magnitude(&cold), magnitude(&warm));
    assert!(
        (mc - mw).abs() <= 1e-9 * mc.abs().max(1.0),
        "|J(habit)|‾: cold {mc}, warm {mw}"
    );
    let v = warm.emotion.as_ref().unwrap().deliberation;
    assert!((0.0..1.0).contains(&v), "value of deliberation {v}");
}

#[test]
fn a_warm_probe_on_a_held_step_ends_the_hold_and_solves() {
    let t = task(true, Some(3));
    let mut agent = Agent::new(&t, Method::Emotion, 3).unwrap();
    let h_max = t.controller.emotion.h_max;
    let mut held = Vec::new();
    for k in 0..=EVERY {
        let d = if k % EVERY == 0 {
            agent.decide(&state(k)).unwrap()
        } else {
            agent.emotion.as_mut().unwrap().step(t.control_dt);
            agent.decide_with_horizon(&state(k), h_max).unwrap()
        };
        held.push(d.held);
        if k == EVERY {
            assert_eq!(d.horizon, h_max);
            assert!(!d.held && d.iterations > 0, "the probe solved");
        }
    }
    // Solves at 0 and 3, each held for the next two decisions: step 5 would have been held.
    assert_eq!(held, [false, true, true, false, true, false]);
}
