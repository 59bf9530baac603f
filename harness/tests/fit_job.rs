//! `limbic fit` end to end on the rapier cart-pole: the report's fields and figures, an
//! accuracy threshold for an ensemble trained on 20 random episodes, and bit-identical results
//! for the same seed.

use limbic::dynamics::{Ensemble, ReplayBuffer};
use limbic::Rng;
use limbic_harness::jobs::fit::{self, collect_random_episodes, FitOptions, FitSettings};
use limbic_harness::plant::{CartPole, Plant};
use limbic_harness::tasks;

fn out_dir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("limbic-fit-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Thresholds from measurements with the default configuration (60 epochs, 16 training and 4
/// held-out episodes). Seeds 0, 1, 2 gave a 1-step MSE away from the rail's ends of 1.5e-3,
/// 2.9e-3 and 4.0e-3, and an overall MSE of 27%, 25% and 27% of the x′ = x baseline (rail
/// impacts dominate it). The limits leave 2.5× and 1.5× headroom over the worst seed; an
/// untrained or mis-normalised model misses them by orders of magnitude (x′ = x scores 0.59).
const MAX_FREE_MSE: f64 = 1e-2;
const MAX_MSE_FRACTION_OF_ZERO_CHANGE: f64 = 0.4;

#[test]
fn an_ensemble_trained_on_20_random_episodes_predicts_held_out_transitions() {
    let mut plant = CartPole::new(tasks::load("cartpole").unwrap()).unwrap();
    let out = out_dir("accuracy");
    let options = FitOptions {
        episodes: 20,
        seed: 0,
        epochs: None,
        quiet: true,
    };
    let r = fit::run(&mut plant, &options, &out).unwrap();
    println!(
        "held-out: NLL {:.3}, MSE {:.4e} (x′ = x {:.4e}), free MSE {:.4e} per dim {:?}",
        r.heldout_nll,
        r.heldout_mse_1step,
        r.zero_change_mse_1step,
        r.heldout_mse_1step_free,
        r.heldout_mse_1step_free_per_dim
    );
    assert_eq!(r.n_train_transitions + r.n_heldout_transitions, 20 * 200);
    assert!(
        r.heldout_mse_1step_free < MAX_FREE_MSE,
        "free-flight MSE {}",
        r.heldout_mse_1step_free
    );
    assert!(
        r.heldout_mse_1step < MAX_MSE_FRACTION_OF_ZERO_CHANGE * r.zero_change_mse_1step,
        "MSE {} against x′ = x {}",
        r.heldout_mse_1step,
        r.zero_change_mse_1step
    );
    // Open-loop error grows with the horizon, and free flight is predicted better.
    assert_eq!(r.rollout_rmse.len(), 25);
    assert!(r.rollout_rmse[24] > r.rollout_rmse[0]);
    assert!(r.rollout_rmse_free[0] < r.rollout_rmse[0]);

    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    for key in [
        "heldout_nll",
        "heldout_mse_1step",
        "rollout_rmse",
        "training",
    ] {
        assert!(report.get(key).is_some(), "report.json lacks {key}");
    }
    for svg in ["trajectories.svg", "training.svg", "rollout_rmse.svg"] {
        let text = std::fs::read_to_string(out.join(svg)).unwrap();
        assert!(
            text.starts_with("<svg") && text.contains("<polyline"),
            "{svg}"
        );
    }
    let replay = ReplayBuffer::load(&out.join("replay.bin")).unwrap();
    assert_eq!(replay.len(), 20 * 200);
}

/// Collect episodes and train a small ensemble; return the weights' bits and the data's bytes.
fn train_once(seed: u64) -> (Vec<u64>, Vec<u8>) {
    let task = tasks::load("cartpole").unwrap();
    let settings = FitSettings::from_task(&task).unwrap();
    let mut plant = CartPole::new(task.clone()).unwrap();
    let mut rng = Rng::seed_from_u64(seed);
    let episodes =
        collect_random_episodes(&mut plant, &settings.random_policy, 3, &mut rng).unwrap();
    let mut buffer = ReplayBuffer::new(5, 1, 1000);
    for (i, e) in episodes.iter().enumerate() {
        e.store(&mut buffer, i as u32).unwrap();
    }
    let mut cfg = task.dynamics.clone();
    cfg.training.epochs = 2;
    let mut ens = Ensemble::new(cfg, 5, 1, &mut rng);
    ens.train(&buffer, &mut rng, &mut |_| {}).unwrap();
    let bits = (0..ens.n_members())
        .flat_map(|n| ens.member_parameters(n).to_vec())
        .map(f64::to_bits)
        .collect();
    (bits, buffer.to_bytes())
}

#[test]
fn same_seed_gives_bit_identical_data_and_trained_weights() {
    let (w1, d1) = train_once(42);
    let (w2, d2) = train_once(42);
    assert_eq!(d1, d2, "collected data differ");
    assert_eq!(w1, w2, "trained weights differ");
    let (w3, _) = train_once(43);
    assert_ne!(w1, w3);
}

#[test]
fn a_plant_episode_is_reproducible_from_its_seed() {
    let mut plant = CartPole::new(tasks::load("cartpole").unwrap()).unwrap();
    let mut obs = [0.0; 5];
    let mut run = |plant: &mut CartPole| {
        plant.reset(9);
        let mut trace = Vec::new();
        for t in 0..50 {
            plant.step(&[((t as f64) * 0.3).sin()]).unwrap();
            plant.observe(&mut obs);
            trace.extend(obs.map(f64::to_bits));
        }
        trace
    };
    assert_eq!(run(&mut plant), run(&mut plant));
}
