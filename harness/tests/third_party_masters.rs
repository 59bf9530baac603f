//! The FMUs in a master no one here wrote: libcosim (Open Simulation Platform) through
//! libcosimpy 0.0.6 (`examples/libcosimpy_cosim.py`). libcosim steps every FMU from the previous
//! values (Jacobi), so the controller runs with `action_delay = 1`; episodes end through its
//! override manipulator. The run learns, and its returns are those of the harness's own Jacobi
//! master (`master::coupling`) with the same seed.

mod common;

use limbic_harness::fmu_build::{build_plant_fmu, locate_library, PLANT_LIBRARY};
use limbic_harness::master::coupling::{run_coupled, ControllerSetup, Scheme};
use limbic_harness::master::{archive, cosim};
use limbic_harness::tasks;
use std::path::PathBuf;

#[test]
fn libcosim_couples_the_fmus_learns_and_agrees_with_our_jacobi_master() {
    let task = tasks::load("cartpole").unwrap();
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("libcosim");
    let _ = std::fs::remove_dir_all(&dir);
    let ctrl_dir = cosim::prepare_controller_fmu(&task, &dir.join("controller")).unwrap();
    let controller = archive::read_unpacked(&ctrl_dir).unwrap();
    let ctrl_fmu = dir.join("controller/limbic_cartpole.fmu");
    let plant_fmu = build_plant_fmu(&task, &locate_library(PLANT_LIBRARY).unwrap(), &dir).unwrap();
    archive::unpack(&plant_fmu, &dir.join("plant")).unwrap();
    let plant = archive::read_unpacked(&dir.join("plant")).unwrap();
    let episodes = 4;
    let script = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../examples/libcosimpy_cosim.py");
    let out = common::python3()
        .arg(&script)
        .args([ctrl_fmu.to_str().unwrap(), plant_fmu.to_str().unwrap()])
        .args([
            "--episodes",
            &episodes.to_string(),
            "--method",
            "1",
            "--horizon",
            "6",
        ])
        .args(["--seed", "0"])
        .output()
        .expect("python3 with libcosimpy (scripts/test.sh installs it)");
    let stdout = String::from_utf8_lossy(&out.stdout);
    println!("{stdout}{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "the libcosimpy master failed");
    let returns: Vec<f64> = stdout
        .lines()
        .filter_map(|l| l.split("return").nth(1))
        .map(|r| r.split_whitespace().next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(returns.len(), episodes);
    let setup = ControllerSetup {
        method: 1,
        horizon: 6,
        seed: 0,
        action_delay: 1,
    };
    let ours = run_coupled(&task, &controller, &plant, setup, Scheme::Jacobi, episodes).unwrap();
    for (k, (a, b)) in returns.iter().zip(&ours).enumerate() {
        // The script prints two decimals.
        assert!(
            (a - b.total_reward).abs() < 0.006,
            "episode {}: libcosim {a}, our Jacobi master {}",
            k + 1,
            b.total_reward
        );
    }
    // It learns: measured −456 (random warm-up), −287, −325, −204.
    assert!(returns[3] > returns[0] + 150.0, "{returns:?}");
}
