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

    /// a[i] = σ(z[i]); written as a plain loop per variant so it vectorises.
    pub fn apply(self, z: &[f64], a: &mut [f64]) {
        match self {
            Activation::Tanh => a
                .iter_mut()
                .zip(z)
                .for_each(|(a, &z)| *a = Self::Tanh.value(z)),
            Activation::Silu => a
                .iter_mut()
                .zip(z)
                .for_each(|(a, &z)| *a = Self::Silu.value(z)),
            Activation::Softplus => a
                .iter_mut()
                .zip(z)
                .for_each(|(a, &z)| *a = Self::Softplus.value(z)),
        }
    }

    /// d[i] *= σ'(z[i]) (the backward pass through the activation).
    pub fn scale_by_first(self, z: &[f64], d: &mut [f64]) {
        match self {
            Activation::Tanh => d
                .iter_mut()
                .zip(z)
                .for_each(|(d, &z)| *d *= Self::Tanh.first(z)),
            Activation::Silu => d
                .iter_mut()
                .zip(z)
                .for_each(|(d, &z)| *d *= Self::Silu.first(z)),
            Activation::Softplus => d
                .iter_mut()
                .zip(z)
                .for_each(|(d, &z)| *d *= Self::Softplus.first(z)),
        }
    }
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
    fn values_match_closed_forms() {
        for &z in &[-30.0, -2.0, -0.1, 0.0, 0.3, 3.0, 30.0] {
            assert!((Activation::Tanh.value(z) - f64::tanh(z)).abs() < 1e-15);
            assert!((Activation::Silu.value(z) - z / (1.0 + (-z).exp())).abs() < 1e-14);
            assert!((Activation::Softplus.value(z) - (1.0 + z.exp()).ln()).abs() < 1e-13);
        }
    }
}
