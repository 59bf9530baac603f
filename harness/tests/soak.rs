//! The short soak (issue 16): the controller FMU driven through its FMI functions with learning
//! on, made cheap (a replay buffer of 600 transitions, few updates per episode) so that the
//! buffer fills early; after that the FMU state's size must not change at all and resident
//! memory must stay flat. `limbic soak` runs the long version.

mod common;

use limbic::agent::Method;
use limbic_harness::jobs::soak::{soak, SoakSetup};
use limbic_harness::plant::CartPole;
use std::path::PathBuf;

#[test]
fn after_the_replay_buffer_fills_nothing_grows() {
    let mut task = common::small_task();
    task.controller.replay_capacity = 600;
    task.controller.model_steps_per_episode = 10;
    task.controller.actor_critic.updates_per_episode = 10;
    let mut plant = CartPole::new(task.clone()).unwrap();
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("soak");
    let _ = std::fs::remove_dir_all(&dir);
    let setup = SoakSetup {
        steps: 10_000,
        episode_steps: 100,
        learning: true,
        method: Method::Mb { horizon: 2 },
        seed: 1,
        report_every: 500,
    };
    let report = soak(&task, &mut plant, &dir, &setup, |_| {}).unwrap();
    assert_eq!(report.samples.len(), 20);
    assert_eq!(report.samples.last().unwrap().episodes, 100);
    // The buffer holds 600 transitions after 7 episodes (99 transitions each): from the sample
    // at step 1000 on the state's size stays within a few bytes (measured: it alternates by 8
    // bytes between samples), however long it runs.
    let sizes: Vec<usize> = report.samples.iter().map(|s| s.fmu_state_bytes).collect();
    assert!(
        sizes[0] + 5_000 < sizes[1],
        "the buffer fills first: {sizes:?}"
    );
    let after = &sizes[1..];
    let (lo, hi) = (after.iter().min().unwrap(), after.iter().max().unwrap());
    assert!(
        hi - lo <= 64,
        "the state grows after the buffer is full: {sizes:?}"
    );
    // Resident memory: flat after warm-up (allocator noise allowed, not a leak per step).
    let rss: Vec<u64> = report.samples.iter().map(|s| s.resident_bytes).collect();
    let warm = rss[2];
    let grown = rss.last().unwrap().saturating_sub(warm);
    assert!(
        grown < 2 << 20,
        "RSS grew by {grown} bytes after warm-up: {rss:?}"
    );
    assert!(report.decision_p50_us > 0.0 && report.decision_p99_us >= report.decision_p50_us);
}
