//! `limbic run --backend torch` (the harness built with its `torch` feature): the learning
//! loop with the networks trained by libtorch, and the learned weights handed on to a native
//! agent and to a controller FMU.
#![cfg(feature = "torch")]

use limbic::agent::{Agent, Method};
use limbic::nn::interchange::WeightFile;
use limbic_harness::jobs::run::{run, Backend, RunOptions};
use limbic_harness::plant::CartPole;
use std::path::PathBuf;

mod common;

#[test]
fn torch_trained_weights_reach_a_native_agent_and_an_fmu() {
    let task = common::small_task();
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("torch-backend");
    let _ = std::fs::remove_dir_all(&out);
    let mut plant = CartPole::new(task.clone()).unwrap();
    let options = RunOptions {
        method: Method::Mb { horizon: 2 },
        episodes: 3,
        seed: 0,
        quiet: true,
        stop_when_solved: false,
        plant_change: None,
        backend: Backend::Torch {
            device: "cpu".into(),
        },
    };
    let report = run(&mut plant, &options, &out).unwrap();
    assert_eq!(report.episodes.len(), 3);
    assert!(report.episodes.iter().all(|e| e.total_reward.is_finite()));
    let text = std::fs::read_to_string(out.join("weights.json")).unwrap();
    let w = WeightFile::from_json(&text, "weights.json").unwrap();
    let mut agent = Agent::new(&task, Method::Mb { horizon: 0 }, 7).unwrap();
    let untrained = agent.export_weights();
    agent.import_weights(&w, "weights.json").unwrap();
    assert!(agent.export_weights() == w && w != untrained);
    let library =
        limbic_harness::fmu_build::locate_library(limbic_harness::fmu_build::CONTROLLER_LIBRARY)
            .unwrap();
    let fmu =
        limbic_harness::fmu_build::build_controller_fmu(&task, &library, &out, None, Some(&w))
            .unwrap();
    assert!(fmu.exists());
}
