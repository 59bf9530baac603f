//! The FMUs from outside Rust: fmpy validates both and runs the controller with an input
//! signal; the fmpy master loop of `examples/fmpy_cosim.py` couples controller and plant FMUs,
//! reproduces `limbic run` exactly and learns; the C host of `examples/c_host` compiles as C99
//! and C++17 with every warning an error and runs clean under valgrind. Python with fmpy, gcc,
//! g++ and valgrind are installed by `scripts/setup.sh`.

mod common;

use common::small_task;
use limbic::task::TaskConfig;
use limbic_harness::fmu_build::{build_controller_fmu, build_plant_fmu, locate_library};
use limbic_harness::fmu_build::{build_controller_fmu_for, build_plant_fmu_for};
use limbic_harness::fmu_build::{CONTROLLER_LIBRARY, PLANT_LIBRARY};
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Both FMUs of `task` in a fresh folder.
fn fmus(task: &TaskConfig, name: &str) -> (PathBuf, PathBuf) {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    let controller = locate_library(CONTROLLER_LIBRARY).unwrap();
    let plant = locate_library(PLANT_LIBRARY).unwrap();
    assert!(
        plant.exists(),
        "{} is missing: build the workspace first (scripts/test.sh does)",
        plant.display()
    );
    (
        build_controller_fmu(task, &controller, &dir, None, None).unwrap(),
        build_plant_fmu(task, &plant, &dir).unwrap(),
    )
}

fn run(cmd: &mut Command) -> String {
    let out = cmd.output().unwrap_or_else(|e| panic!("{cmd:?}: {e}"));
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.status.success(), "{cmd:?} failed:\n{text}");
    text
}

fn python() -> Command {
    let ok = common::python3()
        .args(["-c", "import fmpy"])
        .status()
        .is_ok_and(|s| s.success());
    assert!(
        ok,
        "python3 with fmpy is needed: scripts/setup.sh installs it"
    );
    common::python3()
}

/// Every FMU (the cart-pole's controller and plant, the Jaco arm's controller), in both
/// standards, runs its own DefaultExperiment in fmpy with no inputs (its start values lie inside
/// the declared ranges: no warning, no error), and sampled at the control instants its outputs
/// are the same at communication steps of 0.05, 0.025 and 0.01 s (sample and hold).
#[test]
fn every_fmu_runs_its_default_experiment_and_the_same_at_every_divisor_of_the_period() {
    use limbic_fmi::Version;
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("hosts_default_experiment");
    let _ = std::fs::remove_dir_all(&dir);
    let controller = locate_library(CONTROLLER_LIBRARY).unwrap();
    let plant = locate_library(PLANT_LIBRARY).unwrap();
    let cartpole = limbic_harness::tasks::load("cartpole").unwrap();
    let jaco = limbic_harness::tasks::load("jaco").unwrap();
    let mut fmus = Vec::new();
    for (version, tag) in [(Version::Fmi2, "fmi2"), (Version::Fmi3, "fmi3")] {
        let d = dir.join(tag);
        for task in [&cartpole, &jaco] {
            let fmu = build_controller_fmu_for(version, task, &controller, &d, None, None);
            fmus.push((fmu.unwrap(), "episode_return"));
        }
        let fmu = build_plant_fmu_for(version, &cartpole, &plant, &d).unwrap();
        fmus.push((fmu, "observation.theta_dot"));
    }
    let script = r#"
import sys, numpy as np
from fmpy import simulate_fmu, read_model_description
path, signal = sys.argv[1], sys.argv[2]
messages = []
def logger(component, instance, status, category, message):
    messages.append((status, message))
md = read_model_description(path)
d = md.defaultExperiment
r = simulate_fmu(path, logger=logger, debug_logging=False)
assert abs(r['time'][-1] - float(d.stopTime)) < 1e-9, r['time'][-1]
bad = [m for m in messages if int(m[0]) > 0]
assert not bad, bad
runs = {}
T = float(d.stepSize)
for h in (T, T / 2, T / 5):
    r = simulate_fmu(path, stop_time=1.0, output_interval=h, output=[signal])
    t = r['time']
    at = np.isclose(t / T, np.round(t / T), atol=1e-9)
    runs[h] = r[signal][at]
    assert len(runs[h]) == 21, (h, len(runs[h]))
first = runs[T]
assert np.all(np.isfinite(first)), first
for h, v in runs.items():
    assert np.array_equal(v, first), (h, v, first)
print('default experiment', len(r), 'points; the same at', sorted(runs))
"#;
    for (fmu, signal) in &fmus {
        let out = run(python().args(["-c", script, fmu.to_str().unwrap(), signal]));
        assert!(out.contains("the same at"), "{}: {out}", fmu.display());
    }
}

#[test]
fn fmpy_validates_the_jaco_controller_fmu() {
    let task = limbic_harness::tasks::load("jaco").unwrap();
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("hosts_jaco");
    let _ = std::fs::remove_dir_all(&dir);
    let fmu = build_controller_fmu(
        &task,
        &locate_library(CONTROLLER_LIBRARY).unwrap(),
        &dir,
        None,
        None,
    )
    .unwrap();
    assert!(fmu.ends_with("limbic_jaco.fmu"));
    let out = run(python().args([
        "-c",
        "import sys; from fmpy.validation import validate_fmu; from fmpy import read_model_description; \
         p = validate_fmu(sys.argv[1]); md = read_model_description(sys.argv[1]); \
         ins = [v for v in md.modelVariables if v.name.startswith('observation.')]; \
         outs = [v for v in md.modelVariables if v.name.startswith('action.')]; \
         print(p, len(ins), len(outs)); sys.exit(1 if p else 0)",
        fmu.to_str().unwrap(),
    ]));
    assert!(out.trim() == "[] 21 6", "{}: {out}", fmu.display());
}

#[test]
fn fmpy_validates_both_fmus_and_simulates_the_controller() {
    let (controller, plant) = fmus(&small_task(), "hosts_validate");
    for fmu in [&controller, &plant] {
        let out = run(python().args([
            "-c",
            "import sys; from fmpy.validation import validate_fmu; \
             p = validate_fmu(sys.argv[1]); print(p); sys.exit(1 if p else 0)",
            fmu.to_str().unwrap(),
        ]));
        assert!(out.trim() == "[]", "{}: {out}", fmu.display());
    }
    // simulate_fmu with an input signal: a pendulum swinging at 1 rad/s fed to the controller.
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
    let out = run(python().args(["-c", script, controller.to_str().unwrap()]));
    assert!(out.contains("simulated 61 points"), "{out}");
}

fn cosim(controller: &Path, plant: &Path, episodes: usize, seed: u64, json: &Path) -> Vec<f64> {
    let out = run(python().arg(root().join("examples/fmpy_cosim.py")).args([
        controller.to_str().unwrap(),
        plant.to_str().unwrap(),
        "--episodes",
        &episodes.to_string(),
        "--seed",
        &seed.to_string(),
        "--json",
        json.to_str().unwrap(),
    ]));
    println!("{out}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(json).unwrap()).unwrap();
    v["returns"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r.as_str().unwrap().parse().unwrap())
        .collect()
}

#[test]
fn the_fmpy_master_loop_reproduces_limbic_run_bit_for_bit() {
    let task = small_task();
    let (controller, plant) = fmus(&task, "hosts_cosim_exact");
    let returns = cosim(
        &controller,
        &plant,
        3,
        5,
        &controller.with_extension("json"),
    );
    let mut cartpole = limbic_harness::plant::CartPole::new(task.clone()).unwrap();
    let options = limbic_harness::jobs::run::RunOptions {
        method: task.controller.method,
        backend: limbic_harness::jobs::run::Backend::InProcess,
        episodes: 3,
        seed: 5,
        quiet: true,
        stop_when_solved: false,
        plant_change: None,
    };
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("hosts_cosim_exact/run");
    let report = limbic_harness::jobs::run::run(&mut cartpole, &options, &out).unwrap();
    let expected: Vec<f64> = report.episodes.iter().map(|e| e.total_reward).collect();
    assert_eq!(returns, expected);
}

/// Seed 0 on the full cart-pole task (measured with the default emotion of 2026-12-22, numerics
/// version 2: returns −465.8, −299.2, −265.6, −201.6, −175.1, those of `limbic run`; episode 1
/// is the random warm-up).
#[test]
fn the_fmpy_master_loop_learns_over_five_episodes() {
    let task = limbic_harness::tasks::load("cartpole").unwrap();
    let (controller, plant) = fmus(&task, "hosts_cosim_learn");
    let r = cosim(
        &controller,
        &plant,
        5,
        0,
        &controller.with_extension("json"),
    );
    assert_eq!(r.len(), 5);
    println!("fmpy returns: {r:?}");
    let (first, last) = ((r[0] + r[1]) / 2.0, (r[3] + r[4]) / 2.0);
    assert!(
        last > first + 50.0 && r[4] > r[0],
        "the return must improve: {r:?}"
    );
}

#[test]
fn the_c_host_compiles_strictly_and_runs_clean_under_valgrind() {
    let (controller, _) = fmus(&small_task(), "hosts_c");
    let dir = controller.with_extension("unpacked");
    limbic_harness::master::unpack(&controller, &dir).unwrap();
    let source = root().join("examples/c_host/cartpole_host.c");
    let include = root().join("include");
    let c_bin = dir.with_extension("c99");
    let cpp_bin = dir.with_extension("cpp17");
    run(Command::new("gcc")
        .args(["-std=c99", "-Wall", "-Wextra", "-Werror", "-O2", "-I"])
        .arg(&include)
        .arg(&source)
        .arg("-o")
        .arg(&c_bin)
        .args(["-ldl", "-lm"]));
    run(Command::new("g++")
        .args([
            "-std=c++17",
            "-x",
            "c++",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-O2",
            "-I",
        ])
        .arg(&include)
        .arg(&source)
        .arg("-o")
        .arg(&cpp_bin)
        .arg("-ldl"));
    let out = run(Command::new(&c_bin).arg(&dir).args(["3", "30"]));
    assert!(out.contains("episode 3 return"), "{out}");
    assert!(
        out.contains("restored instance decides identically"),
        "{out}"
    );
    let out = run(Command::new("valgrind")
        .args([
            "--leak-check=full",
            "--errors-for-leak-kinds=definite,indirect",
            "--error-exitcode=9",
        ])
        .arg(&cpp_bin)
        .arg(&dir)
        .args(["2", "10"]));
    assert!(out.contains("ERROR SUMMARY: 0 errors"), "{out}");
    assert!(
        out.contains("definitely lost: 0 bytes") || out.contains("All heap blocks were freed"),
        "{out}"
    );
}

/// The FMI 3.0 C host (examples/c_host/cartpole_host3.c) on an FMI 3.0 FMU of the same task
/// prints the FMI 2.0 host's returns, compiles as C99 and C++17, and runs clean under valgrind.
#[test]
fn the_fmi3_c_host_matches_the_fmi2_host_and_runs_clean_under_valgrind() {
    let task = small_task();
    let (fmi2_fmu, _) = fmus(&task, "hosts_c3_fmi2");
    let dir3 = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("hosts_c3");
    let _ = std::fs::remove_dir_all(&dir3);
    let library = locate_library(CONTROLLER_LIBRARY).unwrap();
    let version = limbic_fmi::Version::Fmi3;
    let fmi3_fmu = limbic_harness::fmu_build::build_controller_fmu_for(
        version, &task, &library, &dir3, None, None,
    )
    .unwrap();
    let (unpacked2, unpacked3) = (
        fmi2_fmu.with_extension("unpacked"),
        fmi3_fmu.with_extension("unpacked"),
    );
    limbic_harness::master::unpack(&fmi2_fmu, &unpacked2).unwrap();
    limbic_harness::master::unpack(&fmi3_fmu, &unpacked3).unwrap();
    let include = root().join("include");
    let compile = |source: &str, bin: &Path, cpp: bool| {
        let mut cmd = Command::new(if cpp { "g++" } else { "gcc" });
        if cpp {
            cmd.args(["-std=c++17", "-x", "c++"]);
        } else {
            cmd.arg("-std=c99");
        }
        run(cmd
            .args(["-Wall", "-Wextra", "-Werror", "-O2", "-I"])
            .arg(&include)
            .arg(root().join(source))
            .arg("-o")
            .arg(bin)
            .args(["-ldl", "-lm"]));
    };
    let host2 = dir3.join("host2");
    let host3 = dir3.join("host3");
    let host3_cpp = dir3.join("host3_cpp");
    compile("examples/c_host/cartpole_host.c", &host2, false);
    compile("examples/c_host/cartpole_host3.c", &host3, false);
    compile("examples/c_host/cartpole_host3.c", &host3_cpp, true);
    let returns = |out: &str| -> Vec<String> {
        out.lines()
            .filter(|l| l.starts_with("episode "))
            .map(str::to_string)
            .collect()
    };
    let out2 = run(Command::new(&host2).arg(&unpacked2).args(["3", "30"]));
    let out3 = run(Command::new(&host3).arg(&unpacked3).args(["3", "30"]));
    assert_eq!(returns(&out3).len(), 3, "{out3}");
    assert_eq!(
        returns(&out3),
        returns(&out2),
        "FMI 3.0 host:\n{out3}\nFMI 2.0 host:\n{out2}"
    );
    assert!(
        out3.contains("restored instance decides identically"),
        "{out3}"
    );
    let out = run(Command::new("valgrind")
        .args([
            "--leak-check=full",
            "--errors-for-leak-kinds=definite,indirect",
            "--error-exitcode=9",
        ])
        .arg(&host3_cpp)
        .arg(&unpacked3)
        .args(["2", "10"]));
    assert!(out.contains("ERROR SUMMARY: 0 errors"), "{out}");
}

/// The threaded C host (examples/c_host/threads_host.c): one instance per thread, a seeded mix
/// of steps, FMU states, serialisation, resets, instance churn and hostile calls. Each worker's
/// checksum of statuses and outputs is the same alone and with the others running; helgrind
/// reports no data race with 4 threads; memcheck (the random call sequence, with the library
/// unloaded at the end) no error and no leak.
#[test]
fn the_threaded_c_host_agrees_with_itself_and_is_race_free_under_helgrind() {
    let (controller, _) = fmus(&small_task(), "hosts_threads");
    let dir = controller.with_extension("unpacked");
    limbic_harness::master::unpack(&controller, &dir).unwrap();
    let source = root().join("examples/c_host/threads_host.c");
    let include = root().join("include");
    let c_bin = dir.with_extension("threads_c99");
    let cpp_bin = dir.with_extension("threads_cpp17");
    let strict = ["-Wall", "-Wextra", "-Werror", "-O2", "-I"];
    run(Command::new("gcc")
        .arg("-std=c99")
        .args(strict)
        .arg(&include)
        .arg(&source)
        .arg("-o")
        .arg(&c_bin)
        .args(["-ldl", "-lm", "-lpthread"]));
    run(Command::new("g++")
        .args(["-std=c++17", "-x", "c++"])
        .args(strict)
        .arg(&include)
        .arg(&source)
        .arg("-o")
        .arg(&cpp_bin)
        .args(["-ldl", "-lpthread"]));
    let out = run(Command::new(&c_bin).arg(&dir).args(["8", "400"]));
    assert!(
        out.contains("all 8 workers agree with their single-threaded runs"),
        "{out}"
    );
    let out = run(Command::new("valgrind")
        .args(["--tool=helgrind", "--error-exitcode=9"])
        .arg(&cpp_bin)
        .arg(&dir)
        .args(["4", "100"]));
    assert!(out.contains("ERROR SUMMARY: 0 errors"), "{out}");
    assert!(out.contains("all 4 workers agree"), "{out}");
    // Every instance learning in a worker thread of its own, under the same mix of calls.
    let out = run(Command::new(&c_bin)
        .arg(&dir)
        .args(["4", "400", "background"]));
    assert!(
        out.contains("all 4 workers agree with their single-threaded runs"),
        "{out}"
    );
    let out = run(Command::new("valgrind")
        .args(["--tool=helgrind", "--error-exitcode=9"])
        .arg(&cpp_bin)
        .arg(&dir)
        .args(["3", "100", "background"]));
    assert!(out.contains("ERROR SUMMARY: 0 errors"), "{out}");
    assert!(out.contains("all 3 workers agree"), "{out}");
    let out = run(Command::new("valgrind")
        .args([
            "--leak-check=full",
            "--errors-for-leak-kinds=definite,indirect",
            "--error-exitcode=9",
        ])
        .arg(&c_bin)
        .arg(&dir)
        .args(["2", "300"]));
    assert!(out.contains("ERROR SUMMARY: 0 errors"), "{out}");
    assert!(out.contains("All heap blocks were freed"), "{out}");
}
