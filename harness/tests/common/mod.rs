//! Shared by the FMU tests: a small cart-pole task (learning in milliseconds), its packaged and
//! unpacked controller FMU, and a simple plant to close the loop with.
#![allow(dead_code)]

use limbic::task::TaskConfig;
use limbic_harness::master::{Fmi2Library, Fmi3Library, FmiInstance, Slave, Slave3, UnpackedFmu};
use std::path::PathBuf;
use std::sync::Arc;

/// The core tests' fixtures: the same small task and closed-form world.
#[path = "../../../tests/common/mod.rs"]
mod core_fixtures;
pub use core_fixtures::world;

/// The Python interpreter that `scripts/setup.sh` set up: `$LIMBIC_PYTHON`, else the project's
/// virtual environment `.cache/venv`, else `python3` on PATH.
pub fn python3() -> std::process::Command {
    let venv = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../.cache/venv/bin/python3");
    let interpreter = match std::env::var_os("LIMBIC_PYTHON") {
        Some(p) if !p.is_empty() => PathBuf::from(p),
        _ if venv.exists() => venv,
        _ => PathBuf::from("python3"),
    };
    std::process::Command::new(interpreter)
}

/// The core tests' small cart-pole task, solved after 20 upright steps (episodes are 30).
pub fn small_task() -> TaskConfig {
    let mut t = core_fixtures::small_task();
    t.experiments["run"]["solved"]["upright"]["consecutive_steps"] = serde_json::json!(20);
    t
}

/// Build and unpack `task`'s controller FMU under the test's own temporary folder.
pub fn unpacked(task: &TaskConfig, name: &str) -> UnpackedFmu {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    let unpacked = limbic_harness::master::cosim::prepare_controller_fmu(task, &dir).unwrap();
    limbic_harness::master::archive::read_unpacked(&unpacked).unwrap()
}

/// [`unpacked`] as an FMI 3.0 FMU.
pub fn unpacked3(task: &TaskConfig, name: &str) -> UnpackedFmu {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    let version = limbic_fmi::Version::Fmi3;
    let unpacked =
        limbic_harness::master::cosim::prepare_controller_fmu_for(version, task, &dir).unwrap();
    limbic_harness::master::archive::read_unpacked(&unpacked).unwrap()
}

pub fn library3(fmu: &UnpackedFmu) -> Arc<Fmi3Library> {
    Arc::new(Fmi3Library::open(&fmu.library_path()).unwrap())
}

pub fn slave3(lib: &Arc<Fmi3Library>, fmu: &UnpackedFmu) -> Slave3 {
    Slave3::instantiate(
        lib.clone(),
        "test",
        &fmu.description.guid,
        Some(&fmu.resource_path()),
        true,
        false,
    )
    .unwrap()
}

pub fn library(fmu: &UnpackedFmu) -> Arc<Fmi2Library> {
    Arc::new(Fmi2Library::open(&fmu.library_path()).unwrap())
}

pub fn slave(lib: &Arc<Fmi2Library>, fmu: &UnpackedFmu) -> Slave {
    Slave::instantiate(
        lib.clone(),
        "test",
        &fmu.description.guid,
        Some(&fmu.resource_uri()),
        true,
        false,
    )
    .unwrap()
}

pub const HANGING: [f64; 5] = [0.0, 0.0, 0.0, -1.0, 0.0];

/// Drive `slave` in closed loop with [`world`] for `steps` steps, ending an episode every
/// `episode` steps; returns every output bit (actions, horizons, emotion, returns).
pub fn drive(
    slave: &mut dyn FmiInstance,
    x: &mut Vec<f64>,
    t0: usize,
    steps: usize,
    episode: usize,
) -> Vec<u64> {
    use limbic_controller_fmu::variables as v;
    let mut bits = Vec::new();
    let obs: Vec<u32> = (0..5).collect();
    for t in t0..t0 + steps {
        let end = t % episode == episode - 1;
        slave.set_real(&obs, x).unwrap();
        slave.set_boolean(&[v::EPISODE_END], &[end]).unwrap();
        slave.do_step(t as f64 * 0.05, 0.05).unwrap();
        let mut out = [0.0; 5];
        slave
            .get_real(
                &[
                    v::Layout::new(5, 1).action(0),
                    v::EMOTION,
                    v::SPE,
                    v::EPISODE_RETURN,
                    v::RPE,
                ],
                &mut out,
            )
            .unwrap();
        let mut h = [0i32; 2];
        slave
            .get_integer(&[v::HORIZON_USED, v::EPISODES], &mut h)
            .unwrap();
        bits.extend(out.iter().map(|o| o.to_bits()));
        bits.extend(h.iter().map(|&i| i as u64));
        *x = if end {
            HANGING.to_vec()
        } else {
            world(x, out[0])
        };
    }
    bits
}
