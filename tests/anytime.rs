//! The planning paths against each other: a whole f32 decision against the f64 one, the
//! anytime planner against the actor's own plan, and the iteration budget's determinism.

mod common;

use limbic::agent::{Agent, DecisionBudget, Method, Precision};
use limbic::control::{Dynamics, Terminal, TerminalValue};
use limbic::gac::{CriticTerminal, GuideWorkspace};
use limbic::task::TaskConfig;
use limbic::Rng;

/// An agent that has learned from a few episodes of the toy world, and the states of one more.
fn learned(task: &TaskConfig, seed: u64) -> (Agent, Vec<Vec<f64>>) {
    let mut agent = Agent::new(task, Method::Mb { horizon: 4 }, seed).unwrap();
    let mut rng = Rng::seed_from_u64(seed + 100);
    let mut states = Vec::new();
    for ep in 0..4u32 {
        agent.start_episode();
        let th: f64 = 3.1 + 0.2 * rng.normal();
        let mut x = vec![0.0, 0.0, 0.0, th.cos(), th.sin()];
        for _ in 0..task.episode_steps {
            let u = agent.act(&x, true).unwrap().action;
            let next = common::world(&x, u[0]);
            if ep == 3 {
                states.push(x.clone());
            } else {
                agent.record(&x, &u, &next, ep).unwrap();
            }
            x = next;
        }
        if ep < 3 {
            agent.end_episode().unwrap();
        }
    }
    agent.start_episode();
    (agent, states)
}

#[test]
fn an_f32_decision_agrees_with_the_f64_one() {
    // The small networks of the state tests, and the cart-pole's own sizes (200-wide members,
    // 128-wide actor and critic) on shortened episodes.
    let mut full = TaskConfig::from_json(
        include_str!("../models/cartpole.json"),
        "models/cartpole.json",
    )
    .unwrap();
    full.episode_steps = 30;
    // A dearer control keeps the planned controls inside the box, where they can be compared.
    full.reward.r_diag = vec![2.0];
    for (name, task) in [("small", common::small_task()), ("full", full)] {
        let (mut agent, states) = learned(&task, 1);
        let (mut worst, mut interior, mut close) = (0.0f64, 0, 0);
        for x in &states {
            agent.set_planning_precision(Precision::F64);
            agent.start_episode();
            agent.decide_with_horizon(x, 4).unwrap();
            let p64 = agent.last_plan().to_vec();
            agent.set_planning_precision(Precision::F32);
            agent.start_episode();
            agent.decide_with_horizon(x, 4).unwrap();
            let p32 = agent.last_plan();
            let inside = p64.iter().filter(|u| u.abs() < 1.0 - 1e-9).count();
            interior += inside;
            let mut this = 0.0f64;
            for (a, b) in p64.iter().zip(p32) {
                this = this.max((a - b).abs());
            }
            close += usize::from(this < 1e-5);
            worst = worst.max(this);
        }
        eprintln!("{name}: {interior} planned controls inside the box");
        assert!(
            interior > 0,
            "{name}: every control saturated, nothing compared"
        );
        eprintln!(
            "{name}: f32 vs f64 decisions: {close} of {} plans within 1e-5, worst {worst:.2e}",
            states.len()
        );
        // The documented agreement of a whole decision (README): planned controls within 1e-5,
        // except where a 1e-7 difference flips one of iLQR's discrete choices (a line-search
        // step accepted or not, a bound active or not). Measured with these seeds: one plan of
        // the 60 (worst 1.5e-3).
        assert!(
            close + 2 >= states.len(),
            "{name}: {close} of {}",
            states.len()
        );
        assert!(worst < 5e-3, "{name}: worst {worst}");
    }
}

/// The discounted cost of `plan` from x under the f32 model with the critic's terminal value,
/// computed here from the public pieces (independently of the planner's own evaluation).
fn plan_cost(agent: &mut Agent, task: &TaskConfig, x: &[f64], plan: &[f64]) -> f64 {
    let (n, m) = (task.state_dim(), task.action_dim());
    let h = plan.len() / m;
    let gamma = task.controller.actor_critic.discount;
    let mut s = x.to_vec();
    let mut next = vec![0.0; n];
    let (mut cost, mut scale) = (0.0, 1.0);
    for k in 0..h {
        let u = &plan[k * m..(k + 1) * m];
        cost -= scale * task.reward.reward(&s, u);
        agent.ensemble.planning_model().step(&s, u, &mut next);
        s.copy_from_slice(&next);
        scale *= gamma;
    }
    let (lower, upper) = task.action_bounds();
    let mut ws = GuideWorkspace::new(n, m);
    let mut u_hat = vec![0.0; m];
    let mut critic = CriticTerminal {
        ac: &mut agent.actor_critic,
        ws: &mut ws,
        lower: &lower,
        upper: &upper,
        u_hat: &mut u_hat,
    };
    let (mut g, mut hs) = (vec![0.0; n], vec![0.0; n * n]);
    let _ = Terminal::RunningReward;
    cost - scale * critic.value(&s, &mut g, &mut hs)
}

/// The actor's own plan: μθ rolled through the f32 model.
fn actor_plan(agent: &mut Agent, task: &TaskConfig, x: &[f64], h: usize) -> Vec<f64> {
    let (n, m) = (task.state_dim(), task.action_dim());
    let mut s = x.to_vec();
    let mut next = vec![0.0; n];
    let mut plan = vec![0.0; h * m];
    for k in 0..h {
        agent.actor_critic.policy(&s, &mut plan[k * m..(k + 1) * m]);
        agent
            .ensemble
            .planning_model()
            .step(&s, &plan[k * m..(k + 1) * m], &mut next);
        s.copy_from_slice(&next);
    }
    plan
}

#[test]
fn the_budgeted_planner_is_never_worse_than_the_actor() {
    let task = common::small_task();
    let (mut agent, states) = learned(&task, 2);
    let h = 3;
    let budgets = [
        DecisionBudget {
            seconds: None,
            max_iterations: Some(0),
        },
        DecisionBudget {
            seconds: None,
            max_iterations: Some(1),
        },
        DecisionBudget {
            seconds: Some(1e-4),
            max_iterations: None,
        },
        DecisionBudget {
            seconds: Some(1e-9),
            max_iterations: None,
        },
    ];
    let (mut checked, mut better) = (0, 0);
    for budget in budgets {
        agent.set_decision_budget(budget);
        agent.start_episode();
        // Decide along the episode's states so that warm starts are in play.
        for x in &states {
            let d = agent.decide_with_horizon(x, h).unwrap();
            let actor = actor_plan(&mut agent, &task, x, h);
            let bound = plan_cost(&mut agent, &task, x, &actor);
            if d.horizon == 0 {
                // Nothing fitted the budget: the actor's own action.
                let mut u = vec![0.0; task.action_dim()];
                agent.actor_critic.policy(x, &mut u);
                assert_eq!(d.action, u);
                continue;
            }
            let plan = agent.last_plan().to_vec();
            let cost = plan_cost(&mut agent, &task, x, &plan);
            assert!(
                cost <= bound + 1e-9 * bound.abs().max(1.0),
                "{budget:?}: plan cost {cost} above the actor's {bound}"
            );
            checked += 1;
            better += usize::from(cost < bound - 1e-9 * bound.abs().max(1.0));
        }
    }
    eprintln!("{checked} budgeted plans checked, {better} strictly better than the actor's");
    assert!(
        checked > 3 * states.len() / 2,
        "only {checked} plans checked"
    );
    assert!(
        better > 0,
        "the planner never improved on the actor: a vacuous check"
    );
}

#[test]
fn the_iteration_budget_is_deterministic() {
    let mut task = common::small_task();
    task.controller.max_iterations_per_decision = Some(1);
    let run = |task: &TaskConfig| {
        let (mut agent, states) = learned(task, 3);
        states
            .iter()
            .map(|x| {
                let d = agent.act(x, true).unwrap();
                (d.action, d.iterations)
            })
            .collect::<Vec<_>>()
    };
    let (a, b) = (run(&task), run(&task));
    assert_eq!(a, b, "same seed, same budgeted decisions");
    assert!(a.iter().all(|(_, it)| *it <= 1), "at most one iteration");
    task.controller.max_iterations_per_decision = None;
    assert_ne!(run(&task), a, "the budget changes the decisions");
}
