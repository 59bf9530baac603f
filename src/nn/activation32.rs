//! The hidden activations in f32 for the planning path, with an `exp` the compiler can
//! vectorise.
//!
//! Like the f64 versions ([`super::activation`]), these use plain multiplies and adds (no fused
//! multiply-add), so the vector and portable loops round identically and the results do not
//! depend on the CPU.

use super::Activation;

const LOG2_E: f32 = std::f32::consts::LOG2_E;
const LN2_HI: f32 = 0.693_145_75;
const LN2_LO: f32 = 1.428_606_8e-6;
/// 1.5 · 2^23: adding it rounds to the nearest integer and leaves it in the low mantissa bits.
const ROUND_MAGIC: f32 = 12_582_912.0;
const LO: f32 = -87.0;
const HI: f32 = 88.0;

/// e^x in f32: Cody–Waite reduction x = k ln2 + r, |r| ≤ ln2/2, and a degree-7 Taylor
/// polynomial (truncation below 6e-9 relative, under f32's half-ulp of 6e-8).
#[inline(always)]
pub fn exp_f32(x: f32) -> f32 {
    let x = if x < LO { LO } else { x };
    let x = if x > HI { HI } else { x };
    let shifted = x * LOG2_E + ROUND_MAGIC;
    let k = shifted - ROUND_MAGIC;
    let r = (x - k * LN2_HI) - k * LN2_LO;
    let r2 = r * r;
    let r4 = r2 * r2;
    let q0 = 1.0 + r;
    let q1 = 0.5 + r * (1.0 / 6.0);
    let q2 = 1.0 / 24.0 + r * (1.0 / 120.0);
    let q3 = 1.0 / 720.0 + r * (1.0 / 5_040.0);
    let p = (q0 + r2 * q1) + r4 * (q2 + r2 * q3);
    // k ∈ [-126, 127] after the clamp: a normal power of two.
    let bits = (shifted.to_bits().wrapping_sub(ROUND_MAGIC.to_bits()) as i32 + 127) as u32;
    p * f32::from_bits(bits << 23)
}

#[inline(always)]
fn sigmoid(z: f32) -> f32 {
    1.0 / (1.0 + exp_f32(-z))
}

/// σ(z) and σ'(z) in f32.
#[inline(always)]
pub fn value_and_first(act: Activation, z: f32) -> (f32, f32) {
    match act {
        Activation::Tanh => {
            let t = 1.0 - 2.0 / (exp_f32(2.0 * z) + 1.0);
            (t, 1.0 - t * t)
        }
        Activation::Silu => {
            let s = sigmoid(z);
            (z * s, s * (1.0 + z * (1.0 - s)))
        }
        Activation::Softplus => {
            let m = if z > 0.0 { z } else { 0.0 };
            // ln(1 + e^-|z|) through the f64 libm log: softplus is not on the hot path of the
            // shipped tasks, and this keeps its accuracy.
            let l = (1.0 + exp_f32(-z.abs()) as f64).ln() as f32;
            (m + l, sigmoid(z))
        }
    }
}

/// σ'(z) and σ''(z) in f32 (the Hessian of a scalar network).
#[inline(always)]
pub fn first_and_second(act: Activation, z: f32) -> (f32, f32) {
    match act {
        Activation::Tanh => {
            let t = 1.0 - 2.0 / (exp_f32(2.0 * z) + 1.0);
            let d = 1.0 - t * t;
            (d, -2.0 * t * d)
        }
        Activation::Silu => {
            let s = sigmoid(z);
            (
                s * (1.0 + z * (1.0 - s)),
                s * (1.0 - s) * (2.0 + z * (1.0 - 2.0 * s)),
            )
        }
        Activation::Softplus => {
            let s = sigmoid(z);
            (s, s * (1.0 - s))
        }
    }
}

/// `a[i] = σ(z[i])` in place over the primal entries of a layer.
pub fn apply(act: Activation, z: &[f32], a: &mut [f32]) {
    dispatch(act, z, a, Op::Value)
}

/// `a[i] = σ(z[i])` and `d[i] = σ'(z[i])`.
pub fn apply_with_first(act: Activation, z: &[f32], a: &mut [f32], d: &mut [f32]) {
    assert_eq!(z.len(), d.len(), "activation buffers");
    dispatch(act, z, a, Op::Both(d))
}

/// `d1[i] = σ'(z[i])` and `d2[i] = σ''(z[i])`.
pub fn first_and_second_into(act: Activation, z: &[f32], d1: &mut [f32], d2: &mut [f32]) {
    assert_eq!(z.len(), d2.len(), "activation buffers");
    dispatch(act, z, d1, Op::Curvature(d2))
}

enum Op<'a> {
    Value,
    Both(&'a mut [f32]),
    Curvature(&'a mut [f32]),
}

fn dispatch(act: Activation, z: &[f32], a: &mut [f32], op: Op) {
    assert_eq!(z.len(), a.len(), "activation buffers");
    #[cfg(target_arch = "x86_64")]
    if super::kernel::vector_paths() {
        if std::arch::is_x86_feature_detected!("avx512f") {
            // SAFETY: the CPU supports AVX-512F, checked just above.
            return unsafe { map_avx512(act, z, a, op) };
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2, checked just above.
            return unsafe { map_avx2(act, z, a, op) };
        }
    }
    map_portable(act, z, a, op)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn map_avx512(act: Activation, z: &[f32], a: &mut [f32], op: Op) {
    map_portable(act, z, a, op)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn map_avx2(act: Activation, z: &[f32], a: &mut [f32], op: Op) {
    map_portable(act, z, a, op)
}

#[inline(always)]
fn map_portable(act: Activation, z: &[f32], a: &mut [f32], op: Op) {
    macro_rules! run {
        ($act:expr) => {
            match op {
                Op::Value => a
                    .iter_mut()
                    .zip(z)
                    .for_each(|(a, &z)| *a = value_and_first($act, z).0),
                Op::Both(d) => {
                    for ((a, d), &z) in a.iter_mut().zip(d.iter_mut()).zip(z) {
                        let (v, f) = value_and_first($act, z);
                        *a = v;
                        *d = f;
                    }
                }
                Op::Curvature(d2) => {
                    for ((d1, d2), &z) in a.iter_mut().zip(d2.iter_mut()).zip(z) {
                        let (f, s) = first_and_second($act, z);
                        *d1 = f;
                        *d2 = s;
                    }
                }
            }
        };
    }
    match act {
        Activation::Tanh => run!(Activation::Tanh),
        Activation::Silu => run!(Activation::Silu),
        Activation::Softplus => run!(Activation::Softplus),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exp_is_within_two_ulp_of_libm() {
        let mut worst: f64 = 0.0;
        let mut x = -80.0f32;
        while x < 80.0 {
            let (a, b) = (exp_f32(x) as f64, (x as f64).exp());
            worst = worst.max(((a - b) / b).abs());
            x += 0.00731;
        }
        assert!(worst < 2.5e-7, "worst relative error {worst}");
    }

    #[test]
    fn activations_match_the_f64_ones_and_the_vector_loop_the_scalar_one() {
        let z: Vec<f32> = (0..1001).map(|i| (i as f32 - 500.0) * 0.031).collect();
        for act in [Activation::Tanh, Activation::Silu, Activation::Softplus] {
            let (mut a, mut d) = (vec![0.0; z.len()], vec![0.0; z.len()]);
            apply_with_first(act, &z, &mut a, &mut d);
            let mut v = vec![0.0; z.len()];
            apply(act, &z, &mut v);
            for i in 0..z.len() {
                let (s, f) = value_and_first(act, z[i]);
                assert_eq!(a[i].to_bits(), s.to_bits());
                assert_eq!(v[i].to_bits(), s.to_bits());
                assert_eq!(d[i].to_bits(), f.to_bits());
                let zi = z[i] as f64;
                assert!((s as f64 - act.value(zi)).abs() < 1e-6 * (1.0 + act.value(zi).abs()));
                assert!((f as f64 - act.first(zi)).abs() < 1e-6);
                let (f2, s2) = first_and_second(act, z[i]);
                assert_eq!(f2.to_bits(), f.to_bits());
                assert!((s2 as f64 - act.second(zi)).abs() < 1e-6);
            }
        }
    }
}
