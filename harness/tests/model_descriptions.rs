//! Honest model descriptions: each FMU says what it does — one step size (and refuses others),
//! a default experiment of one episode, start values that are the values after initialisation
//! (or `calculated`), steps that must continue each other — and its variables have unique
//! value references and names; each FMU has its own documentation page.

mod common;

use common::*;
use limbic_fmi::description::check_variables;
use limbic_fmi::{Causality, VarType, Variability, Variable};
use limbic_harness::fmu_build::{build_plant_fmu, locate_library, PLANT_LIBRARY};
use limbic_harness::master::{archive, Fmi2Library, Slave};
use std::path::PathBuf;
use std::sync::Arc;

fn attribute(xml: &str, element: &str, name: &str) -> String {
    let start = xml.find(&format!("<{element} ")).expect(element);
    let tag = &xml[start..start + xml[start..].find('>').unwrap()];
    let key = format!(" {name}=\"");
    let at = tag
        .find(&key)
        .unwrap_or_else(|| panic!("{element} has no {name}"))
        + key.len();
    tag[at..at + tag[at..].find('"').unwrap()].to_string()
}

fn plant(name: &str) -> (limbic_harness::master::UnpackedFmu, String) {
    let task = small_task();
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    let fmu = build_plant_fmu(&task, &locate_library(PLANT_LIBRARY).unwrap(), &dir).unwrap();
    archive::unpack(&fmu, &dir.join("unpacked")).unwrap();
    let xml = std::fs::read_to_string(dir.join("unpacked/modelDescription.xml")).unwrap();
    (archive::read_unpacked(&dir.join("unpacked")).unwrap(), xml)
}

#[test]
fn both_descriptions_state_their_sample_period_and_an_episode_long_default_experiment() {
    let task = small_task();
    let ctrl = unpacked(&task, "descriptions_controller");
    let ctrl_xml = std::fs::read_to_string(ctrl.dir.join("modelDescription.xml")).unwrap();
    let (plant_fmu, plant_xml) = plant("descriptions_plant_a");
    for xml in [&ctrl_xml, &plant_xml] {
        // Sample and hold: every divisor of the period, of varying sizes.
        assert_eq!(
            attribute(
                xml,
                "CoSimulation",
                "canHandleVariableCommunicationStepSize"
            ),
            "true"
        );
        assert_eq!(attribute(xml, "DefaultExperiment", "startTime"), "0");
        let stop: f64 = attribute(xml, "DefaultExperiment", "stopTime")
            .parse()
            .unwrap();
        assert!((stop - task.episode_steps as f64 * task.control_dt).abs() < 1e-12);
        let step: f64 = attribute(xml, "DefaultExperiment", "stepSize")
            .parse()
            .unwrap();
        assert_eq!(step, task.control_dt);
    }
    // Each FMU its own page.
    let doc =
        |d: &std::path::Path| std::fs::read_to_string(d.join("documentation/index.html")).unwrap();
    assert!(doc(&ctrl.dir).contains("the limbic controller"));
    assert!(doc(&plant_fmu.dir).contains("rapier cart-pole plant"));
    for d in [&ctrl.dir, &plant_fmu.dir] {
        assert!(
            doc(d).contains("h = T/n"),
            "the page says which steps are accepted"
        );
    }
}

#[test]
fn values_after_initialisation_are_the_declared_start_values_or_calculated() {
    let task = small_task();
    let ctrl = unpacked(&task, "descriptions_values");
    let lib = library(&ctrl);
    let mut s = slave(&lib, &ctrl);
    s.initialize(0.0).unwrap();
    for var in &ctrl.description.variables {
        if var.causality != "output" {
            continue;
        }
        let start = var
            .start
            .as_deref()
            .expect("every controller output has a start value");
        match var.ty.as_str() {
            "Real" => {
                let mut x = [f64::NAN];
                s.get_real(&[var.value_reference], &mut x).unwrap();
                assert_eq!(x[0], start.parse::<f64>().unwrap(), "{}", var.name);
            }
            "Integer" => {
                let mut x = [i32::MIN];
                s.get_integer(&[var.value_reference], &mut x).unwrap();
                assert_eq!(x[0], start.parse::<i32>().unwrap(), "{}", var.name);
            }
            _ => {}
        }
    }
    // The plant: its observation is calculated at initialisation — the first episode's seeded
    // state — and a reset step before any integration keeps it.
    let (plant, xml) = plant("descriptions_plant_b");
    assert!(xml.contains(r#"name="observation.cos_theta" valueReference="3" causality="output" variability="discrete" initial="calculated""#));
    assert!(xml.contains("<InitialUnknowns>"));
    let open = |fmu: &limbic_harness::master::UnpackedFmu| {
        let lib = Arc::new(Fmi2Library::open(&fmu.library_path()).unwrap());
        Slave::instantiate(
            lib,
            "plant",
            &fmu.description.guid,
            Some(&fmu.resource_uri()),
            false,
            false,
        )
        .unwrap()
    };
    let mut p = open(&plant);
    p.set_integer(&[limbic_harness::plant_fmu::SEED], &[3])
        .unwrap();
    p.initialize(0.0).unwrap();
    let mut first = [0.0; 5];
    p.get_real(&[0, 1, 2, 3, 4], &mut first).unwrap();
    assert!(
        first[3] < -0.99,
        "hanging after initialisation: cos θ = {}",
        first[3]
    );
    let mut expected = vec![0.0; 5];
    let mut cp = limbic_harness::plant::CartPole::new(task.clone()).unwrap();
    use limbic_harness::plant::Plant;
    cp.reset(limbic_harness::plant_fmu::episode_seeds(3).next_u64());
    cp.observe(&mut expected);
    assert_eq!(first.to_vec(), expected, "the first episode's seeded state");
    p.set_boolean(&[limbic_harness::plant_fmu::RESET], &[true])
        .unwrap();
    p.do_step(0.0, task.control_dt).unwrap();
    let mut after = [0.0; 5];
    p.get_real(&[0, 1, 2, 3, 4], &mut after).unwrap();
    assert_eq!(
        after, first,
        "a reset before any step keeps the drawn state"
    );
}

#[test]
fn other_step_sizes_and_discontinuous_steps_are_refused() {
    let task = small_task();
    let ctrl = unpacked(&task, "descriptions_steps");
    let lib = library(&ctrl);
    let mut s = slave(&lib, &ctrl);
    s.initialize(0.0).unwrap();
    s.set_real(&[0, 1, 2, 3, 4], &HANGING).unwrap();
    for (bad, why) in [
        (0.1, "does not divide the period"),
        (0.02, "does not divide the period"),
        (0.03, "does not divide the period"),
    ] {
        s.clear_log();
        let e = s.do_step(0.0, bad).unwrap_err().to_string();
        assert!(
            s.log().iter().any(|l| l.message.contains(why)
                && l.message
                    .contains("h = 0.05/n: 0.05, 0.025, 0.0125, 0.01, 0.005")),
            "{bad}: {e}: {:?}",
            s.log()
        );
        s.reset().unwrap();
        s.initialize(0.0).unwrap();
        s.set_real(&[0, 1, 2, 3, 4], &HANGING).unwrap();
    }
    // A divisor that would cross a control instant.
    s.do_step(0.0, 0.025).unwrap();
    s.clear_log();
    assert!(s.do_step(0.025, 0.05).is_err());
    assert!(s
        .log()
        .iter()
        .any(|l| l.message.contains("cross the control instant")));
    s.reset().unwrap();
    s.initialize(0.0).unwrap();
    s.set_real(&[0, 1, 2, 3, 4], &HANGING).unwrap();
    s.do_step(0.0, 0.05).unwrap();
    s.do_step(0.05, 0.05).unwrap();
    // A gap, then an overlap.
    assert!(s.do_step(0.2, 0.05).is_err());
    assert!(s
        .log()
        .iter()
        .any(|l| l.message.contains("does not continue the last step")));
    s.reset().unwrap();
    s.initialize(0.0).unwrap();
    s.do_step(0.0, 0.05).unwrap();
    assert!(s.do_step(0.0, 0.05).is_err(), "the same step twice");
    s.reset().unwrap();
    s.initialize(0.0).unwrap();
    // Rounding in the master's arithmetic is not a gap.
    let mut t = 0.0;
    for _ in 0..100 {
        s.do_step(t, 0.05).unwrap();
        t = (t + 0.05) * (1.0 + 1e-15);
    }
}

#[test]
fn shared_value_references_and_names_are_caught() {
    use Causality::*;
    let a = Variable::new("a", 7, VarType::Real, (Output, Variability::Discrete), "");
    let b = Variable::new("b", 7, VarType::Real, (Input, Variability::Continuous), "");
    let c = Variable::new("c", 7, VarType::Integer, (Input, Variability::Discrete), "");
    assert!(
        check_variables(&[a.clone(), c.clone()]).is_ok(),
        "types have their own references"
    );
    let e = check_variables(&[a.clone(), b]).unwrap_err();
    assert!(e.contains("share the Real value reference 7"), "{e}");
    let d = Variable::new("a", 8, VarType::Real, (Output, Variability::Discrete), "");
    assert!(check_variables(&[a, d])
        .unwrap_err()
        .contains("two variables are named a"));
    // Every shipped table passes.
    let task = small_task();
    check_variables(&limbic_controller_fmu::variables::controller_variables(
        &task,
    ))
    .unwrap();
    check_variables(&limbic_harness::plant_fmu::plant_variables(&task)).unwrap();
    let jaco = limbic_harness::tasks::load("jaco").unwrap();
    check_variables(&limbic_controller_fmu::variables::controller_variables(
        &jaco,
    ))
    .unwrap();
}

#[test]
fn value_references_follow_the_task_dimensions_and_never_collide() {
    use limbic_controller_fmu::variables::{controller_variables, Layout, FIXED_BASE, REWARD_OUT};
    // Before the layout followed the dimensions, the 101st observation took the reward's
    // reference: a task with 300 observations and 3 actions has unique references now.
    let mut task = small_task();
    let first_obs = task.observation[0].clone();
    task.observation = (0..300)
        .map(|i| {
            let mut o = first_obs.clone();
            o.name = format!("o{i}");
            o
        })
        .collect();
    let first_action = task.action[0].clone();
    task.action = (0..3)
        .map(|j| {
            let mut a = first_action.clone();
            a.name = format!("a{j}");
            a
        })
        .collect();
    let vars = controller_variables(&task);
    check_variables(&vars).unwrap();
    let vr = |name: &str| {
        vars.iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("{name}"))
            .value_reference
    };
    let layout = Layout::of(&task);
    assert_eq!(vr("observation.o299"), 299);
    assert_eq!(vr("reward"), 300);
    assert_eq!(vr("action.a0"), layout.action(0));
    assert_eq!(vr("action.a2"), 303);
    assert_eq!(vr("reward_last"), REWARD_OUT);
    assert!(vars
        .iter()
        .filter(|v| !v.name.starts_with("observation.") && !v.name.starts_with("action."))
        .filter(|v| v.name != "reward")
        .all(|v| v.value_reference >= FIXED_BASE));
    let plant = limbic_harness::plant_fmu::plant_variables(&task);
    check_variables(&plant).unwrap();
}
