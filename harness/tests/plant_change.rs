//! The change experiment's plants: a reconfigured plant really changes (the cart-pole's longer
//! pole swings slower, the Jaco arm sags under a payload its gravity compensation does not know
//! of), the payload's mass properties follow the parallel-axis theorem, and a change experiment
//! runs end to end and reports the episodes after the change.

use limbic_harness::jobs::experiment::{run_figure, FigureOutcome};
use limbic_harness::plant::jaco::{bullet::with_point_mass, JacoArm, JOINTS};
use limbic_harness::plant::{CartPole, Plant};
use limbic_harness::tasks;
use nalgebra::Vector3;

fn patch(v: serde_json::Value) -> serde_json::Map<String, serde_json::Value> {
    v.as_object().unwrap().clone()
}

/// Seconds until the freely swinging pole, released 0.3 rad from hanging, first passes the
/// bottom (about a quarter period; sin θ's zero crossing, interpolated between steps).
fn quarter_period(plant: &mut CartPole) -> f64 {
    plant.reset(1);
    let mut obs = vec![0.0; 5];
    plant.observe(&mut obs);
    let dt = plant.task().control_dt;
    // Zero force: the pole swings about the hanging position.
    let mut last = obs[4];
    for k in 1..200 {
        plant.step(&[0.0]).unwrap();
        plant.observe(&mut obs);
        let s = obs[4];
        if last.signum() != s.signum() {
            return dt * ((k - 1) as f64 + last / (last - s));
        }
        last = s;
    }
    f64::NAN
}

#[test]
fn a_longer_heavier_pole_swings_slower_and_the_change_is_refused_for_unknown_fields() {
    let task = tasks::load("cartpole").unwrap();
    let mut plant = CartPole::new(task).unwrap();
    // Release from 0.3 rad off hanging: set the initial state through the mean.
    let release = patch(
        serde_json::json!({ "initial_mean": [0.0, 0.0, 2.84, 0.0], "initial_std": [0.0, 0.0, 0.0, 0.0] }),
    );
    plant.reconfigure(&release).unwrap();
    let short = quarter_period(&mut plant);
    plant
        .reconfigure(&patch(
            serde_json::json!({ "pole_length": 0.9, "pole_mass": 0.8 }),
        ))
        .unwrap();
    let long = quarter_period(&mut plant);
    println!("quarter period 0.6 m: {short:.3} s, 0.9 m: {long:.3} s");
    // A pendulum's period grows with the square root of its length; the free cart recoils,
    // which shortens both (measured: 0.255 s and 0.292 s).
    assert!(long > short * 1.1, "{short} → {long}");
    let e = plant
        .reconfigure(&patch(serde_json::json!({ "pole_colour": 1 })))
        .unwrap_err();
    assert!(e.to_string().contains("pole_colour"), "{e}");
}

#[test]
fn a_payload_makes_the_compensated_arm_sag() {
    let drift = |payload: f64| {
        let mut arm = JacoArm::new(tasks::load("jaco").unwrap()).unwrap();
        arm.reconfigure(&patch(serde_json::json!({ "payload": payload })))
            .unwrap();
        arm.reset(4);
        let p0 = Vector3::from(arm.reading().end_effector);
        for _ in 0..arm.task().episode_steps {
            arm.step(&[0.0; JOINTS]).unwrap();
        }
        (Vector3::from(arm.reading().end_effector) - p0).norm()
    };
    let (none, loaded) = (drift(0.0), drift(0.5));
    println!("end-effector drift over an episode with zero commands: {none:.2e} m without, {loaded:.3} m with 0.5 kg");
    assert!(none < 1e-6);
    assert!(loaded > 0.01, "the payload is felt: {loaded} m");
}

#[test]
fn a_point_mass_combines_by_the_parallel_axis_theorem() {
    let (m, c, i) = (0.7, [0.0, 0.0, 0.08], [0.004, 0.004, 0.001]);
    let t = Vector3::new(0.0, 0.0, 0.16);
    let (total, centre, moments) = with_point_mass(m, c, i, 0.5, t);
    assert!((total - 1.2).abs() < 1e-15);
    // The centre on the segment, at the mass-weighted mean.
    assert!((centre[2] - (0.7 * 0.08 + 0.5 * 0.16) / 1.2).abs() < 1e-15);
    // Along the z axis the masses sit on the axis: I_zz unchanged; about x and y each mass
    // adds m d² with d its distance from the new centre along z.
    assert!((moments[2] - 0.001).abs() < 1e-15);
    let d1 = 0.08 - centre[2];
    let d2 = 0.16 - centre[2];
    let want = 0.004 + 0.7 * d1 * d1 + 0.5 * d2 * d2;
    assert!((moments[0] - want).abs() < 1e-15 && (moments[1] - want).abs() < 1e-15);
}

#[test]
fn a_short_change_experiment_runs_and_reports_the_episodes_after_the_change() {
    // The small networks and short episodes of the FMU tests, the change at episode 3 of 4.
    let mut task = tasks::load("cartpole").unwrap();
    task.experiments["run"]["solved"]["upright"]["consecutive_steps"] = serde_json::json!(20);
    task.dynamics.hidden = vec![24, 24];
    task.controller.actor_critic.hidden = vec![16, 16];
    task.controller.actor_critic.updates_per_episode = 20;
    task.controller.model_steps_per_episode = 20;
    task.episode_steps = 30;
    task.experiments["figures"]["change"]["at_episode"] = serde_json::json!(3);
    let out = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("change_experiment");
    let _ = std::fs::remove_dir_all(&out);
    let FigureOutcome::Change(r) = run_figure(&task, "change", 2, 4, 2, &out).unwrap() else {
        panic!("not a change figure");
    };
    assert_eq!(
        (r.change_episode, r.seeds, r.episodes, r.methods.len()),
        (3, 2, 4, 8)
    );
    // Five methods, then the paper's, the former default's (without probes) and the warm_gate
    // wiring as rows of their own, their runs in their own folders.
    assert_eq!(r.methods[5].method, "emotion-modulated (paper wiring)");
    assert_eq!(
        r.methods[6].method,
        "emotion-modulated (limbic_no_probe wiring)"
    );
    assert_eq!(r.methods[7].method, "emotion-modulated (warm_gate wiring)");
    let wired: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("wiring_paper/emotion_h0_change/seed1/report.json"))
            .unwrap(),
    )
    .unwrap();
    assert_eq!(
        wired["configuration"]["controller"]["emotion"]["variant"],
        "paper"
    );
    for m in &r.methods {
        assert_eq!(m.return_mean.len(), 4);
        assert_eq!(m.resolve_after.len(), 2);
        assert!(m.horizon_before.is_finite() && m.horizon_after.is_finite());
    }
    for f in ["change.svg", "change.json", "change.md", "change.data.json"] {
        assert!(out.join(f).exists(), "{f}");
    }
    // The data file alone recomputes the table (`limbic experiment --summarise`).
    use limbic_harness::jobs::experiment::{data, recompute};
    let d = data::read(&out.join("change.data.json")).unwrap();
    assert_eq!(
        recompute::table(&recompute::summarise(&d).unwrap()),
        std::fs::read_to_string(out.join("change.md")).unwrap()
    );
    assert_eq!(d.groups[0].rows.len(), 8);
    assert_eq!(
        d.groups[0].rows[5].set["controller.emotion.variant"], "paper",
        "a wiring's row records its settings"
    );
    assert!(
        d.groups[0].rows[0].runs[0].configuration.is_null(),
        "stored once"
    );
    // The runs record the change and live apart from unchanged runs.
    let report: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("mb_h6_change/seed0/report.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(report["configuration"]["plant_change"]["episode"], 3);
    assert_eq!(
        report["configuration"]["plant_change"]["plant"]["pole_length"],
        0.9
    );
    // A second call reuses every run.
    let t = std::time::Instant::now();
    run_figure(&task, "change", 2, 4, 2, &out).unwrap();
    assert!(t.elapsed().as_secs_f64() < 2.0, "runs were not reused");
    // A report written before a setting existed (here: without `action_delay`, whose default
    // is the task's) is still a match; one with another value of it is not.
    let path = out.join("mb_h6_change/seed0/report.json");
    let mut r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    r["configuration"]["controller"]
        .as_object_mut()
        .unwrap()
        .remove("action_delay");
    std::fs::write(&path, serde_json::to_string(&r).unwrap()).unwrap();
    let plan = limbic_harness::jobs::experiment::plan(&task, "change", 2, 4, &out).unwrap();
    assert!(
        plan.iter().all(|p| p.done),
        "a missing default-valued setting still matches"
    );
    r["configuration"]["controller"]["action_delay"] = serde_json::json!(1);
    std::fs::write(&path, serde_json::to_string(&r).unwrap()).unwrap();
    let plan = limbic_harness::jobs::experiment::plan(&task, "change", 2, 4, &out).unwrap();
    assert_eq!(
        plan.iter().filter(|p| !p.done).count(),
        1,
        "another setting does not"
    );
    // Nor does a run made by other numerics (or by code older than the version stamp).
    r["configuration"]["controller"]
        .as_object_mut()
        .unwrap()
        .remove("action_delay");
    r["made_by"]["numerics"] = serde_json::json!(limbic::NUMERICS_VERSION + 1);
    std::fs::write(&path, serde_json::to_string(&r).unwrap()).unwrap();
    let plan = limbic_harness::jobs::experiment::plan(&task, "change", 2, 4, &out).unwrap();
    assert_eq!(plan.iter().filter(|p| !p.done).count(), 1, "other numerics");
    // Nor one made on another class of machine (other f64 bits).
    r["made_by"]["numerics"] = serde_json::json!(limbic::NUMERICS_VERSION);
    r["made_by"]["machine"] = serde_json::json!("another class");
    std::fs::write(&path, serde_json::to_string(&r).unwrap()).unwrap();
    let plan = limbic_harness::jobs::experiment::plan(&task, "change", 2, 4, &out).unwrap();
    assert_eq!(
        plan.iter().filter(|p| !p.done).count(),
        1,
        "another machine"
    );
    r.as_object_mut().unwrap().remove("made_by");
    std::fs::write(&path, serde_json::to_string(&r).unwrap()).unwrap();
    let plan = limbic_harness::jobs::experiment::plan(&task, "change", 2, 4, &out).unwrap();
    assert_eq!(
        plan.iter().filter(|p| !p.done).count(),
        1,
        "no version stamp"
    );
    assert_eq!(
        plan.iter().find(|p| !p.done).unwrap().dir,
        out.join("mb_h6_change/seed0")
    );
}
