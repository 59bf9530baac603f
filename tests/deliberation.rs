//! The value of deliberation (`emotion.deliberation_every`): its closed form, that a probe
//! plans at H_max from the habit's own rollout at the episode's first step and every N-th after,
//! that the planner's start is then the habit (a probe's plan never costs more), and that it
//! is part of the saved state. With the probe off nothing changes (the seeded tests of the
//! default configuration hold that).

use limbic::agent::{Agent, Method};
use limbic::emotion::deliberation::{action_value, cost_value as deliberation_value};
use limbic::emotion::{DeliberationMeasure, Probe};
use limbic::persist::Snapshot;
use limbic::task::TaskConfig;

fn task(every: usize) -> TaskConfig {
    let mut t = TaskConfig::from_json(
        include_str!("../models/cartpole.json"),
        "models/cartpole.json",
    )
    .unwrap();
    // The probe alone, on the settings' plain defaults (the task file's own emotion also sets
    // a floor, a scale, warm probes and held plans, which the tests below set where they test
    // them).
    let e = &mut t.controller.emotion;
    e.deliberation_every = every;
    e.deliberation_gain = 15.0;
    e.deliberation_scale = 0.05;
    e.deliberation_floor = 0.0;
    e.deliberation_warm = false;
    e.replan_every = None;
    t
}

#[test]
fn the_value_of_deliberation_is_the_squashed_relative_gain() {
    // ΔJ = 3, scale · |J|‾ = 0.05 · 40 = 2: tanh(1.5).
    let v = deliberation_value(-10.0, -13.0, 0.05, 40.0);
    assert!((v - 1.5f64.tanh()).abs() < 1e-15);
    // No gain (or a plan that came out worse, as a budget-stopped one may) is worth nothing.
    assert_eq!(deliberation_value(-10.0, -10.0, 0.05, 40.0), 0.0);
    assert_eq!(deliberation_value(-10.0, -9.0, 0.05, 40.0), 0.0);
    assert!(deliberation_value(-10.0, -1e9, 0.05, 40.0) < 1.0 + 1e-15);
}

#[test]
fn the_action_measure_is_the_squashed_share_of_the_box() {
    assert!((action_value(0.1, 0.05) - 2f64.tanh()).abs() < 1e-15);
    assert_eq!(action_value(0.0, 0.05), 0.0);
    assert!(action_value(1.0, 0.05) < 1.0 + 1e-15);
}

#[test]
fn a_probe_measures_how_far_planning_moved_the_habits_action() {
    let t = task(5);
    let (lo, hi) = (t.action[0].min, t.action[0].max);
    let mut agent = Agent::new(&t, Method::Emotion, 3).unwrap();
    let x = [0.05, 0.0, 0.1, -0.99, 0.1];
    let mut habit = [0.0];
    agent.actor_critic.policy(&x, &mut habit);
    let d = agent.decide(&x).unwrap(); // the episode's first decision is a probe
    assert_eq!(d.horizon, t.controller.emotion.h_max);
    let expected = ((d.action[0] - habit[0]).abs() / (hi - lo)).min(1.0);
    assert!(
        (d.action_shift - expected).abs() < 1e-12,
        "{} vs {expected}",
        d.action_shift
    );
    // At H = 0 nothing was planned.
    let d0 = agent.decide_with_horizon(&x, 0).unwrap();
    assert!(d0.action_shift.is_nan());
}

#[test]
fn the_measure_and_the_floor_set_the_horizon() {
    let mut t = task(5);
    t.controller.emotion.deliberation_measure = DeliberationMeasure::Action;
    t.controller.emotion.deliberation_floor = 1.0;
    let h_max = t.controller.emotion.h_max;
    let mut em = Agent::new(&t, Method::Emotion, 3).unwrap().emotion.unwrap();
    assert_eq!(em.deliberation_horizon(), 0, "no probe yet");
    // Planning moved the action by 20% of the box: tanh(0.2 / 0.05) ≈ 0.9993, so H_max.
    em.observe_deliberation(Probe {
        habit_cost: -10.0,
        plan_cost: -10.0,
        action_shift: 0.2,
    });
    assert!((em.deliberation - 4f64.tanh()).abs() < 1e-15);
    assert_eq!(em.deliberation_horizon(), h_max);
    assert_eq!(em.step(t.control_dt).horizon, h_max);
    // Half the floor: round(0.5 · 0.9993 · 6) = 3.
    em.config.deliberation_floor = 0.5;
    assert_eq!(em.deliberation_horizon(), 3);
    // A habit whose action planning keeps asks for nothing.
    em.observe_deliberation(Probe {
        habit_cost: -10.0,
        plan_cost: -20.0,
        action_shift: 0.0,
    });
    assert_eq!(em.deliberation, 0.0);
    assert_eq!(em.deliberation_horizon(), 0);
    // A probe with a non-finite outcome is ignored.
    em.observe_deliberation(Probe {
        habit_cost: f64::NAN,
        plan_cost: -20.0,
        action_shift: 0.5,
    });
    assert_eq!(em.deliberation, 0.0);
}

#[test]
fn smoothing_blends_each_probe_into_the_value_in_force() {
    let mut t = task(10);
    t.controller.emotion.deliberation_measure = DeliberationMeasure::Action;
    t.controller.emotion.deliberation_smoothing = 0.25;
    let mut em = Agent::new(&t, Method::Emotion, 3).unwrap().emotion.unwrap();
    let shift = |action_shift| Probe {
        habit_cost: -10.0,
        plan_cost: -10.0,
        action_shift,
    };
    em.observe_deliberation(shift(0.05)); // v_probe = tanh(1)
    let first = 0.25 * 1f64.tanh();
    assert!((em.deliberation - first).abs() < 1e-15);
    em.observe_deliberation(shift(0.0)); // a probe that found nothing only pulls it down
    assert!((em.deliberation - 0.75 * first).abs() < 1e-15);
}

#[test]
fn the_cost_measures_memory_is_its_own_window() {
    let mut t = task(10);
    t.controller.emotion.deliberation_window = Some(20); // rate 10 / 20 = 0.5
    let mut em = Agent::new(&t, Method::Emotion, 3).unwrap().emotion.unwrap();
    let probe = |habit_cost| Probe {
        habit_cost,
        plan_cost: habit_cost,
        action_shift: 0.0,
    };
    em.observe_deliberation(probe(-40.0));
    em.observe_deliberation(probe(-20.0));
    assert_eq!(em.habit_cost_magnitude, Some(30.0));
}

#[test]
fn a_probe_plans_at_h_max_every_n_steps_and_never_costs_more_than_the_habit() {
    let t = task(5);
    let h_max = t.controller.emotion.h_max;
    let mut agent = Agent::new(&t, Method::Emotion, 3).unwrap();
    let mut x = [0.05, 0.0, 0.1, -0.99, 0.1];
    for step in 0..16 {
        let d = agent.decide(&x).unwrap();
        if step % 5 == 0 {
            assert_eq!(d.horizon, h_max, "step {step} is a probe");
            assert!(d.cost <= d.start_cost, "{} > {}", d.cost, d.start_cost);
            let em = agent.emotion.as_ref().unwrap();
            assert!((0.0..1.0).contains(&em.deliberation));
            assert!(em.habit_cost_magnitude.is_some());
        }
        x[0] += 0.01;
        x[2] = (x[2] + 0.2) % 3.0;
    }
    // Saved and restored with the rest of the emotion.
    let em = agent.emotion.clone().unwrap();
    let mut w = limbic::persist::Writer::new();
    em.save(&mut w);
    let bytes = w.seal(b"LMBCTEST", 1);
    let mut fresh = Agent::new(&t, Method::Emotion, 4).unwrap().emotion.unwrap();
    let mut r = limbic::persist::Reader::open(&bytes, b"LMBCTEST", "test", 1).unwrap();
    fresh.restore(&mut r).unwrap();
    assert_eq!(fresh.deliberation.to_bits(), em.deliberation.to_bits());
    assert_eq!(fresh.habit_cost_magnitude, em.habit_cost_magnitude);
}

#[test]
fn the_paper_wiring_takes_no_probe() {
    let mut t = task(5);
    t.controller.emotion.variant = limbic::emotion::errors::Variant::Paper;
    t.controller.emotion.deliberation_floor = 1.0;
    let mut agent = Agent::new(&t, Method::Emotion, 3).unwrap();
    agent.decide(&[0.05, 0.0, 0.1, -0.99, 0.1]).unwrap();
    assert!(agent
        .emotion
        .as_ref()
        .unwrap()
        .habit_cost_magnitude
        .is_none());
    assert_eq!(agent.emotion.as_ref().unwrap().deliberation_horizon(), 0);
}
