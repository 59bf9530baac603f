//! The seeded learning tests on the rapier cart-pole, with the controller driven through its
//! FMU (packaged and loaded as `limbic run` does).

use limbic::agent::Method;
use limbic_harness::jobs::run::{run, Backend, RunOptions};
use limbic_harness::plant::CartPole;
use limbic_harness::tasks;
use std::path::PathBuf;

/// The task's controller FMU, packaged and unpacked under `out`.
fn fmu_backend(out: &std::path::Path) -> Backend {
    let task = tasks::load("cartpole").unwrap();
    Backend::Fmu(
        limbic_harness::master::cosim::prepare_controller_fmu(&task, &out.join("fmu")).unwrap(),
    )
}

fn out_dir(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name)
}

/// `mb` with H = 6 learns the swing-up from scratch. Measured with seed 0 and the default
/// configuration: the first solved episode is the 4th (episode 1 is the random warm-up); the
/// test allows twice that.
#[test]
fn mb_with_horizon_6_solves_the_swing_up_by_episode_8() {
    let mut plant = CartPole::new(tasks::load("cartpole").unwrap()).unwrap();
    let out = out_dir("learning-mb6");
    let options = RunOptions {
        method: Method::Mb { horizon: 6 },
        episodes: 20,
        seed: 0,
        quiet: false,
        stop_when_solved: true,
        plant_change: None,
        backend: fmu_backend(&out),
    };
    let report = run(&mut plant, &options, &out).unwrap();
    let first = report.first_solved_episode.map(|e| e + 1);
    println!("first solved episode: {first:?}");
    assert!(first.is_some_and(|e| e <= 8), "not solved by episode 8");
    let last = report.episodes.last().unwrap();
    assert!(last.solved && last.longest_upright >= 50);
    assert!(last.mean_horizon == 6.0);
    assert!(out.join("report.json").exists() && out.join("learning_curve.svg").exists());
}

/// The emotion-modulated controller (the default method and wiring: warm probes of the value of
/// deliberation, scale 0.5) learns the swing-up and really modulates: its mean horizon is below
/// H_max and above 0. Measured with seed 0: first solved episode 7, mean horizon 2.33 over
/// episodes 2–7 (the former default without probes: 7 and 1.7); the test allows twice the
/// episodes.
#[test]
fn the_emotion_modulated_controller_solves_by_episode_14_and_modulates() {
    let task = tasks::load("cartpole").unwrap();
    assert_eq!(
        task.controller.method,
        Method::Emotion,
        "emotion is the default method"
    );
    let h_max = task.controller.emotion.h_max as f64;
    let mut plant = CartPole::new(task).unwrap();
    let out = out_dir("learning-emotion");
    let options = RunOptions {
        method: Method::Emotion,
        episodes: 20,
        seed: 0,
        quiet: false,
        stop_when_solved: true,
        plant_change: None,
        backend: fmu_backend(&out),
    };
    let report = run(&mut plant, &options, &out).unwrap();
    let first = report.first_solved_episode.map(|e| e + 1);
    println!("first solved episode: {first:?}");
    assert!(first.is_some_and(|e| e <= 14), "not solved by episode 14");
    let learned: Vec<_> = report.episodes.iter().skip(1).collect(); // episode 1 is the random warm-up
    let mean_h = learned.iter().map(|e| e.mean_horizon).sum::<f64>() / learned.len() as f64;
    println!("mean horizon {mean_h:.2} of H_max {h_max}");
    assert!(mean_h < h_max && mean_h > 0.0, "mean horizon {mean_h}");
    assert!(learned
        .iter()
        .all(|e| e.mean_emotion.is_some() && !e.horizon_counts.is_empty()));
    assert!(out.join("traces.json").exists());
}
