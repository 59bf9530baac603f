//! Sample and hold: a master that steps faster than the control period (h = T/n) gets the same
//! decisions and returns as one that steps once per period, in both coupling schemes, while
//! the controller learns; FMI 2.0 and 3.0 alike.

mod common;

use common::*;
use limbic_harness::fmu_build::{build_plant_fmu_for, locate_library, PLANT_LIBRARY};
use limbic_harness::master::coupling::{run_coupled_with, ControllerSetup, Scheme};
use limbic_harness::master::{archive, UnpackedFmu};
use std::path::PathBuf;

fn plant(version: limbic_fmi::Version, name: &str) -> UnpackedFmu {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    let library = locate_library(PLANT_LIBRARY).unwrap();
    let fmu = build_plant_fmu_for(version, &small_task(), &library, &dir).unwrap();
    archive::unpack(&fmu, &dir.join("unpacked")).unwrap();
    archive::read_unpacked(&dir.join("unpacked")).unwrap()
}

#[test]
fn steps_of_t_over_n_give_the_returns_of_one_step_per_period() {
    let task = small_task();
    let fmus = [
        (
            unpacked(&task, "sample_hold_ctrl2"),
            plant(limbic_fmi::Version::Fmi2, "sample_hold_plant2"),
        ),
        (
            unpacked3(&task, "sample_hold_ctrl3"),
            plant(limbic_fmi::Version::Fmi3, "sample_hold_plant3"),
        ),
    ];
    let episodes = 5;
    for (controller, plant) in &fmus {
        for (scheme, delay) in [(Scheme::GaussSeidel, 0), (Scheme::Jacobi, 1)] {
            let setup = ControllerSetup {
                method: 1, // mb
                horizon: 2,
                seed: 3,
                action_delay: delay,
            };
            let returns = |n: usize| -> Vec<u64> {
                run_coupled_with(&task, (controller, plant), setup, (scheme, n), episodes)
                    .unwrap()
                    .iter()
                    .map(|e| e.total_reward.to_bits())
                    .collect()
            };
            let once = returns(1);
            assert_eq!(once.len(), episodes);
            // 0.05 s, 0.025 s and 0.01 s communication steps for the 0.05 s period.
            for n in [2, 5] {
                assert_eq!(returns(n), once, "{scheme:?}: h = T/{n}");
            }
        }
    }
}
