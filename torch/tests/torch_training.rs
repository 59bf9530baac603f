//! The controller trained by libtorch (`TorchTraining`) against the native training: after the
//! same episode, ensemble, critic and actor agree to rounding (the arithmetic is the same; only
//! libtorch's summation order differs), and the trained weights live on in the native agent.

use limbic::agent::{Agent, Method};
use limbic::nn::Network;
use limbic::task::TaskConfig;
use limbic_harness::plant::{CartPole, Plant};
use limbic_torch::TorchTraining;
use tch::Device;

fn small_task() -> TaskConfig {
    let mut t = limbic_harness::tasks::load("cartpole").unwrap();
    t.dynamics.hidden = vec![32, 32];
    t.controller.actor_critic.hidden = vec![24, 24];
    t.controller.actor_critic.updates_per_episode = 50;
    t.controller.model_steps_per_episode = 50;
    t.episode_steps = 60;
    t
}

/// One episode of the (random warm-up) policy on the cart-pole, recorded.
fn collect(agent: &mut Agent, task: &TaskConfig) {
    let mut plant = CartPole::new(task.clone()).unwrap();
    plant.reset(1);
    let (mut x, mut next) = (vec![0.0; 5], vec![0.0; 5]);
    plant.observe(&mut x);
    agent.start_episode();
    for _ in 0..task.episode_steps {
        let u = agent.act(&x, true).unwrap().action;
        plant.step(&u).unwrap();
        plant.observe(&mut next);
        agent.record(&x, &u, &next, 0).unwrap();
        x.copy_from_slice(&next);
    }
}

fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

#[test]
fn libtorch_training_matches_native_training() {
    let task = small_task();
    let mut native = Agent::new(&task, Method::Mb { horizon: 2 }, 0).unwrap();
    let mut torch = Agent::new(&task, Method::Mb { horizon: 2 }, 0).unwrap();
    collect(&mut native, &task);
    collect(&mut torch, &task);
    let before = torch.export_weights();
    native.end_episode().unwrap();
    let learned = torch
        .end_episode_with(&mut TorchTraining {
            device: Device::Cpu,
        })
        .unwrap();
    assert!(!learned.model_epochs.is_empty() && learned.actor_critic.updates == 50);
    let mut worst: f64 = 0.0;
    for n in 0..task.dynamics.members {
        let d = rel_diff(
            torch.ensemble.member(n).parameters(),
            native.ensemble.member(n).parameters(),
        );
        println!("ensemble.{n}: relative difference after training {d:.2e}");
        worst = worst.max(d);
    }
    let (tw, nw) = (torch.export_weights(), native.export_weights());
    for name in ["critic", "actor"] {
        let p = |w: &limbic::nn::interchange::WeightFile| {
            let net = &w.networks[name];
            net.layers
                .iter()
                .flat_map(|l| l.weight.iter().flatten().chain(&l.bias))
                .copied()
                .collect::<Vec<f64>>()
        };
        let d = rel_diff(&p(&tw), &p(&nw));
        println!("{name}: relative difference after training {d:.2e}");
        worst = worst.max(d);
    }
    assert!(tw != before, "training changed the weights");
    assert!(
        worst < 1e-9,
        "libtorch and native training differ by {worst:e}"
    );
    // The Adam state came back too: one more native episode continues from it.
    assert_eq!(
        torch.ensemble.member(0).adam.step,
        native.ensemble.member(0).adam.step
    );
}
