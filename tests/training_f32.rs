//! The f32 training of `limbic::nn::train32`: the same bits on the vector and the portable code
//! paths (the kernel, the activations and Adam; so on any x86-64 or other CPU), and as good a
//! fit as the f64 reference. In its own test binary because the portable switch is
//! process-wide.

mod common;

use limbic::actor_critic::ActorCritic;
use limbic::dynamics::{Ensemble, ReplayBuffer};
use limbic::nn::kernel::use_portable_code;
use limbic::nn::Precision;
use limbic::task::TaskConfig;
use limbic::Rng;

fn cartpole() -> TaskConfig {
    TaskConfig::from_json(
        include_str!("../models/cartpole.json"),
        "models/cartpole.json",
    )
    .unwrap()
}

/// Transitions of the toy world under random actions, with a reward.
fn data(episodes: u32, steps: usize) -> ReplayBuffer {
    let mut rng = Rng::seed_from_u64(3);
    let mut data = ReplayBuffer::new(5, 1, 100_000);
    for ep in 0..episodes {
        let th: f64 = 3.0 + rng.normal() * 0.3;
        let mut x = vec![0.0, 0.0, 0.0, th.cos(), th.sin()];
        for _ in 0..steps {
            let u = rng.uniform_in(-1.0, 1.0);
            let next = common::world(&x, u);
            data.push(&x, &[u], x[3] - 0.1 * u * u, &next, ep).unwrap();
            x = next;
        }
    }
    data
}

/// Every parameter of a trained ensemble and actor-critic, as bits.
fn train_all(task: &TaskConfig, data: &ReplayBuffer, precision: Precision) -> Vec<u64> {
    let mut cfg = task.dynamics.clone();
    cfg.hidden = vec![48, 40];
    cfg.training.epochs = 3;
    let mut rng = Rng::seed_from_u64(17);
    let mut ens = Ensemble::new(cfg, 5, 1, &mut rng);
    ens.train_in(precision, data, &mut rng, &mut |_| {})
        .unwrap();
    let mut ac_cfg = task.controller.actor_critic.clone();
    ac_cfg.hidden = vec![24, 20];
    ac_cfg.updates_per_episode = 30;
    ac_cfg.batch_size = 33;
    let mut ac = ActorCritic::new(ac_cfg, 5, &[-1.0], &[1.0], &mut rng);
    ac.train_in(precision, data, &mut rng);
    let mut bits = Vec::new();
    for m in 0..ens.n_members() {
        bits.extend(ens.member(m).mlp.params().iter().map(|v| v.to_bits()));
    }
    let (critic, actor) = ac.networks_mut();
    bits.extend(critic.mlp.params().iter().map(|v| v.to_bits()));
    bits.extend(actor.mlp.params().iter().map(|v| v.to_bits()));
    bits
}

#[test]
fn f32_training_gives_the_same_bits_on_every_code_path() {
    let task = cartpole();
    let data = data(3, 50);
    let vector = train_all(&task, &data, Precision::F32);
    use_portable_code(true);
    let portable = train_all(&task, &data, Precision::F32);
    use_portable_code(false);
    assert_eq!(vector.len(), portable.len());
    let differing = vector.iter().zip(&portable).filter(|(a, b)| a != b).count();
    assert_eq!(
        differing,
        0,
        "{differing} of {} parameters differ",
        vector.len()
    );
    // And a repeat is the same run.
    assert_eq!(vector, train_all(&task, &data, Precision::F32));
    // f32 training is its own arithmetic, not the f64 one.
    assert_ne!(vector, train_all(&task, &data, Precision::F64));
}

/// The held-out NLL the last epoch reached, averaged over members.
fn final_holdout_nll(task: &TaskConfig, data: &ReplayBuffer, precision: Precision) -> f64 {
    let mut cfg = task.dynamics.clone();
    cfg.training.epochs = 15;
    let mut rng = Rng::seed_from_u64(23);
    let mut ens = Ensemble::new(cfg, 5, 1, &mut rng);
    let summary = ens
        .train_in(precision, data, &mut rng, &mut |_| {})
        .unwrap();
    summary.epochs.last().unwrap().holdout_nll
}

#[test]
fn f32_training_fits_the_model_as_well_as_f64() {
    let task = cartpole();
    let data = data(6, 100);
    let f64_nll = final_holdout_nll(&task, &data, Precision::F64);
    let f32_nll = final_holdout_nll(&task, &data, Precision::F32);
    eprintln!("held-out NLL: f64 {f64_nll}, f32 {f32_nll}");
    // Eq (1) per transition in normalised units (measured: −23.82 for both).
    assert!(f64_nll < -20.0, "f64 held-out NLL {f64_nll}");
    assert!(
        (f32_nll - f64_nll).abs() < 0.02 * f64_nll.abs(),
        "f32 {f32_nll} against f64 {f64_nll}"
    );
}
