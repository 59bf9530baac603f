//! A task without episodes: the rapier cart-pole is reset once and runs on, the controller FMU
//! never sees `episode_end` and learns every 200 transitions (`learn_every_steps`, in the
//! background with the takeover 20 steps later, f32 training). Measured with seed 0 and mb
//! H = 6 (`limbic run --continuing`, docs/results.md): the 6th window of 10 s is the first to
//! meet the solved criterion (upright for 50 steps without touching the rail's end); the test
//! allows twice that.

use limbic::agent::{LearningMode, Method};
use limbic::nn::Precision;
use limbic_harness::jobs::run::{run_continuing, Backend, RunOptions};
use limbic_harness::plant::CartPole;
use limbic_harness::tasks;
use std::path::PathBuf;

#[test]
fn a_continuing_cart_pole_learns_to_swing_up_and_balance_by_window_12() {
    let mut task = tasks::load("cartpole").unwrap();
    task.controller.learn_every_steps = Some(task.episode_steps);
    task.controller.training_precision = Precision::F32;
    task.controller.learning = LearningMode::Background;
    task.controller.takeover_steps = Some(20);
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("continuing");
    let fmu =
        limbic_harness::master::cosim::prepare_controller_fmu(&task, &out.join("fmu")).unwrap();
    let mut plant = CartPole::new(task).unwrap();
    let options = RunOptions {
        method: Method::Mb { horizon: 6 },
        episodes: 12,
        seed: 0,
        quiet: false,
        stop_when_solved: true,
        plant_change: None,
        backend: Backend::Fmu(fmu),
    };
    let report = run_continuing(&mut plant, &options, &out).unwrap();
    let first = report.first_solved_episode.map(|w| w + 1);
    println!("first solved window: {first:?}");
    assert!(first.is_some_and(|w| w <= 12), "not solved by window 12");
    assert_eq!(report.configuration["continuing"], true);
    let last = report.episodes.last().unwrap();
    assert!(last.solved && last.longest_upright >= 50);
}
