//! A seeded learning test on a cart-pole nobody tuned for: the `held_out` variant of the
//! cart-pole's `variants` figure (pole 0.45 m and 0.3 kg, cart 0.8 kg, cart damping 0.1), built
//! from the figure's own definition so that the test and the experiment cannot drift apart.

use limbic::agent::Method;
use limbic::task::TaskConfig;
use limbic_harness::jobs::experiment::figures::{figure_spec, task_with, FigureSpec};
use limbic_harness::jobs::run::{run, Backend, RunOptions};
use limbic_harness::plant::plant_for;
use limbic_harness::tasks;
use std::path::PathBuf;

/// The variant, with the figure's wiring `wiring` applied to its controller (None: the default).
fn held_out(wiring: Option<&str>) -> TaskConfig {
    let task = tasks::load("cartpole").unwrap();
    let FigureSpec::Variants {
        variants, wirings, ..
    } = figure_spec(&task, "variants").unwrap()
    else {
        panic!("the cart-pole's variants figure is a variants figure");
    };
    let v = variants.iter().find(|v| v.name == "held_out").unwrap();
    let task = task_with(&task, &v.set, &v.name).unwrap();
    match wiring {
        None => task,
        Some(name) => {
            let w = wirings.iter().find(|w| w.name == name).unwrap();
            task_with(&task, &w.set, name).unwrap()
        }
    }
}

/// First solved episode (1-based) of `method` on the variant, seed `seed`, in process.
fn first_solved(
    task: TaskConfig,
    method: Method,
    seed: u64,
    episodes: usize,
    name: &str,
) -> Option<usize> {
    let mut plant = plant_for(task).unwrap();
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let options = RunOptions {
        method,
        episodes,
        seed,
        quiet: false,
        stop_when_solved: true,
        plant_change: None,
        backend: Backend::InProcess,
    };
    let report = run(plant.as_mut(), &options, &out).unwrap();
    let first = report.first_solved_episode.map(|e| e + 1);
    println!("{name}: first solved episode {first:?}");
    first
}

/// Six-step MB on the variant. Measured with seed 0 (`limbic experiment --figure variants`,
/// 30 episodes): first solved at episode 5; the test allows twice that.
#[test]
fn mb_with_horizon_6_solves_the_held_out_variant_by_episode_10() {
    let first = first_solved(
        held_out(None),
        Method::Mb { horizon: 6 },
        0,
        10,
        "variant-mb6",
    );
    assert!(first.is_some_and(|e| e <= 10), "{first:?}");
}

/// limbic's emotion (the default configuration: warm probes of the value of deliberation, scale
/// 0.5) on the variant. Measured with seed 0 (numerics version 2): first solved at episode 8
/// (the former default without probes: 7; before the methods shared their warm-up, 17, seed 1:
/// 26, the failure issue 23 is about). The test allows 14, under twice 8.
#[test]
fn the_default_emotion_solves_the_held_out_variant_by_episode_14() {
    let first = first_solved(held_out(None), Method::Emotion, 0, 14, "variant-emotion");
    assert!(first.is_some_and(|e| e <= 14), "{first:?}");
}

/// The figure's `warm` wiring (issue 23's candidate: a warm probe of the value of deliberation
/// every 10 decisions, gain 10, floor 1, plans held 3) on the variant. Measured with seed 0
/// (numerics version 2): first solved at episode 6; the test allows twice that.
#[test]
fn the_warm_candidate_solves_the_held_out_variant_by_episode_12() {
    let task = held_out(Some("warm"));
    assert!(task.controller.emotion.deliberation_warm);
    let first = first_solved(task, Method::Emotion, 0, 12, "variant-warm");
    assert!(first.is_some_and(|e| e <= 12), "{first:?}");
}
