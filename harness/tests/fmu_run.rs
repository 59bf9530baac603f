//! `limbic run` through the controller FMU gives exactly the numbers of the in-process run:
//! the FMU adds the FMI calls and nothing else.

mod common;

use common::small_task;
use limbic::agent::Method;
use limbic_harness::jobs::run::{run, Backend, RunOptions};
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
