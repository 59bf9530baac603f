//! Smooth hidden-layer activations with their first and second derivatives.
//!
//! The planner needs curvature: ∇²ₓQ and ∇²ᵤQ of the critic (eqs 18–19, 52–53) and exact
//! Jacobians of the dynamics. With ReLU the second derivatives vanish almost everywhere
//! (READING-NOTES §3), so limbic offers only smooth functions.

use super::fastexp::exp;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Activation {
    /// tanh(z) = 1 − 2 / (e^{2z} + 1).
    Tanh,
    /// SiLU / swish: z · sigmoid(z).
    Silu,
    /// softplus: ln(1 + e^z), computed as max(z, 0) + ln(1 + e^{−|z|}).
    Softplus,
}

#[inline(always)]
fn sigmoid(z: f64) -> f64 {
    1.0 / (1.0 + exp(-z))
}

impl Activation {
    #[inline(always)]
    pub fn value(self, z: f64) -> f64 {
        match self {
            // Absolute error ~1e-16 (relative error grows only for |z| ≲ 1e-8, where the unit's
            // value is negligible anyway); no libm call, so the loop vectorises.
            Activation::Tanh => 1.0 - 2.0 / (exp(2.0 * z) + 1.0),
            Activation::Silu => z * sigmoid(z),
            Activation::Softplus => {
                let m = if z > 0.0 { z } else { 0.0 };
                m + (1.0 + exp(-z.abs())).ln()
            }
        }
    }

    /// dσ/dz.
    #[inline(always)]
    pub fn first(self, z: f64) -> f64 {
        match self {
            Activation::Tanh => {
                let t = self.value(z);
                1.0 - t * t
            }
            Activation::Silu => {
                let s = sigmoid(z);
                s * (1.0 + z * (1.0 - s))
            }
            Activation::Softplus => sigmoid(z),
        }
    }

    /// d²σ/dz².
    #[inline(always)]
    pub fn second(self, z: f64) -> f64 {
        match self {
            Activation::Tanh => {
                let t = self.value(z);
                -2.0 * t * (1.0 - t * t)
            }
            Activation::Silu => {
                let s = sigmoid(z);
                s * (1.0 - s) * (2.0 + z * (1.0 - 2.0 * s))
            }
            Activation::Softplus => {
                let s = sigmoid(z);
                s * (1.0 - s)
            }
        }
    }

    /// a[i] = σ(z[i]).
    pub fn apply(self, z: &[f64], a: &mut [f64]) {
        self.map(Op::Value, z, a)
    }

    /// out[i] = σ'(z[i]).
    pub fn first_into(self, z: &[f64], out: &mut [f64]) {
        self.map(Op::First, z, out)
    }

    /// out[i] = σ''(z[i]).
    pub fn second_into(self, z: &[f64], out: &mut [f64]) {
        self.map(Op::Second, z, out)
    }

    /// a[i] = σ(z[i]) and d1[i] = σ'(z[i]) in one pass: a training step's forward pass keeps
    /// σ' for its backward pass, which then multiplies instead of evaluating the exponential
    /// again. SiLU's and tanh's derivative reuse the value's exponential; the results are the
    /// bits of [`Activation::apply`] and [`Activation::first_into`].
    pub fn apply_with_first(self, z: &[f64], a: &mut [f64], d1: &mut [f64]) {
        assert!(
            z.len() == a.len() && z.len() == d1.len(),
            "activation buffers"
        );
        #[cfg(target_arch = "x86_64")]
        if super::kernel::vector_paths() {
            if std::arch::is_x86_feature_detected!("avx512f") {
                // SAFETY: the CPU supports AVX-512F, checked just above.
                return unsafe { self.both_avx512(z, a, d1) };
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU supports AVX2, checked just above.
                return unsafe { self.both_avx2(z, a, d1) };
            }
        }
        self.both_portable(z, a, d1)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    unsafe fn both_avx512(self, z: &[f64], a: &mut [f64], d1: &mut [f64]) {
        self.both_portable(z, a, d1)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn both_avx2(self, z: &[f64], a: &mut [f64], d1: &mut [f64]) {
        self.both_portable(z, a, d1)
    }

    #[inline(always)]
    fn both_portable(self, z: &[f64], a: &mut [f64], d1: &mut [f64]) {
        let each = z.iter().zip(a.iter_mut()).zip(d1.iter_mut());
        match self {
            Activation::Tanh => each.for_each(|((&z, a), d)| {
                let t = Activation::Tanh.value(z);
                *a = t;
                *d = 1.0 - t * t;
            }),
            Activation::Silu => each.for_each(|((&z, a), d)| {
                let s = sigmoid(z);
                *a = z * s;
                *d = s * (1.0 + z * (1.0 - s));
            }),
            Activation::Softplus => each.for_each(|((&z, a), d)| {
                *a = Activation::Softplus.value(z);
                *d = sigmoid(z);
            }),
        }
    }

    /// d[i] *= σ'(z[i]) (the backward pass through the activation).
    pub fn scale_by_first(self, z: &[f64], d: &mut [f64]) {
        self.map(Op::ScaleByFirst, z, d)
    }

    fn map(self, op: Op, z: &[f64], out: &mut [f64]) {
        assert_eq!(z.len(), out.len(), "activation buffers");
        #[cfg(target_arch = "x86_64")]
        if super::kernel::vector_paths() {
            if std::arch::is_x86_feature_detected!("avx512f") {
                // SAFETY: the CPU supports AVX-512F, checked just above.
                return unsafe { self.map_avx512(op, z, out) };
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU supports AVX2, checked just above.
                return unsafe { self.map_avx2(op, z, out) };
            }
        }
        self.map_portable(op, z, out)
    }

    // 8 lanes: on AVX2's 4 the f64 activations took about half as many samples as faer's f64
    // products in a profile of `limbic bench`'s learning rows on an AVX-512 core.
    // Each element sees the same IEEE operations in any width (no fused multiply-add is
    // enabled), so the bits are those of the other paths.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    unsafe fn map_avx512(self, op: Op, z: &[f64], out: &mut [f64]) {
        self.map_portable(op, z, out)
    }

    // The same loops compiled for AVX2 (4 lanes instead of SSE2's 2). No fused multiply-add is
    // enabled, so both versions round identically and results do not depend on the CPU.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn map_avx2(self, op: Op, z: &[f64], out: &mut [f64]) {
        self.map_portable(op, z, out)
    }

    /// One plain loop per (activation, operation), so that each vectorises.
    #[inline(always)]
    fn map_portable(self, op: Op, z: &[f64], out: &mut [f64]) {
        macro_rules! each {
            ($act:expr, $f:ident) => {
                out.iter_mut().zip(z).for_each(|(o, &z)| *o = $act.$f(z))
            };
        }
        macro_rules! scale {
            ($act:expr) => {
                out.iter_mut()
                    .zip(z)
                    .for_each(|(o, &z)| *o *= $act.first(z))
            };
        }
        use Activation::*;
        match (self, op) {
            (Tanh, Op::Value) => each!(Tanh, value),
            (Silu, Op::Value) => each!(Silu, value),
            (Softplus, Op::Value) => each!(Softplus, value),
            (Tanh, Op::First) => each!(Tanh, first),
            (Silu, Op::First) => each!(Silu, first),
            (Softplus, Op::First) => each!(Softplus, first),
            (Tanh, Op::Second) => each!(Tanh, second),
            (Silu, Op::Second) => each!(Silu, second),
            (Softplus, Op::Second) => each!(Softplus, second),
            (Tanh, Op::ScaleByFirst) => scale!(Tanh),
            (Silu, Op::ScaleByFirst) => scale!(Silu),
            (Softplus, Op::ScaleByFirst) => scale!(Softplus),
        }
    }
}

#[derive(Debug, Clone, Copy)]
enum Op {
    Value,
    First,
    Second,
    ScaleByFirst,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivatives_match_central_differences() {
        for act in [Activation::Tanh, Activation::Silu, Activation::Softplus] {
            for &z in &[-6.0, -1.3, -0.2, 0.0, 0.4, 1.7, 5.0] {
                let h = 1e-5;
                let d1 = (act.value(z + h) - act.value(z - h)) / (2.0 * h);
                let d2 = (act.first(z + h) - act.first(z - h)) / (2.0 * h);
                assert!((d1 - act.first(z)).abs() < 1e-9, "{act:?} σ' at {z}");
                assert!((d2 - act.second(z)).abs() < 1e-9, "{act:?} σ'' at {z}");
            }
        }
    }

    #[test]
    fn value_and_first_in_one_pass_are_the_bits_of_each_alone() {
        let z: Vec<f64> = (0..203).map(|i| (i as f64 - 101.0) * 0.173).collect();
        for act in [Activation::Tanh, Activation::Silu, Activation::Softplus] {
            let (mut a, mut d) = (vec![0.0; z.len()], vec![0.0; z.len()]);
            let (mut a0, mut d0) = (vec![0.0; z.len()], vec![0.0; z.len()]);
            act.apply_with_first(&z, &mut a, &mut d);
            act.apply(&z, &mut a0);
            act.first_into(&z, &mut d0);
            for i in 0..z.len() {
                assert_eq!(a[i].to_bits(), a0[i].to_bits(), "{act:?} value at {}", z[i]);
                assert_eq!(d[i].to_bits(), d0[i].to_bits(), "{act:?} first at {}", z[i]);
            }
            // And against the element functions (the portable path).
            for i in 0..z.len() {
                assert_eq!(d[i].to_bits(), act.first(z[i]).to_bits());
            }
        }
    }

    #[test]
    fn vector_and_portable_paths_give_the_same_bits() {
        let z: Vec<f64> = (0..1001).map(|i| (i as f64 - 500.0) * 0.037).collect();
        for act in [Activation::Tanh, Activation::Silu, Activation::Softplus] {
            for op in [Op::Value, Op::First, Op::Second, Op::ScaleByFirst] {
                let (mut a, mut b) = (vec![1.5; z.len()], vec![1.5; z.len()]);
                act.map(op, &z, &mut a);
                act.map_portable(op, &z, &mut b);
                assert!(
                    a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()),
                    "{act:?} {op:?}"
                );
                // And each element equals the scalar formula.
                let scalar = match op {
                    Op::Value => act.value(z[17]),
                    Op::First => act.first(z[17]),
                    Op::Second => act.second(z[17]),
                    Op::ScaleByFirst => 1.5 * act.first(z[17]),
                };
                assert_eq!(a[17].to_bits(), scalar.to_bits());
            }
        }
    }

    #[test]
    fn values_match_closed_forms() {
        for &z in &[-30.0, -2.0, -0.1, 0.0, 0.3, 3.0, 30.0] {
            assert!((Activation::Tanh.value(z) - f64::tanh(z)).abs() < 1e-15);
            assert!((Activation::Silu.value(z) - z / (1.0 + (-z).exp())).abs() < 1e-14);
            assert!((Activation::Softplus.value(z) - (1.0 + z.exp()).ln()).abs() < 1e-13);
        }
    }
}
