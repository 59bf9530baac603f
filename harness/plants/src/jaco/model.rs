//! The `plant` section of `models/jaco.json`: our Kinova Jaco 2 model (see the file's `notes`
//! for where every number comes from), and what follows from it — the Denavit–Hartenberg table
//! and the joint frames Bullet's multibody is built from.

use limbic_conventions::config::{parse_value, Check};
use limbic_conventions::ConfigError;
use nalgebra::{Matrix3, Matrix4, Vector3};
use serde::{Deserialize, Serialize};

pub const JOINTS: usize = 6;

/// Kinova's published DH lengths (m) and the wrist angle of the curved-wrist arm.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "UPPERCASE")]
pub struct PublishedDh {
    pub d1: f64,
    pub d2: f64,
    pub d3: f64,
    pub d4: f64,
    pub d5: f64,
    pub d6: f64,
    #[serde(rename = "e2")]
    pub e2: f64,
    #[serde(rename = "wrist_angle_deg")]
    pub wrist_angle_deg: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkParams {
    pub name: String,
    pub description: String,
    /// kg.
    pub mass: f64,
    /// Centre of mass in the link frame (DH frame i−1 turned by θᵢ about its z), m.
    pub com: [f64; 3],
    /// Principal moments of inertia about the centre of mass along the link frame's axes.
    pub inertia: [f64; 3],
    /// Joint range in degrees of Kinova's angle; none: continuous.
    pub limits_deg: Option<[f64; 2]>,
    /// N·m at a command of ±1.
    pub peak_torque: f64,
    /// Viscous joint friction, N·m·s/rad.
    pub damping: f64,
    /// The motor's rotor inertia reflected through the gearbox (N²·J_rotor), kg·m². Bullet's
    /// multibody has no joint armature, so it is added to the link's moment about its joint
    /// axis (the link frame's z): the joint sees it exactly, upstream joints see it too (a
    /// slight overstatement of their inertia).
    pub armature: f64,
    pub collider_radius: f64,
    /// θᵢ (DH) = dh_sign · qᵢ (Kinova) + dh_offset.
    pub dh_sign: f64,
    pub dh_offset_deg: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JacoParams {
    /// Which simulator implements this plant (only "bullet-float64").
    pub engine: String,
    pub arm: String,
    pub notes: Vec<String>,
    pub dh: PublishedDh,
    /// The base frame's origin in the world (its axes are the world's), m.
    pub base_position: [f64; 3],
    /// m/s².
    pub gravity: [f64; 3],
    /// Bullet's fixed step, s; the control period must be a whole number of them.
    pub physics_dt: f64,
    /// Kinova's torque-control mode: the arm's firmware adds the torques that hold the arm
    /// against gravity (from its own model; here the Rust statics of this file, recomputed
    /// every physics step) to the commanded ones, and the sum is limited to the peak torques.
    pub gravity_compensation: bool,
    pub links: Vec<LinkParams>,
    /// Mean initial joint angles (Kinova's home pose), rad; the arm starts at rest.
    pub start_pose: [f64; JOINTS],
    /// Standard deviation of each initial joint angle about the start pose, rad.
    pub initial_std: f64,
    /// The reaching goal in the world, m.
    pub goal: [f64; 3],
    /// A point mass (kg) the hand carries at the end-effector point (the change experiment's
    /// payload). Bullet's hand link gets it; the gravity compensation, which models the arm
    /// alone as Kinova's firmware does, does not.
    #[serde(default)]
    pub payload: f64,
}

/// One row of the classic DH table: Tᵢ = Rz(θᵢ) · Tz(d) · Tx(a) · Rx(α).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DhRow {
    pub alpha: f64,
    pub a: f64,
    pub d: f64,
}

/// A revolute joint of the multibody: its frame at q = 0 in the parent link's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointFrame {
    pub origin: Vector3<f64>,
    pub rotation: Matrix3<f64>,
    /// In the link's own frame.
    pub axis: Vector3<f64>,
}

impl JacoParams {
    pub fn from_task(task: &limbic_conventions::PlantTask) -> Result<Self, ConfigError> {
        let p: JacoParams = parse_value(&task.plant, &task.source, "plant")?;
        p.validate(&Check::new(&task.source).section("plant"), task)?;
        Ok(p)
    }

    fn validate(&self, c: &Check, task: &limbic_conventions::PlantTask) -> Result<(), ConfigError> {
        if self.engine != "bullet-float64" {
            return Err(c.fail(
                "engine",
                format!(
                    "unknown engine {:?} (expected \"bullet-float64\")",
                    self.engine
                ),
            ));
        }
        c.count("links", self.links.len(), JOINTS, JOINTS)?;
        let dh = &self.dh;
        for (name, v) in [
            ("D1", dh.d1),
            ("D2", dh.d2),
            ("D3", dh.d3),
            ("D4", dh.d4),
            ("D5", dh.d5),
            ("D6", dh.d6),
            ("e2", dh.e2),
        ] {
            c.in_range(&format!("dh.{name}"), v, 0.0, 10.0)?;
        }
        c.in_range("dh.wrist_angle_deg", dh.wrist_angle_deg, 1.0, 89.0)?;
        c.all_finite("base_position", &self.base_position)?;
        c.all_finite("gravity", &self.gravity)?;
        c.in_range("physics_dt", self.physics_dt, 1e-5, 0.1)?;
        let ratio = task.control_dt / self.physics_dt;
        if (ratio - ratio.round()).abs() > 1e-9 * ratio {
            return Err(c.fail(
                "physics_dt",
                format!(
                    "the control period {} s is not a whole number of physics steps of {} s",
                    task.control_dt, self.physics_dt
                ),
            ));
        }
        for (i, l) in self.links.iter().enumerate() {
            let lc = c.section(&format!("links[{i}]"));
            lc.in_range("mass", l.mass, 1e-4, 100.0)?;
            lc.all_finite("com", &l.com)?;
            for (k, &m) in l.inertia.iter().enumerate() {
                lc.in_range(&format!("inertia[{k}]"), m, 1e-9, 100.0)?;
            }
            let [a, b, cc] = l.inertia;
            if a + b < cc || b + cc < a || a + cc < b {
                return Err(lc.fail("inertia", "principal moments break the triangle inequality"));
            }
            if let Some([lo, hi]) = l.limits_deg {
                lc.all_finite("limits_deg", &[lo, hi])?;
                if lo >= hi {
                    return Err(
                        lc.fail("limits_deg", format!("lower {lo} must be below upper {hi}"))
                    );
                }
                let q = self.start_pose[i].to_degrees();
                if q <= lo || q >= hi {
                    return Err(c.fail(
                        &format!("start_pose[{i}]"),
                        format!("{q:.1}° lies outside joint {}'s range [{lo}, {hi}]°", i + 1),
                    ));
                }
            }
            lc.in_range("peak_torque", l.peak_torque, 1e-3, 1e4)?;
            lc.in_range("damping", l.damping, 0.0, 1e3)?;
            lc.in_range("armature", l.armature, 0.0, 100.0)?;
            lc.in_range("collider_radius", l.collider_radius, 1e-4, 1.0)?;
            if l.dh_sign != 1.0 && l.dh_sign != -1.0 {
                return Err(lc.fail("dh_sign", "must be 1 or -1"));
            }
            lc.all_finite("dh_offset_deg", &[l.dh_offset_deg])?;
        }
        c.all_finite("start_pose", &self.start_pose)?;
        c.in_range("initial_std", self.initial_std, 0.0, 1.0)?;
        c.all_finite("goal", &self.goal)?;
        c.in_range("payload", self.payload, 0.0, 20.0)?;
        Ok(())
    }

    /// Physics steps per control period.
    pub fn substeps(&self, control_dt: f64) -> usize {
        (control_dt / self.physics_dt).round() as usize
    }

    /// Kinova's DH table of the curved-wrist arm from the published lengths.
    pub fn dh_table(&self) -> [DhRow; JOINTS] {
        use std::f64::consts::{FRAC_PI_2, PI};
        let p = &self.dh;
        let aa = p.wrist_angle_deg.to_radians();
        let r = aa.sin() / (2.0 * aa).sin();
        let d4b = p.d3 + r * p.d4;
        let d5b = r * p.d4 + r * p.d5;
        let d6b = r * p.d5 + p.d6;
        let row = |alpha, a, d| DhRow { alpha, a, d };
        [
            row(FRAC_PI_2, 0.0, p.d1),
            row(PI, p.d2, 0.0),
            row(FRAC_PI_2, 0.0, -p.e2),
            row(2.0 * aa, 0.0, -d4b),
            row(2.0 * aa, 0.0, -d5b),
            row(PI, 0.0, -d6b),
        ]
    }

    /// The DH angle θᵢ of Kinova's joint angle qᵢ.
    pub fn dh_theta(&self, i: usize, q: f64) -> f64 {
        let l = &self.links[i];
        l.dh_sign * q + l.dh_offset_deg.to_radians()
    }

    /// Joint frames for the multibody. Link i's frame is DH frame i−1 turned by θᵢ about its z
    /// axis: Lᵢ = Fᵢ₋₁ · Rz(θᵢ), and Fᵢ = Lᵢ · Sᵢ with Sᵢ = Tz(dᵢ) Tx(aᵢ) Rx(αᵢ). So joint i+1
    /// sits at Sᵢ · Rz(offsetᵢ₊₁) in link i's frame and turns about ±z (the sign of qᵢ₊₁);
    /// joint 1 sits at the base placement.
    pub fn joint_frames(&self) -> [JointFrame; JOINTS] {
        let table = self.dh_table();
        let base = Matrix4::new_translation(&Vector3::from(self.base_position));
        std::array::from_fn(|i| {
            let parent = if i == 0 {
                base
            } else {
                static_part(&table[i - 1])
            };
            let m = parent * rot_z(self.links[i].dh_offset_deg.to_radians());
            JointFrame {
                origin: m.fixed_view::<3, 1>(0, 3).into_owned(),
                rotation: m.fixed_view::<3, 3>(0, 0).into_owned(),
                axis: Vector3::new(0.0, 0.0, self.links[i].dh_sign),
            }
        })
    }

    /// The end-effector point (the origin of DH frame 6) in the last link's frame.
    pub fn tool_point(&self) -> Vector3<f64> {
        let last = self.dh_table()[JOINTS - 1];
        Vector3::new(last.a, 0.0, last.d)
    }

    /// Joint limits in rad (None: continuous).
    pub fn limits(&self, i: usize) -> Option<(f64, f64)> {
        self.links[i]
            .limits_deg
            .map(|[lo, hi]| (lo.to_radians(), hi.to_radians()))
    }
}

/// Sᵢ = Tz(d) · Tx(a) · Rx(α): the part of a DH transform that does not move with the joint.
pub fn static_part(r: &DhRow) -> Matrix4<f64> {
    let (s, c) = r.alpha.sin_cos();
    Matrix4::new(
        1.0, 0.0, 0.0, r.a, //
        0.0, c, -s, 0.0, //
        0.0, s, c, r.d, //
        0.0, 0.0, 0.0, 1.0,
    )
}

pub fn rot_z(theta: f64) -> Matrix4<f64> {
    let (s, c) = theta.sin_cos();
    Matrix4::new(
        c, -s, 0.0, 0.0, //
        s, c, 0.0, 0.0, //
        0.0, 0.0, 1.0, 0.0, //
        0.0, 0.0, 0.0, 1.0,
    )
}
