//! `limbic run` through the controller FMU gives exactly the numbers of the in-process run:
//! the FMU adds the FMI calls and nothing else.

mod common;

use common::small_task;
use limbic::agent::LearningMode;
use limbic::agent::Method;
use limbic::nn::Precision;
use limbic::task::TaskConfig;
use limbic_harness::jobs::run::{run, run_continuing, Backend, RunOptions};
use limbic_harness::plant::CartPole;
use std::path::PathBuf;

#[test]
fn the_fmu_run_equals_the_in_process_run() {
    let task = small_task();
    let base = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("fmu_run");
    let fmu =
        limbic_harness::master::cosim::prepare_controller_fmu(&task, &base.join("fmu")).unwrap();
    for method in [
        Method::Emotion,
        Method::Mb { horizon: 2 },
        Method::Ilqr { horizon: 3 },
    ] {
        let go = |backend: Backend, dir: &str| {
            let mut plant = CartPole::new(task.clone()).unwrap();
            let options = RunOptions {
                method,
                episodes: 3,
                seed: 4,
                quiet: true,
                stop_when_solved: false,
                plant_change: None,
                backend,
            };
            run(&mut plant, &options, &base.join(dir)).unwrap()
        };
        let a = go(Backend::InProcess, "in_process");
        let b = go(Backend::Fmu(fmu.clone()), "through_fmu");
        for (x, y) in a.episodes.iter().zip(&b.episodes) {
            assert_eq!(
                x.total_reward.to_bits(),
                y.total_reward.to_bits(),
                "{method:?}"
            );
            assert_eq!(x.mean_horizon, y.mean_horizon, "{method:?}");
            assert_eq!(x.horizon_counts, y.horizon_counts, "{method:?}");
            assert_eq!(
                x.critic_loss.to_bits(),
                y.critic_loss.to_bits(),
                "{method:?}"
            );
            assert_eq!(
                x.mean_emotion.map(f64::to_bits),
                y.mean_emotion.map(f64::to_bits)
            );
            assert_eq!(
                x.ers.map(f64::to_bits),
                y.ers.map(f64::to_bits),
                "{method:?}"
            );
        }
        assert_eq!(a.episodes.len(), 3);
    }
}

/// Learning in a worker thread (f32 training, takeover 5 steps after each episode end) and a
/// continuing run (no episode ends, learning every 30 transitions): through the FMU as in
/// process, to the last bit, and a repeat of the background run is the same run.
#[test]
fn background_and_continuing_runs_through_the_fmu_equal_the_in_process_ones() {
    let mut task = small_task();
    task.controller.learning = LearningMode::Background;
    task.controller.takeover_steps = Some(5);
    task.controller.training_precision = Precision::F32;
    task.controller.learn_every_steps = Some(30);
    let base = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("fmu_run_background");
    let fmu =
        limbic_harness::master::cosim::prepare_controller_fmu(&task, &base.join("fmu")).unwrap();
    for continuing in [false, true] {
        let go = |backend: Backend, dir: &str| {
            let mut plant = CartPole::new(task.clone()).unwrap();
            let options = RunOptions {
                method: Method::Mb { horizon: 2 },
                episodes: 4,
                seed: 6,
                quiet: true,
                stop_when_solved: false,
                plant_change: None,
                backend,
            };
            let out = base.join(format!("{dir}_{continuing}"));
            if continuing {
                run_continuing(&mut plant, &options, &out).unwrap()
            } else {
                run(&mut plant, &options, &out).unwrap()
            }
        };
        let a = go(Backend::InProcess, "in_process");
        let b = go(Backend::Fmu(fmu.clone()), "through_fmu");
        assert_eq!(bits(&a), bits(&b), "continuing {continuing}");
        assert_eq!(bits(&a), bits(&go(Backend::InProcess, "again")));
        assert_eq!(a.episodes.len(), 4);
        // Learning happened: the critic was trained by the second window or episode.
        assert!(a.episodes[1].critic_loss > 0.0, "continuing {continuing}");
    }
}

/// `controller.action_delay = 1`: the runner is a Jacobi master (the plant applies the previous
/// output over each period) in process as through the FMU, and both give the same bits; the
/// delay changes the run (it is not the Gauss-Seidel run under another name).
#[test]
fn a_jacobi_run_in_process_equals_the_one_through_the_fmu() {
    let mut task = small_task();
    task.controller.action_delay = 1;
    let base = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("fmu_run_jacobi");
    let fmu =
        limbic_harness::master::cosim::prepare_controller_fmu(&task, &base.join("fmu")).unwrap();
    let go = |task: &TaskConfig, backend: Backend, dir: &str| {
        let mut plant = CartPole::new(task.clone()).unwrap();
        let options = RunOptions {
            method: Method::Mb { horizon: 2 },
            episodes: 3,
            seed: 4,
            quiet: true,
            stop_when_solved: false,
            plant_change: None,
            backend,
        };
        run(&mut plant, &options, &base.join(dir)).unwrap()
    };
    let a = go(&task, Backend::InProcess, "in_process");
    let b = go(&task, Backend::Fmu(fmu), "through_fmu");
    assert_eq!(bits(&a), bits(&b));
    let mut gauss_seidel = task.clone();
    gauss_seidel.controller.action_delay = 0;
    let c = go(&gauss_seidel, Backend::InProcess, "gauss_seidel");
    assert_ne!(bits(&a), bits(&c));
}

/// Every episode's return and critic loss as bits, for exact comparisons.
fn bits(r: &limbic_harness::jobs::run::RunReport) -> Vec<u64> {
    r.episodes
        .iter()
        .flat_map(|e| [e.total_reward.to_bits(), e.critic_loss.to_bits()])
        .collect()
}
