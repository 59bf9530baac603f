//! The seeded learning tests on the Bullet Jaco arm (shortened: 6 of the paper's 50
//! episodes), with the controller driven through its FMU `limbic_jaco.fmu`.

use limbic::agent::Method;
use limbic_harness::jobs::run::{run, Backend, RunOptions};
use limbic_harness::plant::JacoArm;
use limbic_harness::tasks;
use std::path::PathBuf;

/// Six seeded episodes of `method` on the arm through the FMU, in `name` under the test's
/// folder.
fn six_episodes(method: Method, name: &str) -> limbic_harness::jobs::run::RunReport {
    let task = tasks::load("jaco").unwrap();
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let fmu =
        limbic_harness::master::cosim::prepare_controller_fmu(&task, &out.join("fmu")).unwrap();
    assert!(
        fmu.join("binaries/linux64/limbic_jaco.so").exists(),
        "the task's controller FMU is limbic_jaco"
    );
    let mut plant = JacoArm::new(task).unwrap();
    let options = RunOptions {
        method,
        episodes: 6,
        seed: 0,
        quiet: false,
        stop_when_solved: false,
        plant_change: None,
        backend: Backend::Fmu(fmu),
    };
    let report = run(&mut plant, &options, &out).unwrap();
    assert!(out.join("last_episode.json").exists());
    report
}

fn final_distances(report: &limbic_harness::jobs::run::RunReport) -> Vec<f64> {
    let d: Vec<f64> = report
        .episodes
        .iter()
        .map(|e| e.final_distance.expect("a reaching task reports distances"))
        .collect();
    println!(
        "final distances (cm): {:?}",
        d.iter()
            .map(|x| (x * 1000.0).round() / 10.0)
            .collect::<Vec<_>>()
    );
    d
}

/// The task's default emotion (issue 23: warm probes of the value of deliberation, H_max = 25,
/// the running reward at the plan's end, plans held 3) reaches the goal within a few episodes.
/// Measured with seed 0 (Fig. 12's run of the same seed, in process): final distance per
/// episode 54.2 cm (the random warm-up), 63.3, 2.4, 1.7, 0.3, 0.2 cm, first solved (within
/// 2 cm) at episode 4, at a mean H of 12–18 after the warm-up.
#[test]
fn the_default_emotion_reaches_the_goal_by_episode_6() {
    let report = six_episodes(Method::Emotion, "jaco-learning-emotion");
    let d = final_distances(&report);
    let first = report.episodes.iter().position(|e| e.solved).map(|k| k + 1);
    assert!(
        matches!(first, Some(k) if k <= 5),
        "first solved at {first:?} (measured: 4)"
    );
    assert!(
        d[4] < 0.01 && d[5] < 0.01,
        "episodes 5–6 end {:.1} and {:.1} cm from the goal (measured 0.3 and 0.2)",
        d[4] * 100.0,
        d[5] * 100.0
    );
    // It plans (the habit cannot place the hand), and never beyond H_max.
    for e in &report.episodes[1..] {
        assert!(
            e.mean_horizon > 5.0 && e.mean_horizon <= 25.0,
            "{}",
            e.mean_horizon
        );
    }
}

/// `mb` with H = 4 brings the end-effector closer to the goal over the episodes. Measured with
/// seed 0 and the default configuration, final distance per episode: 54.2 cm (episode 1, the
/// random warm-up), 79.4, 20.8, 16.0, 15.8, 9.3 cm; return −101.6, −176.6, −41.5, −19.8,
/// −18.2, −13.3.
#[test]
fn mb_with_horizon_4_brings_the_end_effector_closer_to_the_goal() {
    let report = six_episodes(Method::Mb { horizon: 4 }, "jaco-learning-mb4");
    let d = final_distances(&report);
    let r: Vec<f64> = report.episodes.iter().map(|e| e.total_reward).collect();
    println!("returns: {r:?}");
    let late = (d[4] + d[5]) / 2.0;
    assert!(
        late < 0.5 * d[0],
        "episodes 5–6 end {:.1} cm from the goal, the random warm-up {:.1} cm",
        late * 100.0,
        d[0] * 100.0
    );
    // Returns are negative: the late ones are at least twice as good as the early ones.
    assert!(
        (r[4] + r[5]) / 2.0 > 0.5 * (r[0] + r[1]) / 2.0,
        "returns did not improve"
    );
    assert!(report.episodes[1..].iter().all(|e| e.mean_horizon == 4.0));
}
