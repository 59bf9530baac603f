//! The seeded learning test of the H-step controller on the rapier cart-pole.

use limbic::agent::Method;
use limbic_harness::jobs::run::{run, RunOptions};
use limbic_harness::plant::CartPole;
use limbic_harness::tasks;

/// `mb` with H = 6 learns the swing-up from scratch within 20 episodes. Measured with seed 0
/// and the default configuration: the first solved episode is the 4th (episode 1 is the
/// random warm-up; by episode 4 the pole stays upright for 165 consecutive steps).
#[test]
fn mb_with_horizon_6_solves_the_swing_up_within_20_episodes() {
    let mut plant = CartPole::new(tasks::load("cartpole").unwrap()).unwrap();
    let out = std::env::temp_dir().join(format!("limbic-learning-{}", std::process::id()));
    let options = RunOptions {
        method: Method::Mb { horizon: 6 },
        episodes: 20,
        seed: 0,
        quiet: false,
        stop_when_solved: true,
    };
    let report = run(&mut plant, &options, &out).unwrap();
    let first = report.first_solved_episode.map(|e| e + 1);
    println!("first solved episode: {first:?}");
    assert!(
        first.is_some_and(|e| e <= 20),
        "not solved within 20 episodes"
    );
    let last = report.episodes.last().unwrap();
    assert!(last.solved && last.longest_upright >= 50);
    assert!(last.mean_horizon == 6.0);
    assert!(out.join("report.json").exists() && out.join("learning_curve.svg").exists());
}
