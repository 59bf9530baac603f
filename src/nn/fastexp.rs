//! A branch-free `exp` that the compiler can vectorise.
//!
//! Hidden-layer activations (SiLU, tanh, softplus) need one `exp` per unit; with libm's scalar
//! `exp` they cost more than the matrix products of a 200-wide layer at small batches. This one
//! is Cody–Waite range reduction `x = k ln2 + r`, |r| ≤ ln2/2, a degree-13 Taylor polynomial for
//! e^r (truncation error < 2e-17 relative) evaluated by Estrin's scheme and the exponent bits of 2^k written directly. Its
//! accuracy is checked against `f64::exp` in the tests (a few ulp), and it is deterministic:
//! the same bits on every run.

const LOG2_E: f64 = std::f64::consts::LOG2_E;
const LN2_HI: f64 = 6.931_471_803_691_238e-1;
const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
/// 1.5 · 2^52: adding it rounds to the nearest integer and leaves that integer in the low
/// mantissa bits, avoiding a float→int conversion that would block vectorisation.
const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;
/// Inputs are clamped here: e^-708 is the smallest normal result, e^709 the largest finite.
const LO: f64 = -708.0;
const HI: f64 = 709.0;

#[inline(always)]
pub fn exp(x: f64) -> f64 {
    let x = if x < LO { LO } else { x };
    let x = if x > HI { HI } else { x };
    let shifted = x * LOG2_E + ROUND_MAGIC;
    let k = shifted - ROUND_MAGIC;
    let r = (x - k * LN2_HI) - k * LN2_LO;
    // sum_{i=0}^{13} r^i / i! by Estrin's scheme: the terms are combined in a tree rather
    // than Horner's chain, so the dependency depth is ~5 multiply-adds instead of 13 and
    // consecutive elements overlap in the pipeline.
    let r2 = r * r;
    let r4 = r2 * r2;
    let r8 = r4 * r4;
    let q0 = 1.0 + r;
    let q1 = 1.0 / 2.0 + r * (1.0 / 6.0);
    let q2 = 1.0 / 24.0 + r * (1.0 / 120.0);
    let q3 = 1.0 / 720.0 + r * (1.0 / 5_040.0);
    let q4 = 1.0 / 40_320.0 + r * (1.0 / 362_880.0);
    let q5 = 1.0 / 3_628_800.0 + r * (1.0 / 39_916_800.0);
    let q6 = 1.0 / 479_001_600.0 + r * (1.0 / 6_227_020_800.0);
    let s0 = q0 + r2 * q1;
    let s1 = q2 + r2 * q3;
    let s2 = q4 + r2 * q5;
    let t0 = s0 + r4 * s1;
    let t1 = s2 + r4 * q6;
    let p = t0 + r8 * t1;
    // The integer k sits in the low bits of `shifted`; add the exponent bias and move it into
    // the exponent field (k ∈ [-1022, 1023] after the clamp, so this is a normal number).
    let bits = (shifted.to_bits().wrapping_add(1023)) << 52;
    p * f64::from_bits(bits)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_libm_to_a_few_ulp() {
        let mut worst: f64 = 0.0;
        let mut x = -700.0;
        while x < 700.0 {
            let (a, b) = (exp(x), x.exp());
            worst = worst.max(((a - b) / b).abs());
            x += 0.0137;
        }
        for &x in &[
            0.0, 1e-300, -1e-300, 1e-9, -1e-9, 0.5, -0.5, 1.0, 20.0, -20.0,
        ] {
            let (a, b) = (exp(x), f64::exp(x));
            worst = worst.max(((a - b) / b).abs());
        }
        assert!(worst < 1e-15, "worst relative error {worst}");
    }

    #[test]
    fn saturates_instead_of_overflowing() {
        assert!(exp(1e6).is_finite());
        assert!(exp(-1e6) > 0.0);
        assert!(exp(-1e6) < 1e-300);
    }
}
