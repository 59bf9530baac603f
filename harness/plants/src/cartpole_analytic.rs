//! The cart-pole's equations of motion in closed form, integrated by classical RK4: the
//! independent reference that the rapier plant is tested against.
//!
//! With M = m_c + m_p, h = l/2, J = I_com + m_p h² and the pole's centre of mass at
//! (x − h sin θ, h cos θ), Lagrange's equations give
//!
//!   M ẍ − m_p h cos θ · θ̈ = F − m_p h sin θ · θ̇²
//!   −m_p h cos θ · ẍ + J θ̈ = m_p g h sin θ
//!
//! (no joint damping: the reference is for the frictionless plant).

use super::CartPoleParams;

/// d/dt [x, v, θ, θ̇] under a constant force F.
pub fn derivative(p: &CartPoleParams, s: [f64; 4], force: f64) -> [f64; 4] {
    let [_, v, theta, omega] = s;
    let (m, h) = (p.pole_mass, p.com_distance());
    let big_m = p.cart_mass + m;
    let j = p.pole_inertia() + m * h * h;
    let (sin, cos) = theta.sin_cos();
    // [[M, −m h c], [−m h c, J]] [ẍ, θ̈] = [F − m h s θ̇², m g h s]
    let (a11, a12, a22) = (big_m, -m * h * cos, j);
    let b1 = force - m * h * sin * omega * omega;
    let b2 = m * p.gravity * h * sin;
    let det = a11 * a22 - a12 * a12;
    let acc = (a22 * b1 - a12 * b2) / det;
    let alpha = (a11 * b2 - a12 * b1) / det;
    [v, acc, omega, alpha]
}

/// Integrate for `duration` seconds with RK4 steps of `dt`.
pub fn integrate(
    p: &CartPoleParams,
    mut s: [f64; 4],
    force: f64,
    duration: f64,
    dt: f64,
) -> [f64; 4] {
    let steps = (duration / dt).round() as usize;
    let add = |a: [f64; 4], k: [f64; 4], c: f64| {
        [
            a[0] + c * k[0],
            a[1] + c * k[1],
            a[2] + c * k[2],
            a[3] + c * k[3],
        ]
    };
    for _ in 0..steps {
        let k1 = derivative(p, s, force);
        let k2 = derivative(p, add(s, k1, dt / 2.0), force);
        let k3 = derivative(p, add(s, k2, dt / 2.0), force);
        let k4 = derivative(p, add(s, k3, dt), force);
        for i in 0..4 {
            s[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    s
}

/// Total mechanical energy (kinetic + potential), conserved without force or damping.
pub fn energy(p: &CartPoleParams, s: [f64; 4]) -> f64 {
    let [_, v, theta, omega] = s;
    let (m, h) = (p.pole_mass, p.com_distance());
    let j = p.pole_inertia() + m * h * h;
    0.5 * (p.cart_mass + m) * v * v - m * h * theta.cos() * v * omega
        + 0.5 * j * omega * omega
        + m * p.gravity * h * theta.cos()
}

/// θ wrapped to (−π, π].
pub fn wrap_angle(theta: f64) -> f64 {
    let t = theta.rem_euclid(std::f64::consts::TAU);
    if t > std::f64::consts::PI {
        t - std::f64::consts::TAU
    } else {
        t
    }
}
