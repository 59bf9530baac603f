//! The planner's f32 model against the f64 ensemble it is built from: predictions and
//! Jacobians within the documented tolerance, bit-identical batches, and rebuilds after fits.

mod common;

use limbic::control::Dynamics;
use limbic::dynamics::{Ensemble, ReplayBuffer};
use limbic::persist::{Reader, Snapshot, Writer};
use limbic::task::TaskConfig;
use limbic::Rng;

/// The documented agreement (src/dynamics/planning.rs): relative to each output's scale.
const TOLERANCE: f64 = 1e-4;

fn cartpole() -> TaskConfig {
    TaskConfig::from_json(
        include_str!("../models/cartpole.json"),
        "models/cartpole.json",
    )
    .unwrap()
}

/// An ensemble of the task's sizes trained briefly on the toy world (so that weights and
/// normalisers are not the initial ones).
fn trained(task: &TaskConfig, hidden: Option<Vec<usize>>, seed: u64) -> Ensemble {
    let mut cfg = task.dynamics.clone();
    if let Some(h) = hidden {
        cfg.hidden = h;
    }
    cfg.training.epochs = 3;
    let mut rng = Rng::seed_from_u64(seed);
    let mut ens = Ensemble::new(cfg, 5, 1, &mut rng);
    let mut data = ReplayBuffer::new(5, 1, 10_000);
    for ep in 0..4u32 {
        let th: f64 = 3.0 + rng.normal() * 0.3;
        let mut x = vec![0.0, 0.0, 0.0, th.cos(), th.sin()];
        for _ in 0..60 {
            let u = rng.uniform_in(-1.0, 1.0);
            let next = common::world(&x, u);
            data.push(&x, &[u], 0.0, &next, ep).unwrap();
            x = next;
        }
    }
    ens.train(&data, &mut rng, &mut |_| {}).unwrap();
    ens
}

fn random_point(rng: &mut Rng, d: usize, a: usize) -> (Vec<f64>, Vec<f64>) {
    let x = (0..d).map(|_| rng.normal()).collect();
    let u = (0..a).map(|_| rng.uniform_in(-1.0, 1.0)).collect();
    (x, u)
}

/// max |f32 − f64| / max(1, max |f64|) per output, over `points` random points.
fn worst_errors(ens: &mut Ensemble, points: usize) -> (f64, f64) {
    let (d, a) = (ens.state_dim(), ens.action_dim());
    let mut rng = Rng::seed_from_u64(5);
    let (mut worst_next, mut worst_jac) = (0.0f64, 0.0f64);
    for _ in 0..points {
        let (x, u) = random_point(&mut rng, d, a);
        let (mut n64, mut fx64, mut fu64) = (vec![0.0; d], vec![0.0; d * d], vec![0.0; d * a]);
        ens.mean_jacobian(&x, &u, &mut n64, &mut fx64, &mut fu64);
        let (mut n32, mut fx32, mut fu32) = (vec![0.0; d], vec![0.0; d * d], vec![0.0; d * a]);
        let p = ens.planning_model();
        p.step_with_jacobian(&x, &u, &mut n32, &mut fx32, &mut fu32);
        let mut plain = vec![0.0; d];
        p.step(&x, &u, &mut plain);
        assert_eq!(
            plain, n32,
            "the Jacobian pass predicts the same bits as a step"
        );
        let rel = |a: &[f64], b: &[f64]| {
            let scale = b.iter().fold(1.0f64, |s, v| s.max(v.abs()));
            a.iter()
                .zip(b)
                .fold(0.0f64, |w, (x, y)| w.max((x - y).abs() / scale))
        };
        worst_next = worst_next.max(rel(&n32, &n64));
        worst_jac = worst_jac.max(rel(&fx32, &fx64)).max(rel(&fu32, &fu64));
    }
    (worst_next, worst_jac)
}

#[test]
fn predictions_and_jacobians_agree_with_the_f64_ensemble() {
    let task = cartpole();
    for hidden in [None, Some(vec![24]), Some(vec![]), Some(vec![40, 30, 20])] {
        let mut ens = trained(&task, hidden.clone(), 1);
        let (next, jac) = worst_errors(&mut ens, 50);
        eprintln!("hidden {hidden:?}: worst next {next:.2e}, Jacobian {jac:.2e}");
        assert!(next < TOLERANCE, "{hidden:?}: next-state error {next:e}");
        assert!(jac < TOLERANCE, "{hidden:?}: Jacobian error {jac:e}");
    }
}

#[test]
fn the_jaco_sizes_agree_too() {
    let task =
        TaskConfig::from_json(include_str!("../models/jaco.json"), "models/jaco.json").unwrap();
    let mut rng = Rng::seed_from_u64(3);
    let mut ens = Ensemble::new(
        task.dynamics.clone(),
        task.state_dim(),
        task.action_dim(),
        &mut rng,
    );
    let (next, jac) = worst_errors(&mut ens, 10);
    eprintln!("jaco: worst next {next:.2e}, Jacobian {jac:.2e}");
    assert!(next < TOLERANCE && jac < TOLERANCE, "{next:e} {jac:e}");
}

#[test]
fn a_batch_gives_the_bits_of_its_states_alone() {
    let task = cartpole();
    let mut ens = trained(&task, None, 2);
    let mut rng = Rng::seed_from_u64(9);
    let batch = 11;
    let xs: Vec<f64> = (0..batch * 5).map(|_| rng.normal()).collect();
    let us: Vec<f64> = (0..batch).map(|_| rng.uniform_in(-1.0, 1.0)).collect();
    let p = ens.planning_model();
    let mut together = vec![0.0; batch * 5];
    p.step_batch(&xs, &us, batch, &mut together);
    for s in 0..batch {
        let mut alone = vec![0.0; 5];
        p.step(&xs[s * 5..(s + 1) * 5], &us[s..s + 1], &mut alone);
        assert_eq!(&together[s * 5..(s + 1) * 5], &alone[..], "state {s}");
    }
    // The fused rollout equals stepping and linearising separately.
    let h = 6;
    let mut xs_roll = vec![0.0; (h + 1) * 5];
    xs_roll[..5].copy_from_slice(&xs[..5]);
    let (mut next, mut fx, mut fu) = (vec![0.0; h * 5], vec![0.0; h * 25], vec![0.0; h * 5]);
    p.rollout_linearize(&us[..h], h, &mut xs_roll, &mut next, &mut fx, &mut fu);
    let mut x = xs[..5].to_vec();
    for k in 0..h {
        let mut n = vec![0.0; 5];
        p.step(&x, &us[k..k + 1], &mut n);
        assert_eq!(&xs_roll[(k + 1) * 5..(k + 2) * 5], &n[..]);
        x = n;
    }
    let (mut n2, mut fx2, mut fu2) = (vec![0.0; h * 5], vec![0.0; h * 25], vec![0.0; h * 5]);
    p.linearize(&xs_roll[..h * 5], &us[..h], h, &mut n2, &mut fx2, &mut fu2);
    assert_eq!((fx, fu), (fx2, fu2));
}

#[test]
fn the_copy_follows_the_ensemble_through_fits_and_restores() {
    let task = cartpole();
    let mut ens = trained(&task, Some(vec![16, 16]), 4);
    let (x, u) = ([0.1, -0.2, 0.3, -0.9, 0.4], [0.5]);
    let mut before = vec![0.0; 5];
    ens.planning_model().step(&x, &u, &mut before);
    let mut w = Writer::new();
    ens.save(&mut w);
    let saved = w.seal(b"TESTENS1", 1);
    let other = trained(&task, Some(vec![16, 16]), 5);
    let mut after = vec![0.0; 5];
    let mut ens2 = other.clone();
    ens2.planning_model().step(&x, &u, &mut after);
    assert_ne!(before, after, "different weights predict differently");
    let mut r = Reader::open(&saved, b"TESTENS1", "test", 1).unwrap();
    ens2.restore(&mut r).unwrap();
    ens2.planning_model().step(&x, &u, &mut after);
    assert_eq!(before, after, "a restore rebuilds the copy");
}
