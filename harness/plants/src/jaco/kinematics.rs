//! The arm's kinematics and statics computed in Rust from the DH table alone — independent of
//! Bullet, so the tests can hold the simulator against it — and what the observation and the
//! reference controllers need: the end-effector point, its Jacobian, and the joint torques
//! that hold the arm still against gravity.

use super::model::{DhRow, JacoParams, JOINTS};
use nalgebra::{Matrix3x6, Matrix4, Vector3};

pub struct Kinematics {
    table: [DhRow; JOINTS],
    base: Vector3<f64>,
    sign: [f64; JOINTS],
    offset: [f64; JOINTS],
    mass: [f64; JOINTS],
    com: [Vector3<f64>; JOINTS],
    gravity: Vector3<f64>,
}

/// The classic DH transform Rz(θ) · Tz(d) · Tx(a) · Rx(α), written out.
pub fn dh_matrix(r: &DhRow, theta: f64) -> Matrix4<f64> {
    let (st, ct) = theta.sin_cos();
    let (sa, ca) = r.alpha.sin_cos();
    Matrix4::new(
        ct,
        -st * ca,
        st * sa,
        r.a * ct,
        st,
        ct * ca,
        -ct * sa,
        r.a * st,
        0.0,
        sa,
        ca,
        r.d,
        0.0,
        0.0,
        0.0,
        1.0,
    )
}

fn origin(m: &Matrix4<f64>) -> Vector3<f64> {
    Vector3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)])
}

fn z_axis(m: &Matrix4<f64>) -> Vector3<f64> {
    Vector3::new(m[(0, 2)], m[(1, 2)], m[(2, 2)])
}

impl Kinematics {
    pub fn new(p: &JacoParams) -> Self {
        Kinematics {
            table: p.dh_table(),
            base: Vector3::from(p.base_position),
            sign: std::array::from_fn(|i| p.links[i].dh_sign),
            offset: std::array::from_fn(|i| p.links[i].dh_offset_deg.to_radians()),
            mass: std::array::from_fn(|i| p.links[i].mass),
            com: std::array::from_fn(|i| Vector3::from(p.links[i].com)),
            gravity: Vector3::from(p.gravity),
        }
    }

    /// The DH frames F₀ (the base) … F₆ in the world.
    pub fn frames(&self, q: &[f64; JOINTS]) -> [Matrix4<f64>; JOINTS + 1] {
        let mut f = [Matrix4::new_translation(&self.base); JOINTS + 1];
        for i in 0..JOINTS {
            f[i + 1] = f[i] * dh_matrix(&self.table[i], self.sign[i] * q[i] + self.offset[i]);
        }
        f
    }

    pub fn end_effector(&self, q: &[f64; JOINTS]) -> Vector3<f64> {
        origin(&self.frames(q)[JOINTS])
    }

    /// The last joint's axis in the world (a unit vector along the hand).
    pub fn hand_axis(&self, q: &[f64; JOINTS]) -> Vector3<f64> {
        z_axis(&self.frames(q)[JOINTS - 1])
    }

    /// ∂p/∂q of the end-effector point: column i is ±zᵢ₋₁ × (p − oᵢ₋₁).
    pub fn jacobian(&self, q: &[f64; JOINTS]) -> Matrix3x6<f64> {
        let f = self.frames(q);
        let p = origin(&f[JOINTS]);
        let mut j = Matrix3x6::zeros();
        for i in 0..JOINTS {
            let col = self.sign[i] * z_axis(&f[i]).cross(&(p - origin(&f[i])));
            j.set_column(i, &col);
        }
        j
    }

    /// Centres of mass of the links in the world: link i's frame is Fᵢ₋₁ · Rz(θᵢ).
    pub fn centres_of_mass(&self, q: &[f64; JOINTS]) -> [Vector3<f64>; JOINTS] {
        self.centres_in(&self.frames(q), q)
    }

    /// The centres of mass given the DH frames of q (computed once by the caller).
    fn centres_in(
        &self,
        f: &[Matrix4<f64>; JOINTS + 1],
        q: &[f64; JOINTS],
    ) -> [Vector3<f64>; JOINTS] {
        std::array::from_fn(|i| {
            let theta = self.sign[i] * q[i] + self.offset[i];
            let link = f[i] * super::model::rot_z(theta);
            (link * self.com[i].push(1.0)).xyz()
        })
    }

    /// The joint torques that hold the arm at rest at q: τᵢ = ∂V/∂qᵢ of the potential energy
    /// V = −Σⱼ mⱼ g·cⱼ, that is −(±zᵢ₋₁) · Σⱼ≥ᵢ (cⱼ − oᵢ₋₁) × mⱼ g.
    pub fn gravity_torque(&self, q: &[f64; JOINTS]) -> [f64; JOINTS] {
        let f = self.frames(q);
        let c = self.centres_in(&f, q);
        std::array::from_fn(|i| {
            let o = origin(&f[i]);
            let moment: Vector3<f64> = (i..JOINTS)
                .map(|j| (c[j] - o).cross(&(self.mass[j] * self.gravity)))
                .sum();
            -self.sign[i] * z_axis(&f[i]).dot(&moment)
        })
    }

    /// The potential energy V(q) = −Σⱼ mⱼ g·cⱼ (for the tests of `gravity_torque`).
    pub fn potential_energy(&self, q: &[f64; JOINTS]) -> f64 {
        let c = self.centres_of_mass(q);
        -(0..JOINTS)
            .map(|j| self.mass[j] * self.gravity.dot(&c[j]))
            .sum::<f64>()
    }
}
