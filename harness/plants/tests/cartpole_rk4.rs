//! The RK4 cart-pole against closed forms: with no force and no friction it conserves the
//! mechanical energy of `cartpole_analytic::energy`; with friction the energy it loses equals
//! the work the friction does (power balance dE/dt = −b_c v² − b_p θ̇², integrated over the
//! path); at the rail's end the cart stops on the rail (the impact's momentum law is a unit test
//! of the module).

use limbic_plants::cartpole_analytic::energy;
use limbic_plants::{CartPoleRk4, PlantTask, Simulation};

fn task(plant: &str) -> PlantTask {
    task_at(0.05, plant)
}

fn task_at(control_dt: f64, plant: &str) -> PlantTask {
    let text = format!(
        r#"{{
        "name": "cartpole", "control_dt": {control_dt}, "episode_steps": 200,
        "observation": [
            {{ "name": "x", "description": "", "min": -3, "max": 3 }},
            {{ "name": "v", "description": "", "min": -20, "max": 20 }},
            {{ "name": "theta_dot", "description": "", "min": -80, "max": 80 }},
            {{ "name": "cos_theta", "description": "", "min": -1.01, "max": 1.01 }},
            {{ "name": "sin_theta", "description": "", "min": -1.01, "max": 1.01 }}
        ],
        "action": [{{ "name": "u", "description": "", "min": -1, "max": 1 }}],
        "plant": {{ "engine": "cartpole-rk4", "cart_mass": 0.5, "pole_mass": 0.5,
            "pole_length": 0.6, "gravity": 9.81, "force_scale": 10.0, "rail_limit": 2.0,
            "substeps": 20, "solver_iterations": 1,
            "initial_mean": [0.0, 0.0, 3.141592653589793, 0.0],
            "initial_std": [0.0, 0.0, 0.0, 0.0], {plant} }}
    }}"#
    );
    PlantTask::from_json(&text, "test").expect("a valid task")
}

#[test]
fn without_force_or_friction_the_energy_is_conserved() {
    let mut p = CartPoleRk4::new(task(r#""cart_damping": 0.0, "pole_damping": 0.0"#)).unwrap();
    p.set_state([0.0, 0.3, 2.0, 1.5]);
    let e0 = energy(p.params(), p.state());
    for _ in 0..40 {
        p.step(&[0.0]).unwrap();
        assert!(!p.touched_limit());
    }
    let e1 = energy(p.params(), p.state());
    assert!((e1 - e0).abs() < 1e-6 * e0.abs().max(1.0), "{e0} → {e1}");
}

#[test]
fn friction_takes_the_energy_its_work_says() {
    let (bc, bp) = (0.2, 0.01);
    let plant = format!(r#""cart_damping": {bc}, "pole_damping": {bp}"#);
    // A 1 ms control period, so that the work integral can be sampled finely.
    let dt = 0.001;
    let mut p = CartPoleRk4::new(task_at(dt, &plant)).unwrap();
    p.set_state([0.0, 0.5, 2.0, 2.0]);
    let e0 = energy(p.params(), p.state());
    let power = |s: [f64; 4]| bc * s[1] * s[1] + bp * s[3] * s[3];
    let mut work = 0.0;
    for _ in 0..1000 {
        let before = power(p.state());
        p.step(&[0.0]).unwrap();
        assert!(!p.touched_limit());
        work += 0.5 * (before + power(p.state())) * dt;
    }
    let lost = e0 - energy(p.params(), p.state());
    assert!(work > 0.05, "the friction does measurable work: {work}");
    assert!(
        (lost - work).abs() < 1e-4 * work,
        "lost {lost}, friction's work {work}"
    );
}

#[test]
fn at_the_rails_end_the_cart_stops_on_the_rail() {
    let mut p = CartPoleRk4::new(task(r#""cart_damping": 0.0, "pole_damping": 0.0"#)).unwrap();
    p.set_state([1.99, 3.0, 3.0, 0.0]);
    let mut touched = false;
    for _ in 0..4 {
        p.step(&[1.0]).unwrap();
        touched |= p.touched_limit();
        assert!(p.state()[0] <= 2.0);
    }
    assert!(touched);
    let [x, v, _, _] = p.state();
    assert_eq!(x, 2.0);
    assert!(v <= 0.0, "pushed into the stop it stays there: v = {v}");
}
