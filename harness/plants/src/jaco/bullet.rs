//! Safe ownership of the C++ shim `csrc/jaco_bullet.cpp`: a serial arm in Bullet's
//! Featherstone multibody (double precision).

use super::model::{JacoParams, JOINTS};
use std::ffi::{c_char, c_int, CStr};

#[repr(C)]
#[derive(Clone, Copy)]
struct LinkSpec {
    origin: [f64; 3],
    rotation: [f64; 9],
    axis: [f64; 3],
    mass: f64,
    com: [f64; 3],
    inertia: [f64; 3],
    lower: f64,
    upper: f64,
    damping: f64,
    collider_radius: f64,
}

#[repr(C)]
struct RawArm {
    _private: [u8; 0],
}

#[cfg(feature = "bullet")]
extern "C" {
    fn limbic_arm_create(
        links: *const LinkSpec,
        n_links: c_int,
        gravity: *const f64,
        tool: *const f64,
        physics_dt: f64,
        err: *mut c_char,
        err_len: usize,
    ) -> *mut RawArm;
    fn limbic_arm_free(arm: *mut RawArm);
    fn limbic_arm_reset(arm: *mut RawArm, q: *const f64, qd: *const f64) -> c_int;
    fn limbic_arm_step(arm: *mut RawArm, torque: *const f64, steps: c_int) -> c_int;
    fn limbic_arm_read(
        arm: *const RawArm,
        q: *mut f64,
        qd: *mut f64,
        ee: *mut f64,
        rotation: *mut f64,
    ) -> c_int;
}

/// Without the `bullet` feature (the plant FMU's build: it simulates only the cart-pole and must
/// need nothing but the C runtime) the shim's entry points refuse: no arm is ever created, so
/// the other calls are never reached.
#[cfg(not(feature = "bullet"))]
mod without_bullet {
    use super::{LinkSpec, RawArm};
    use std::ffi::{c_char, c_int};

    pub unsafe fn limbic_arm_create(
        _links: *const LinkSpec,
        _n_links: c_int,
        _gravity: *const f64,
        _tool: *const f64,
        _physics_dt: f64,
        err: *mut c_char,
        err_len: usize,
    ) -> *mut RawArm {
        let msg = b"this build of the harness has no Bullet (feature `bullet` off)\0";
        let n = msg.len().min(err_len);
        if n > 0 {
            // SAFETY: the caller passes a writable buffer of err_len bytes.
            unsafe { std::ptr::copy_nonoverlapping(msg.as_ptr().cast(), err, n) };
            unsafe { *err.add(n - 1) = 0 };
        }
        std::ptr::null_mut()
    }
    pub unsafe fn limbic_arm_free(_arm: *mut RawArm) {}
    pub unsafe fn limbic_arm_reset(_arm: *mut RawArm, _q: *const f64, _qd: *const f64) -> c_int {
        -1
    }
    pub unsafe fn limbic_arm_step(_arm: *mut RawArm, _t: *const f64, _steps: c_int) -> c_int {
        -1
    }
    pub unsafe fn limbic_arm_read(
        _arm: *const RawArm,
        _q: *mut f64,
        _qd: *mut f64,
        _ee: *mut f64,
        _rotation: *mut f64,
    ) -> c_int {
        -1
    }
}
#[cfg(not(feature = "bullet"))]
use without_bullet::*;

#[derive(Debug, thiserror::Error)]
pub enum BulletError {
    #[error("Bullet could not build the arm: {0}")]
    Create(String),
    #[error("the Bullet shim refused {call} (code {code})")]
    Call { call: &'static str, code: i32 },
    #[error("the Bullet simulation diverged (non-finite joint state)")]
    Diverged,
}

/// The joint state and end-effector frame read back from Bullet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmReading {
    pub q: [f64; JOINTS],
    pub qd: [f64; JOINTS],
    pub end_effector: [f64; 3],
    /// The last link's orientation in the world (row-major).
    pub rotation: [f64; 9],
}

pub struct BulletArm {
    raw: *mut RawArm,
}

// The shim's world is owned by this value alone and Bullet keeps no per-world global state,
// so an arm may move to another thread (experiments run one plant per thread).
unsafe impl Send for BulletArm {}

/// A link of mass m, centre c and principal moments I (along the link frame's axes) that also
/// carries a point mass m_p at t: the combined mass, centre and moments about the new centre by
/// the parallel-axis theorem. The products of inertia it introduces (the point is off the
/// principal axes) are left out: for the 0.5 kg payload at the end-effector they are below
/// 2e-3 kg·m², against the hand's armature of 0.03.
pub fn with_point_mass(
    m: f64,
    c: [f64; 3],
    inertia: [f64; 3],
    m_p: f64,
    t: nalgebra::Vector3<f64>,
) -> (f64, [f64; 3], [f64; 3]) {
    let total = m + m_p;
    let centre: [f64; 3] = std::array::from_fn(|k| (m * c[k] + m_p * t[k]) / total);
    let shift = |p: [f64; 3], k: usize| {
        let d: [f64; 3] = std::array::from_fn(|j| p[j] - centre[j]);
        d.iter().map(|v| v * v).sum::<f64>() - d[k] * d[k]
    };
    let tp = [t.x, t.y, t.z];
    let moments = std::array::from_fn(|k| inertia[k] + m * shift(c, k) + m_p * shift(tp, k));
    (total, centre, moments)
}

impl BulletArm {
    pub fn new(p: &JacoParams) -> Result<Self, BulletError> {
        let frames = p.joint_frames();
        let links: Vec<LinkSpec> = (0..JOINTS)
            .map(|i| {
                let f = &frames[i];
                let l = &p.links[i];
                let (lower, upper) = p.limits(i).unwrap_or((0.0, 0.0));
                let mut rotation = [0.0; 9];
                for r in 0..3 {
                    for c in 0..3 {
                        rotation[3 * r + c] = f.rotation[(r, c)];
                    }
                }
                let (mass, com, inertia) = if i == JOINTS - 1 && p.payload > 0.0 {
                    with_point_mass(l.mass, l.com, l.inertia, p.payload, p.tool_point())
                } else {
                    (l.mass, l.com, l.inertia)
                };
                LinkSpec {
                    origin: [f.origin.x, f.origin.y, f.origin.z],
                    rotation,
                    axis: [f.axis.x, f.axis.y, f.axis.z],
                    mass,
                    com,
                    // The joint axis is the link frame's ±z (`joint_frames`).
                    inertia: [inertia[0], inertia[1], inertia[2] + l.armature],
                    lower,
                    upper,
                    damping: l.damping,
                    collider_radius: l.collider_radius,
                }
            })
            .collect();
        let tool = p.tool_point();
        let tool = [tool.x, tool.y, tool.z];
        let mut err = [0 as c_char; 256];
        // SAFETY: every pointer is valid for the length the shim reads; err is NUL-terminated
        // by the shim's snprintf.
        let raw = unsafe {
            limbic_arm_create(
                links.as_ptr(),
                JOINTS as c_int,
                p.gravity.as_ptr(),
                tool.as_ptr(),
                p.physics_dt,
                err.as_mut_ptr(),
                err.len(),
            )
        };
        if raw.is_null() {
            // SAFETY: the buffer is NUL-terminated (zeroed, and snprintf terminates).
            let msg = unsafe { CStr::from_ptr(err.as_ptr()) };
            return Err(BulletError::Create(msg.to_string_lossy().into_owned()));
        }
        Ok(BulletArm { raw })
    }

    /// A fresh world with the arm at (q, q̇).
    pub fn reset(&mut self, q: &[f64; JOINTS], qd: &[f64; JOINTS]) -> Result<(), BulletError> {
        // SAFETY: raw is live (owned), arrays hold JOINTS values.
        let code = unsafe { limbic_arm_reset(self.raw, q.as_ptr(), qd.as_ptr()) };
        match code {
            0 => Ok(()),
            code => Err(BulletError::Call {
                call: "limbic_arm_reset",
                code,
            }),
        }
    }

    /// `steps` physics steps with the torques held.
    pub fn step(&mut self, torque: &[f64; JOINTS], steps: usize) -> Result<(), BulletError> {
        // SAFETY: as in reset.
        let code = unsafe { limbic_arm_step(self.raw, torque.as_ptr(), steps as c_int) };
        match code {
            0 => Ok(()),
            -2 => Err(BulletError::Diverged),
            code => Err(BulletError::Call {
                call: "limbic_arm_step",
                code,
            }),
        }
    }

    pub fn read(&self) -> ArmReading {
        let mut r = ArmReading {
            q: [0.0; JOINTS],
            qd: [0.0; JOINTS],
            end_effector: [0.0; 3],
            rotation: [0.0; 9],
        };
        // SAFETY: as in reset; the output arrays have the sizes the shim writes.
        let code = unsafe {
            limbic_arm_read(
                self.raw,
                r.q.as_mut_ptr(),
                r.qd.as_mut_ptr(),
                r.end_effector.as_mut_ptr(),
                r.rotation.as_mut_ptr(),
            )
        };
        debug_assert_eq!(code, 0, "non-null arguments");
        r
    }
}

impl Drop for BulletArm {
    fn drop(&mut self) {
        // SAFETY: raw came from limbic_arm_create and is freed once.
        unsafe { limbic_arm_free(self.raw) }
    }
}
