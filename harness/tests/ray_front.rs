//! The Ray front (`python/limbic_ray`) on a local Ray cluster started here on the loopback
//! address (2 CPUs, stopped at the end): a reduced figure (2 methods × 2 seeds × 3 episodes) run
//! as Ray tasks gives the same reports as `limbic experiment` alone, also when one run's process
//! is killed in the middle (its task is retried and the figure is complete); a Tune sweep of 2
//! values × 2 seeds writes its table. The binary reaches the workers through Ray's runtime
//! environment (`--ship-binary`).

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const LIMBIC: &str = env!("CARGO_BIN_EXE_limbic");

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// A local Ray head on a free loopback port, stopped when dropped.
struct Cluster {
    address: String,
    temp: PathBuf,
}

impl Cluster {
    fn start(name: &str) -> Cluster {
        let port = std::net::TcpListener::bind("127.0.0.1:0")
            .unwrap()
            .local_addr()
            .unwrap()
            .port();
        let temp = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("ray-{name}"));
        let _ = std::fs::remove_dir_all(&temp);
        std::fs::create_dir_all(&temp).unwrap();
        let status = Command::new("ray")
            .args([
                "start",
                "--head",
                "--node-ip-address",
                "127.0.0.1",
                "--port",
            ])
            .arg(port.to_string())
            .args([
                "--num-cpus",
                "2",
                "--include-dashboard",
                "false",
                "--disable-usage-stats",
            ])
            .arg(format!("--temp-dir={}", temp.display()))
            .stdout(Stdio::null())
            .status()
            .expect("the `ray` command (scripts/test.sh installs ray[tune] from PyPI)");
        assert!(status.success(), "ray start failed");
        Cluster {
            address: format!("127.0.0.1:{port}"),
            temp,
        }
    }
}

impl Drop for Cluster {
    /// Ends this cluster's processes only: each of them (GCS, raylet, agents, log monitor,
    /// workers) carries the cluster's temp folder in its command line, where `ray stop` would
    /// end every Ray cluster on the machine — a user's experiment too.
    fn drop(&mut self) {
        let ours = self.temp.to_string_lossy().to_string();
        let signal = |sig: &str| {
            Command::new("pkill")
                .args([sig, "-f", &ours])
                .status()
                .is_ok_and(|s| s.success())
        };
        signal("-TERM");
        let start = Instant::now();
        while start.elapsed() < Duration::from_secs(15) && signal("-0") {
            std::thread::sleep(Duration::from_millis(200));
        }
        signal("-KILL");
        let _ = std::fs::remove_dir_all(&self.temp);
    }
}

fn python(args: &[&str]) -> Command {
    let mut c = common::python3();
    c.args(["-m", "limbic_ray"])
        .args(args)
        .env("PYTHONPATH", repo().join("python"))
        .current_dir(env!("CARGO_TARGET_TMPDIR"));
    c
}

/// The reduced figure: Fig. 8's definition with two methods.
/// Two of the figure's methods; its wiring row (the paper's) stays, so a wiring's settings
/// travel with its runs.
const METHODS: &str =
    r#"experiments.figures.8.methods=[{"kind": "mb", "horizon": 0}, {"kind": "mb", "horizon": 2}]"#;
/// A quarter of the learning per episode (the front is under test, not the learning): each
/// run still lasts seconds, long enough to be killed in the middle.
const LIGHT_LEARNING: [&str; 4] = [
    "--set",
    "controller.model_steps_per_episode=100",
    "--set",
    "controller.actor_critic.updates_per_episode=100",
];
/// The paper's wiring only, of the figure's wirings.
const WIRINGS: &str = r#"experiments.figures.8.wirings=[{"name": "paper", "set": {"controller.emotion.variant": "paper"}}]"#;

/// A report without its wall-clock fields (the run's seconds, decision times, learning time),
/// which no two runs share.
fn deterministic(report: &Path) -> serde_json::Value {
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(report).unwrap()).unwrap();
    v.as_object_mut().unwrap().remove("seconds");
    for e in v["episodes"].as_array_mut().unwrap() {
        let e = e.as_object_mut().unwrap();
        for k in [
            "decision_us_median",
            "decision_us_p99",
            "decision_us_mean",
            "learning_seconds",
        ] {
            e.remove(k);
        }
    }
    v
}

/// The pids of `limbic run` processes whose arguments contain `needle`.
fn limbic_runs(needle: &str) -> Vec<u32> {
    let mut pids = Vec::new();
    for entry in std::fs::read_dir("/proc").unwrap().flatten() {
        let Ok(pid) = entry.file_name().to_string_lossy().parse::<u32>() else {
            continue;
        };
        let Ok(cmd) = std::fs::read(entry.path().join("cmdline")) else {
            continue;
        };
        let args: Vec<String> = cmd
            .split(|&b| b == 0)
            .map(|a| String::from_utf8_lossy(a).into_owned())
            .collect();
        if args.first().is_some_and(|a| a.ends_with("limbic"))
            && args.get(1).is_some_and(|a| a == "run")
            && args.iter().any(|a| a.contains(needle))
        {
            pids.push(pid);
        }
    }
    pids
}

/// One cluster for both checks.
#[test]
fn the_ray_front_runs_a_figure_and_a_sweep() {
    let cluster = Cluster::start("front");
    a_figure_on_ray_equals_the_one_made_alone_and_survives_a_killed_run(&cluster);
    a_tune_sweep_writes_its_table(&cluster);
}

fn a_figure_on_ray_equals_the_one_made_alone_and_survives_a_killed_run(cluster: &Cluster) {
    let tmp = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let (on_ray, alone) = (tmp.join("ray-figure"), tmp.join("alone-figure"));
    for d in [&on_ray, &alone] {
        let _ = std::fs::remove_dir_all(d);
    }
    let figure = [
        LIGHT_LEARNING[0],
        LIGHT_LEARNING[1],
        LIGHT_LEARNING[2],
        LIGHT_LEARNING[3],
        "--task",
        "cartpole",
        "--figure",
        "8",
        "--seeds",
        "2",
        "--episodes",
        "3",
        "--set",
        METHODS,
        "--set",
        WIRINGS,
    ];
    let child = python(&["figure"])
        .args(figure)
        .args([
            "--out",
            on_ray.to_str().unwrap(),
            "--address",
            &cluster.address,
        ])
        .args(["--limbic", LIMBIC, "--ship-binary"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Kill one run's process in the middle of its work, once. With the light learning a run
    // lasts about a second, so the kill follows the sighting at once: a longer wait let the
    // run finish first on a fast core, and there was nothing left to kill.
    let start = Instant::now();
    let mut killed = false;
    while !killed && start.elapsed() < Duration::from_secs(240) {
        if let Some(&pid) = limbic_runs("mb_h2_seed1").first() {
            std::thread::sleep(Duration::from_millis(100));
            killed = Command::new("kill")
                .args(["-9", &pid.to_string()])
                .status()
                .unwrap()
                .success();
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let output = child.wait_with_output().unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    println!("{stdout}\n{}", String::from_utf8_lossy(&output.stderr));
    assert!(output.status.success(), "limbic_ray figure failed");
    assert!(killed, "the run to kill never started");
    assert!(
        stdout.contains("mb H=2 seed 1 failed") && stdout.contains("retrying"),
        "the killed run was not reported and retried"
    );
    assert!(
        stdout.contains("[6/6]") && stdout.contains("left"),
        "progress lines"
    );
    for f in ["figure8.svg", "figure8.json", "figure8.md"] {
        assert!(on_ray.join(f).exists(), "{f}");
    }
    let status = Command::new(LIMBIC)
        .arg("experiment")
        .args(figure)
        .args(["--out", alone.to_str().unwrap()])
        .stdout(Stdio::null())
        .status()
        .unwrap();
    assert!(status.success());
    let paper = "wiring_paper/emotion_h0/seed1";
    let wired: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(on_ray.join(paper).join("report.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(
        wired["configuration"]["controller"]["emotion"]["variant"],
        "paper"
    );
    for run in [
        "mf_h0/seed0",
        "mf_h0/seed1",
        "mb_h2/seed0",
        "mb_h2/seed1",
        paper,
    ] {
        let (a, b) = (on_ray.join(run), alone.join(run));
        assert_eq!(
            deterministic(&a.join("report.json")),
            deterministic(&b.join("report.json")),
            "{run}: the Ray run differs from the one made alone"
        );
        assert_eq!(
            std::fs::read(a.join("last_episode.json")).unwrap(),
            std::fs::read(b.join("last_episode.json")).unwrap(),
            "{run}: trajectories differ"
        );
    }
    // The plan now says every run is done: a second call runs nothing.
    let plan = Command::new(LIMBIC)
        .arg("experiment")
        .args(figure)
        .args(["--out", on_ray.to_str().unwrap(), "--plan", "--json"])
        .output()
        .unwrap();
    let plan: serde_json::Value = serde_json::from_slice(&plan.stdout).unwrap();
    assert_eq!(plan.as_array().unwrap().len(), 6);
    assert!(plan.as_array().unwrap().iter().all(|r| r["done"] == true));
}

fn a_tune_sweep_writes_its_table(cluster: &Cluster) {
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("ray-tune");
    let _ = std::fs::remove_dir_all(&out);
    let output = python(&["tune"])
        .args(["--task", "cartpole", "--method", "mb", "--horizon", "2"])
        .args(LIGHT_LEARNING)
        .args([
            "--param",
            "controller.ilqr.max_iterations=1,2",
            "--seeds",
            "2",
            "--episodes",
            "3",
        ])
        .args([
            "--out",
            out.to_str().unwrap(),
            "--address",
            &cluster.address,
        ])
        .args(["--limbic", LIMBIC])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    println!("{stdout}\n{}", String::from_utf8_lossy(&output.stderr));
    assert!(output.status.success(), "limbic_ray tune failed");
    let table = std::fs::read_to_string(out.join("tune.md")).unwrap();
    assert!(table.contains("| controller.ilqr.max_iterations=1 |"));
    assert!(table.contains("| controller.ilqr.max_iterations=2 |"));
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("tune.json")).unwrap()).unwrap();
    assert_eq!(report["failed_trials"], 0);
    for point in report["points"].as_array().unwrap() {
        assert_eq!(point["seeds"].as_array().unwrap().len(), 2);
        assert!(point["mean_return_last10"].as_f64().unwrap().is_finite());
    }
    assert!(out.join("tune.svg").exists());
    // Every trial's run folder, and its metric is the report's own.
    let r: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(
            out.join("runs/controller.ilqr.max_iterations=2/seed1/report.json"),
        )
        .unwrap(),
    )
    .unwrap();
    let returns: Vec<f64> = r["episodes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["return"].as_f64().unwrap())
        .collect();
    let want = returns.iter().sum::<f64>() / returns.len() as f64; // 3 episodes: all of them
    let got = report["points"][1]["per_seed"]["1"]["mean_return_last10"]
        .as_f64()
        .unwrap();
    assert!((got - want).abs() < 1e-9, "{got} vs {want}");
}
