//! Bad configuration files are rejected with an error that names the file and the field,
//! both through the library and through the `limbic` command.

use limbic_harness::cli::plant_for;
use limbic_harness::tasks;
use serde_json::Value;
use std::path::PathBuf;

fn default_task() -> Value {
    serde_json::from_str(include_str!("../../models/cartpole.json")).unwrap()
}

fn write_task(name: &str, v: &Value) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("limbic-config-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, serde_json::to_string_pretty(v).unwrap()).unwrap();
    path
}

/// Load the task and build its plant (which checks the `plant` section); return the error.
fn error_for(name: &str, v: &Value) -> (String, String) {
    let path = write_task(name, v);
    let file = path.display().to_string();
    let msg = match tasks::load(&file) {
        Err(e) => e.to_string(),
        Ok(task) => match plant_for(task) {
            Err(e) => e.to_string(),
            Ok(_) => panic!("{name} was accepted"),
        },
    };
    (file, msg)
}

fn assert_names(name: &str, v: Value, field: &str) {
    let (file, msg) = error_for(name, &v);
    assert!(
        msg.contains(&file),
        "{name}: message does not name the file: {msg}"
    );
    assert!(
        msg.contains(field),
        "{name}: message does not name `{field}`: {msg}"
    );
}

#[test]
fn the_default_task_loads() {
    let task = tasks::load("cartpole").unwrap();
    plant_for(task).unwrap();
}

#[test]
fn missing_fields_are_named() {
    let mut v = default_task();
    v["reward"].as_object_mut().unwrap().remove("r_diag");
    assert_names("missing_reward.json", v, "reward");
    let mut v = default_task();
    v["plant"].as_object_mut().unwrap().remove("pole_mass");
    assert_names("missing_plant.json", v, "pole_mass");
}

#[test]
fn unknown_fields_are_named() {
    let mut v = default_task();
    v["dynamics"]["training"]["learning_rat"] = 0.1.into();
    assert_names("unknown_dynamics.json", v, "learning_rat");
    let mut v = default_task();
    v["plant"]["frobnicate"] = 1.into();
    assert_names("unknown_plant.json", v, "frobnicate");
    let mut v = default_task();
    v["experiments"]["fit"]["random_policy"]["corelation"] = 0.3.into();
    let path = write_task("unknown_fit.json", &v);
    let task = tasks::load(&path.display().to_string()).unwrap();
    let e = limbic_harness::jobs::fit::FitSettings::from_task(&task)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("corelation") && e.contains(&path.display().to_string()),
        "{e}"
    );
}

#[test]
fn out_of_range_values_are_named() {
    let cases: [(&str, &[&str], Value, &str); 6] = [
        (
            "lr.json",
            &["dynamics", "training", "learning_rate"],
            (-1.0).into(),
            "dynamics.training.learning_rate",
        ),
        (
            "members.json",
            &["dynamics", "members"],
            0.into(),
            "dynamics.members",
        ),
        (
            "mass.json",
            &["plant", "pole_mass"],
            0.0.into(),
            "plant.pole_mass",
        ),
        (
            "substeps.json",
            &["plant", "substeps"],
            0.into(),
            "plant.substeps",
        ),
        ("dt.json", &["control_dt"], (-0.05).into(), "control_dt"),
        (
            "q.json",
            &["reward", "q_diag"],
            serde_json::json!([0, 0, 0, -1, 0]),
            "reward.q_diag[3]",
        ),
    ];
    for (name, path, value, field) in cases {
        let mut v = default_task();
        let mut slot = &mut v;
        for key in path {
            slot = &mut slot[*key];
        }
        *slot = value;
        assert_names(name, v, field);
    }
}

#[test]
fn wrong_lengths_and_types_are_named() {
    let mut v = default_task();
    v["reward"]["goal"] = serde_json::json!([0, 0, 1]);
    assert_names("goal_len.json", v, "reward.goal");
    let mut v = default_task();
    v["dynamics"]["hidden"] = "200".into();
    assert_names("hidden_type.json", v, "dynamics.hidden");
}

#[test]
fn the_command_line_reports_the_file_and_field_and_fails() {
    let mut v = default_task();
    v["plant"]["rail_limit"] = (-1.0).into();
    let path = write_task("cli.json", &v);
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_limbic"))
        .args([
            "fit",
            "--task",
            path.to_str().unwrap(),
            "--episodes",
            "2",
            "--out",
        ])
        .arg(std::env::temp_dir().join("limbic-cli-never-written"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(path.to_str().unwrap()) && err.contains("plant.rail_limit"),
        "{err}"
    );
}
