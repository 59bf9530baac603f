//! The Bullet Jaco arm (through the C++ shim) against the arm's DH kinematics and statics
//! computed independently in Rust from the model file, its joint limits, a reference PD
//! controller, and the plant's contract (21 observations, seeded bit-identical runs).

use limbic::Rng;
use limbic_harness::plant::jaco::{JacoArm, Kinematics, JOINTS};
use limbic_harness::plant::{Plant, PlantError};
use limbic_harness::tasks;
use nalgebra::Vector3;

fn arm() -> JacoArm {
    JacoArm::new(tasks::load("jaco").unwrap()).unwrap()
}

fn random_pose(rng: &mut Rng, arm: &JacoArm) -> [f64; JOINTS] {
    std::array::from_fn(|i| match arm.params().limits(i) {
        Some((lo, hi)) => rng.uniform_in(lo, hi),
        None => rng.uniform_in(-std::f64::consts::PI, std::f64::consts::PI),
    })
}

#[test]
fn bullet_end_effector_matches_dh_forward_kinematics() {
    let mut arm = arm();
    let kin = Kinematics::new(arm.params());
    let mut rng = Rng::seed_from_u64(7);
    let mut worst: f64 = 0.0;
    let mut worst_axis: f64 = 0.0;
    for _ in 0..200 {
        let q = random_pose(&mut rng, &arm);
        arm.set_state(&q, &[0.0; JOINTS]).unwrap();
        let r = arm.reading();
        let p = kin.end_effector(&q);
        worst = worst.max((Vector3::from(r.end_effector) - p).norm());
        let axis = Vector3::new(r.rotation[2], r.rotation[5], r.rotation[8]);
        worst_axis = worst_axis.max((axis - kin.hand_axis(&q)).norm());
        assert!(r.q == q, "Bullet reports the joint angles it was given");
    }
    println!("worst end-effector difference {worst:.2e} m, hand axis {worst_axis:.2e}");
    assert!(
        worst < 1e-9,
        "Bullet and the DH chain differ by {worst:e} m"
    );
    assert!(worst_axis < 1e-9);
}

#[test]
fn home_pose_is_kinovas_published_home_position() {
    let arm = arm();
    let kin = Kinematics::new(arm.params());
    let p = kin.end_effector(&arm.params().start_pose) - Vector3::from(arm.params().base_position);
    // Kinova's Jaco 2 (j2n6s300) home position, base frame, m.
    let published = Vector3::new(0.2128, -0.2566, 0.5069);
    assert!((p - published).norm() < 5e-4, "home end-effector at {p:?}");
    // The candle pose (q2 = q3 = 180°) points the arm straight up: its reach is the sum of
    // the lengths along the vertical.
    let candle = [0.0, 180f64.to_radians(), 180f64.to_radians(), 0.0, 0.0, 0.0];
    let c = kin.end_effector(&candle) - Vector3::from(arm.params().base_position);
    assert!(
        c.z > 1.15 && c.x.abs() < 1e-9,
        "candle end-effector at {c:?}"
    );
}

#[test]
fn jacobian_and_gravity_torques_match_finite_differences() {
    let arm = arm();
    let kin = Kinematics::new(arm.params());
    let mut rng = Rng::seed_from_u64(3);
    let h = 1e-6;
    for _ in 0..20 {
        let q = random_pose(&mut rng, &arm);
        let j = kin.jacobian(&q);
        let g = kin.gravity_torque(&q);
        for i in 0..JOINTS {
            let (mut qp, mut qm) = (q, q);
            qp[i] += h;
            qm[i] -= h;
            let dp = (kin.end_effector(&qp) - kin.end_effector(&qm)) / (2.0 * h);
            assert!((dp - j.column(i)).norm() < 1e-8, "Jacobian column {i}");
            let dv = (kin.potential_energy(&qp) - kin.potential_energy(&qm)) / (2.0 * h);
            assert!(
                (dv - g[i]).abs() < 1e-7,
                "gravity torque {i}: {} vs {dv}",
                g[i]
            );
        }
    }
}

#[test]
fn gravity_compensation_from_the_rust_statics_holds_the_bullet_arm_still() {
    // Bullet's masses and centres of mass against the Rust statics: the torques that the
    // model file says hold the arm must hold Bullet's arm.
    let mut arm = arm();
    let kin = Kinematics::new(arm.params());
    let q0 = arm.params().start_pose;
    arm.set_state(&q0, &[0.0; JOINTS]).unwrap();
    let p0 = Vector3::from(arm.reading().end_effector);
    for _ in 0..1000 {
        let q = arm.reading().q;
        arm.apply_torques(&kin.gravity_torque(&q), 1).unwrap();
    }
    let drift = (Vector3::from(arm.reading().end_effector) - p0).norm();
    println!("end-effector drift in 1 s under gravity compensation: {drift:.2e} m");
    assert!(drift < 1e-3, "drifted {drift} m");
    // Without it the arm falls (slowly: the joints' friction brakes it).
    arm.set_state(&q0, &[0.0; JOINTS]).unwrap();
    arm.apply_torques(&[0.0; JOINTS], 3000).unwrap();
    let fall = p0.z - arm.reading().end_effector[2];
    println!("end-effector fall in 3 s with zero torque: {fall:.3} m");
    assert!(fall > 0.15, "fell only {fall} m");
}

#[test]
fn a_zero_command_holds_the_arm_in_kinovas_torque_mode() {
    // The plant adds gravity compensation to the command, as the arm's torque mode does.
    let mut arm = arm();
    assert!(arm.params().gravity_compensation);
    arm.reset(4);
    let p0 = Vector3::from(arm.reading().end_effector);
    for _ in 0..arm.task().episode_steps {
        arm.step(&[0.0; JOINTS]).unwrap();
    }
    let drift = (Vector3::from(arm.reading().end_effector) - p0).norm();
    println!("end-effector drift over an episode with zero commands: {drift:.2e} m");
    assert!(drift < 1e-6, "drifted {drift} m");
}

#[test]
fn zero_torque_fall_respects_the_joint_limits() {
    let mut arm = arm();
    let (lo2, hi2) = arm.params().limits(1).unwrap();
    let (lo3, hi3) = arm.params().limits(2).unwrap();
    // Start next to the stops and thrown towards them, then let gravity act for 2 s.
    let mut q = arm.params().start_pose;
    q[1] = lo2 + 0.1;
    q[2] = hi3 - 0.1;
    let mut qd = [0.0; JOINTS];
    qd[1] = -3.0;
    qd[2] = 3.0;
    arm.set_state(&q, &qd).unwrap();
    let (mut min2, mut max3) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut touched = false;
    for _ in 0..2000 {
        arm.apply_torques(&[0.0; JOINTS], 1).unwrap();
        let r = arm.reading();
        min2 = min2.min(r.q[1]);
        max3 = max3.max(r.q[2]);
        touched |= arm.touched_limit();
        assert!(r.q[1] < hi2 + 0.02 && r.q[2] > lo3 - 0.02);
    }
    println!(
        "joint 2 lowest {:.2}° (limit {:.0}°), joint 3 highest {:.2}° (limit {:.0}°)",
        min2.to_degrees(),
        lo2.to_degrees(),
        max3.to_degrees(),
        hi3.to_degrees()
    );
    assert!(touched, "the throw reaches a stop");
    // Bullet's limit constraint is soft (error reduction per step): allow half a degree.
    assert!(min2 > lo2 - 0.5f64.to_radians(), "joint 2 passed its stop");
    assert!(max3 < hi3 + 0.5f64.to_radians(), "joint 3 passed its stop");
}

/// Joint angles that put the end-effector at `goal`: damped least squares from `q`.
fn inverse_kinematics(kin: &Kinematics, mut q: [f64; JOINTS], goal: Vector3<f64>) -> [f64; JOINTS] {
    for _ in 0..200 {
        let e = goal - kin.end_effector(&q);
        let j = kin.jacobian(&q);
        let jjt = j * j.transpose() + nalgebra::Matrix3::identity() * 1e-4;
        let dq = j.transpose() * jjt.try_inverse().expect("damped JJᵀ is invertible") * e;
        for i in 0..JOINTS {
            q[i] += dq[i];
        }
    }
    q
}

#[test]
fn clamped_pd_with_gravity_compensation_reaches_the_goal() {
    // Joint-space PD towards an inverse-kinematics solution plus the Rust gravity torques,
    // each torque clamped to the joint's peak, at Bullet's rate (1 kHz):
    // τ = clamp(Kp (q* − q) − Kd q̇ + τ_g(q), ±τ_peak).
    let mut arm = arm();
    let kin = Kinematics::new(arm.params());
    arm.reset(0);
    let goal = Vector3::from(arm.params().goal);
    let target = inverse_kinematics(&kin, arm.reading().q, goal);
    assert!(
        (kin.end_effector(&target) - goal).norm() < 1e-9,
        "IK converged"
    );
    for i in 0..JOINTS {
        if let Some((lo, hi)) = arm.params().limits(i) {
            assert!(
                target[i] > lo && target[i] < hi,
                "IK solution inside joint {i}'s range"
            );
        }
    }
    let kp = [60.0, 60.0, 60.0, 8.0, 8.0, 8.0];
    let kd = [8.0, 8.0, 8.0, 0.5, 0.5, 0.5];
    let mut saturated = 0;
    let mut distance = f64::NAN;
    for step in 0..4000 {
        let r = arm.reading();
        let tau_g = kin.gravity_torque(&r.q);
        let tau: [f64; JOINTS] = std::array::from_fn(|i| {
            let peak = arm.params().links[i].peak_torque;
            let t = kp[i] * (target[i] - r.q[i]) - kd[i] * r.qd[i] + tau_g[i];
            if t.abs() > peak {
                saturated += 1;
            }
            t.clamp(-peak, peak)
        });
        arm.apply_torques(&tau, 1).unwrap();
        distance = arm.distance_to_goal();
        if step % 1000 == 999 {
            println!(
                "t = {:.1} s: distance {:.5} m",
                (step + 1) as f64 * 1e-3,
                distance
            );
        }
    }
    println!("{saturated} joint-steps saturated at the peak torque");
    assert!(saturated > 0, "the clamp is exercised");
    assert!(distance < 0.02, "PD ended {distance} m from the goal");
    let mut obs = vec![0.0; 21];
    arm.observe(&mut obs);
    let observed = (Vector3::new(obs[12], obs[13], obs[14]) - goal).norm();
    assert!(
        (observed - distance).abs() < 1e-12,
        "the observation holds the end-effector"
    );
}

#[test]
fn observation_layout_and_end_effector_velocity() {
    let mut arm = arm();
    arm.reset(5);
    let mut a = vec![0.0; 21];
    let mut b = vec![0.0; 21];
    // Move a little, then compare the observed velocity with a finite difference over one
    // physics step.
    arm.step(&[0.3, -0.2, 0.1, 0.2, -0.1, 0.05]).unwrap();
    arm.observe(&mut a);
    let r = arm.reading();
    arm.apply_torques(&[0.0; JOINTS], 1).unwrap();
    arm.observe(&mut b);
    let dt = arm.params().physics_dt;
    for k in 0..3 {
        let fd = (b[12 + k] - a[12 + k]) / dt;
        assert!(
            (fd - a[15 + k]).abs() < 0.02 * (1.0 + a[15 + k].abs()),
            "v{k}: {fd} vs {}",
            a[15 + k]
        );
    }
    assert!(a[..6] == r.q && a[6..12] == r.qd);
    let axis = (a[18] * a[18] + a[19] * a[19] + a[20] * a[20]).sqrt();
    assert!((axis - 1.0).abs() < 1e-12);
}

#[test]
fn same_seed_gives_bit_identical_trajectories() {
    let run = |seed: u64| {
        let mut arm = arm();
        let mut rng = Rng::seed_from_u64(11);
        let mut out = Vec::new();
        let mut obs = vec![0.0; 21];
        for episode in 0..2 {
            arm.reset(seed + episode);
            for _ in 0..50 {
                let u: Vec<f64> = (0..JOINTS).map(|_| rng.uniform_in(-1.0, 1.0)).collect();
                arm.step(&u).unwrap();
                arm.observe(&mut obs);
                out.extend_from_slice(&obs);
            }
        }
        out
    };
    let (a, b, c) = (run(1), run(1), run(2));
    assert!(a == b, "same seed, different trajectory");
    assert!(a != c, "the seed changes the start");
}

#[test]
fn bad_actions_are_refused() {
    let mut arm = arm();
    arm.reset(0);
    assert!(matches!(
        arm.step(&[0.0; 5]),
        Err(PlantError::ActionSize {
            expected: 6,
            got: 5
        })
    ));
    assert!(matches!(
        arm.step(&[0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0]),
        Err(PlantError::NonFiniteAction { index: 1, .. })
    ));
}
