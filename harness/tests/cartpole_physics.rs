//! The rapier cart-pole against the analytic equations of motion (RK4 at a small step), the
//! rail bound, and the plant's contract (seeded resets, clamped actions, refused NaN).

use limbic_harness::plant::{cartpole_analytic, CartPole, Plant, PlantError};
use limbic_harness::tasks;

fn plant() -> CartPole {
    CartPole::new(tasks::load("cartpole").unwrap()).unwrap()
}

/// Tolerance of the comparison after 1 s (20 control steps of 20 rapier steps at 2.5 ms).
/// rapier integrates semi-implicitly at first order, so its error shrinks with the step:
/// the test below also checks that.
const TOL_POSITION: f64 = 0.01; // m and rad; measured worst 0.0048 at the default 2.5 ms step
const TOL_VELOCITY: f64 = 0.04; // m/s and rad/s; measured worst 0.020

fn error_after_one_second(p: &mut CartPole, start: [f64; 4], u: f64) -> [f64; 4] {
    p.set_state(start);
    let steps = (1.0 / p.task().control_dt).round() as usize;
    for _ in 0..steps {
        p.step(&[u]).unwrap();
    }
    let sim = p.state();
    let force = u * p.params().force_scale;
    let reference = cartpole_analytic::integrate(p.params(), start, force, 1.0, 1e-4);
    let mut err = [0.0; 4];
    for i in 0..4 {
        err[i] = (sim[i] - reference[i]).abs();
    }
    // Compare angles modulo 2π.
    let d = (sim[2] - reference[2]).rem_euclid(std::f64::consts::TAU);
    err[2] = d.min(std::f64::consts::TAU - d);
    err
}

/// Initial states and constant actions that keep the cart well inside the rail for 1 s
/// (the analytic model has no rail; full force would reach it in about half a second).
const STARTS: [([f64; 4], f64); 5] = [
    ([0.0, 0.0, 3.0, 0.0], 0.0),      // near hanging, free swing
    ([0.0, 0.0, 0.3, 0.0], 0.0),      // falling from near upright through the bottom
    ([0.1, 0.2, 1.5, -2.0], 0.1),     // pushed while swinging
    ([-0.2, -0.3, -2.5, 4.0], -0.05), // fast swing, pushed the other way
    ([0.0, 0.5, 3.1, 1.0], -0.15),
];

#[test]
fn rapier_agrees_with_the_analytic_equations_over_one_second() {
    let mut p = plant();
    for (start, u) in STARTS {
        let e = error_after_one_second(&mut p, start, u);
        assert!(
            e[0] < TOL_POSITION && e[2] < TOL_POSITION,
            "positions {start:?} u={u}: {e:?}"
        );
        assert!(
            e[1] < TOL_VELOCITY && e[3] < TOL_VELOCITY,
            "velocities {start:?} u={u}: {e:?}"
        );
    }
}

fn with_substeps(substeps: usize) -> CartPole {
    let mut task = tasks::load("cartpole").unwrap();
    task.plant["substeps"] = serde_json::json!(substeps);
    CartPole::new(task).unwrap()
}

fn worst_error(p: &mut CartPole) -> [f64; 4] {
    let mut worst = [0.0f64; 4];
    for (start, u) in STARTS {
        let e = error_after_one_second(p, start, u);
        for i in 0..4 {
            worst[i] = worst[i].max(e[i]);
        }
    }
    worst
}

#[test]
fn the_error_is_first_order_in_the_physics_step() {
    // Measured: worst errors halve with each halving of the step (semi-implicit Euler). A
    // modelling error (wrong inertia, lagging velocities, damping left on) would not shrink.
    let coarse = worst_error(&mut with_substeps(10));
    let fine = worst_error(&mut with_substeps(40));
    for i in 0..4 {
        let ratio = fine[i] / coarse[i];
        assert!(
            (0.2..0.3).contains(&ratio),
            "component {i}: {coarse:?} -> {fine:?}"
        );
    }
}

#[test]
fn the_rail_bound_holds_under_full_force() {
    let mut p = plant();
    let limit = p.params().rail_limit;
    for u in [1.0, -1.0] {
        p.set_state([0.0, 0.0, 3.0, 0.0]);
        let mut reached = 0.0f64;
        for _ in 0..100 {
            p.step(&[u]).unwrap();
            let x = p.state()[0];
            assert!(x.abs() <= limit + 1e-3, "x = {x} beyond the rail");
            reached = reached.max(x.abs());
        }
        assert!(
            reached > 0.99 * limit,
            "the cart should reach the end of the rail: {reached}"
        );
    }
}

#[test]
fn resets_are_seeded_and_start_hanging_down() {
    let mut p = plant();
    let mut a = [0.0; 5];
    let mut b = [0.0; 5];
    p.reset(3);
    p.observe(&mut a);
    p.reset(3);
    p.observe(&mut b);
    assert_eq!(a, b);
    p.reset(4);
    p.observe(&mut b);
    assert_ne!(a, b);
    assert!(a[3] < -0.99, "cos θ = {} should be near −1 (hanging)", a[3]);
    assert!(p.reward(&a, &[0.0]) < -3.9);
}

#[test]
fn actions_are_clamped_and_bad_actions_refused() {
    let mut p = plant();
    let run = |p: &mut CartPole, u: f64| {
        p.set_state([0.0, 0.0, 3.0, 0.0]);
        for _ in 0..5 {
            p.step(&[u]).unwrap();
        }
        p.state()
    };
    assert_eq!(run(&mut p, 7.0), run(&mut p, 1.0));
    assert!(matches!(
        p.step(&[f64::NAN]),
        Err(PlantError::NonFiniteAction { index: 0, .. })
    ));
    assert!(matches!(
        p.step(&[0.0, 1.0]),
        Err(PlantError::ActionSize {
            expected: 1,
            got: 2
        })
    ));
}
