//! The FMUs as FMI 3.0 Co-Simulation FMUs (`limbic fmu build --fmi 3`): fmpy validates and
//! simulates them and its FMU3Slave master loop gives the FMI 2.0 loop's returns to the last
//! bit; the harness's own FMI 3.0 master couples controller and plant exactly as its FMI 2.0
//! master does; an FMI 3.0 instance computes what an FMI 2.0 instance computes, and its FMU
//! state restores bit for bit in a fresh instance, a second library load and a fresh process.

mod common;

use common::*;
use limbic_controller_fmu::variables as v;
use limbic_fmi::Version;
use limbic_harness::fmu_build::{build_controller_fmu_for, build_plant_fmu_for, locate_library};
use limbic_harness::fmu_build::{CONTROLLER_LIBRARY, PLANT_LIBRARY};
use limbic_harness::master::coupling::{run_coupled, ControllerSetup, Scheme};
use limbic_harness::master::{archive, FmiInstance};
use std::path::{Path, PathBuf};
use std::process::Command;

fn python(args: &[&str]) -> String {
    let out = common::python3()
        .args(args)
        .output()
        .expect("python3 with fmpy (scripts/setup.sh installs it)");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.status.success(), "python3 {args:?} failed:\n{text}");
    text
}

/// Controller and plant FMUs of `task` in `version`, in a fresh folder.
fn fmus(version: Version, task: &limbic::task::TaskConfig, name: &str) -> (PathBuf, PathBuf) {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    let controller = locate_library(CONTROLLER_LIBRARY).unwrap();
    let plant = locate_library(PLANT_LIBRARY).unwrap();
    (
        build_controller_fmu_for(version, task, &controller, &dir, None, None).unwrap(),
        build_plant_fmu_for(version, task, &plant, &dir).unwrap(),
    )
}

#[test]
fn fmpy_validates_and_simulates_the_fmi3_fmus() {
    let (controller, plant) = fmus(Version::Fmi3, &small_task(), "fmi3_validate");
    let jaco = limbic_harness::tasks::load("jaco").unwrap();
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("fmi3_validate_jaco");
    let _ = std::fs::remove_dir_all(&dir);
    let library = locate_library(CONTROLLER_LIBRARY).unwrap();
    let jaco_fmu = build_controller_fmu_for(Version::Fmi3, &jaco, &library, &dir, None, None);
    for fmu in [&controller, &plant, &jaco_fmu.unwrap()] {
        let out = python(&[
            "-c",
            "import sys; from fmpy.validation import validate_fmu; \
             from fmpy import read_model_description; \
             md = read_model_description(sys.argv[1]); p = validate_fmu(sys.argv[1]); \
             print(md.fmiVersion, p); sys.exit(1 if p else 0)",
            fmu.to_str().unwrap(),
        ]);
        assert_eq!(out.trim(), "3.0 []", "{}", fmu.display());
    }
    let script = r#"
import sys, numpy as np
from fmpy import simulate_fmu
t = np.arange(0.0, 3.0, 0.05)
signal = np.array([(ti, np.cos(np.pi + ti), np.sin(np.pi + ti), 1.0) for ti in t],
                  dtype=[('time', float), ('observation.cos_theta', float),
                         ('observation.sin_theta', float), ('observation.theta_dot', float)])
r = simulate_fmu(sys.argv[1], stop_time=3.0, output_interval=0.05, input=signal,
                 output=['action.u', 'steps', 'episodes'])
u = r['action.u']
assert len(r) == 61, len(r)
assert np.all(np.isfinite(u)) and np.all(np.abs(u) <= 1.0), u
assert r['steps'][-1] == 60, r['steps'][-1]
assert np.std(u[1:]) > 0.0, 'the controller acts'
print('simulated', len(r), 'points; last action', u[-1])
"#;
    let out = python(&["-c", script, controller.to_str().unwrap()]);
    assert!(out.contains("simulated 61 points"), "{out}");
    // The plant alone, pushed by nothing: the pole swings a little about its initial state.
    let script = r#"
import sys, numpy as np
from fmpy import simulate_fmu
r = simulate_fmu(sys.argv[1], stop_time=2.0, output_interval=0.05,
                 output=['observation.cos_theta', 'observation.x'])
c = r['observation.cos_theta']
assert len(r) == 41 and np.all(np.isfinite(c)) and np.all(np.abs(c) <= 1.0), c
assert np.std(c) > 0.0, 'the plant moves'
print('plant simulated', len(r), 'points')
"#;
    let out = python(&["-c", script, plant.to_str().unwrap()]);
    assert!(out.contains("plant simulated 41 points"), "{out}");
}

fn fmpy_loop(controller: &Path, plant: &Path, json: &Path) -> Vec<String> {
    let example = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/fmpy_cosim.py");
    let out = python(&[
        example.to_str().unwrap(),
        controller.to_str().unwrap(),
        plant.to_str().unwrap(),
        "--episodes",
        "3",
        "--seed",
        "2",
        "--json",
        json.to_str().unwrap(),
    ]);
    println!("{out}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(json).unwrap()).unwrap();
    v["returns"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r.as_str().unwrap().to_string())
        .collect()
}

#[test]
fn fmpy_fmu3slave_loop_gives_the_fmi2_loops_returns_bit_for_bit() {
    let task = small_task();
    let (c2, p2) = fmus(Version::Fmi2, &task, "fmi3_loop_2");
    let (c3, p3) = fmus(Version::Fmi3, &task, "fmi3_loop_3");
    let r2 = fmpy_loop(&c2, &p2, &c2.with_file_name("returns.json"));
    let r3 = fmpy_loop(&c3, &p3, &c3.with_file_name("returns.json"));
    assert_eq!(r2.len(), 3);
    // repr() of a float round-trips: equal strings are equal bits.
    assert_eq!(r3, r2, "FMI 3.0 loop {r3:?} against FMI 2.0 loop {r2:?}");
}

fn unpack_all(controller: &Path, plant: &Path) -> (archive::UnpackedFmu, archive::UnpackedFmu) {
    let c = archive::unpack(controller, &controller.with_extension("c")).unwrap();
    let p = archive::unpack(plant, &plant.with_extension("p")).unwrap();
    (c, p)
}

#[test]
fn the_rust_fmi3_master_couples_exactly_as_the_fmi2_master() {
    let task = small_task();
    let (c2, p2) = fmus(Version::Fmi2, &task, "fmi3_couple_2");
    let (c3, p3) = fmus(Version::Fmi3, &task, "fmi3_couple_3");
    let (c2, p2) = unpack_all(&c2, &p2);
    let (c3, p3) = unpack_all(&c3, &p3);
    assert_eq!(c3.description.version, Version::Fmi3);
    assert!(c3
        .library_path()
        .ends_with("binaries/x86_64-linux/limbic_cartpole.so"));
    for (scheme, action_delay) in [(Scheme::GaussSeidel, 0), (Scheme::Jacobi, 1)] {
        let setup = || ControllerSetup {
            method: 1,
            horizon: 4,
            seed: 3,
            action_delay,
        };
        let a = run_coupled(&task, &c2, &p2, setup(), scheme, 3).unwrap();
        let b = run_coupled(&task, &c3, &p3, setup(), scheme, 3).unwrap();
        let bits = |e: &[limbic_harness::master::coupling::CoupledEpisode]| {
            e.iter()
                .map(|x| x.total_reward.to_bits())
                .collect::<Vec<_>>()
        };
        assert_eq!(bits(&b), bits(&a), "{scheme:?}");
    }
}

/// 75 learning steps from seed 11, then the serialised state, the plant's state there and the
/// outputs of 40 more steps.
fn run_and_save(s: &mut dyn FmiInstance) -> (Vec<u8>, Vec<f64>, Vec<u64>) {
    s.set_integer(&[v::SEED], &[11]).unwrap();
    s.initialize(0.0).unwrap();
    let mut x = HANGING.to_vec();
    drive(s, &mut x, 0, 75, 30);
    let bytes = s.serialize_state().unwrap();
    let saved_x = x.clone();
    let after = drive(s, &mut x, 75, 40, 30);
    (bytes, saved_x, after)
}

#[test]
fn an_fmi3_instance_computes_what_an_fmi2_instance_does_and_its_state_restores() {
    let task = small_task();
    let f2 = unpacked(&task, "fmi3_state_2");
    let f3 = unpacked3(&task, "fmi3_state_3");
    let (bytes2, _, after2) = run_and_save(&mut slave(&library(&f2), &f2));
    let lib3 = library3(&f3);
    let (bytes3, x, after3) = run_and_save(&mut slave3(&lib3, &f3));
    assert!(after3 == after2, "FMI 3.0 outputs differ from FMI 2.0's");
    // One state format: an FMI 2.0 instance's state continues in an FMI 3.0 instance (the
    // bytes themselves differ in the measured decision time they hold).
    let mut crossed = slave3(&lib3, &f3);
    crossed.restore_state(&bytes2).unwrap();
    crossed.initialize(0.0).unwrap();
    let mut xc = x.clone();
    assert!(
        drive(&mut crossed, &mut xc, 75, 40, 30) == after2,
        "FMI 2.0 state in FMI 3.0"
    );
    // A fresh FMI 3.0 instance of a second library load, restored before initialisation.
    let lib3b = library3(&f3);
    let mut fresh = slave3(&lib3b, &f3);
    fresh.restore_state(&bytes3).unwrap();
    assert!(fresh.serialize_state().unwrap() == bytes3);
    fresh.initialize(0.0).unwrap();
    let mut x2 = x.clone();
    assert!(
        drive(&mut fresh, &mut x2, 75, 40, 30) == after3,
        "restored: diverged"
    );
    // And in a fresh process: this test binary again, running the ignored test below.
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("fmi3_state_3");
    std::fs::write(dir.join("state.bin"), &bytes3).unwrap();
    let expected: Vec<String> = after3.iter().map(u64::to_string).collect();
    std::fs::write(dir.join("expected.txt"), expected.join(" ")).unwrap();
    let x_text: Vec<String> = x.iter().map(|v| v.to_bits().to_string()).collect();
    std::fs::write(dir.join("x.txt"), x_text.join(" ")).unwrap();
    let out = Command::new(std::env::current_exe().unwrap())
        .args([
            "--ignored",
            "--exact",
            "restore_in_this_process",
            "--nocapture",
        ])
        .env("LIMBIC_FMI3_STATE_DIR", &dir)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(text.contains("restored bit for bit"), "{text}");
}

/// The other process of the test above (does nothing without its folder).
#[test]
#[ignore]
fn restore_in_this_process() {
    let Some(dir) = std::env::var_os("LIMBIC_FMI3_STATE_DIR").map(PathBuf::from) else {
        return;
    };
    let f3 = archive::read_unpacked(&dir.join("unpacked")).unwrap();
    let bytes = std::fs::read(dir.join("state.bin")).unwrap();
    let read = |name: &str| std::fs::read_to_string(dir.join(name)).unwrap();
    let expected: Vec<u64> = read("expected.txt")
        .split(' ')
        .map(|s| s.parse().unwrap())
        .collect();
    let mut x: Vec<f64> = read("x.txt")
        .split(' ')
        .map(|s| f64::from_bits(s.parse().unwrap()))
        .collect();
    let mut s = slave3(&library3(&f3), &f3);
    s.restore_state(&bytes).unwrap();
    s.initialize(0.0).unwrap();
    assert!(drive(&mut s, &mut x, 75, 40, 30) == expected, "diverged");
    println!("restored bit for bit");
}
