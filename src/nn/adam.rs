//! Adam (Kingma & Ba 2015) with optional decoupled weight decay (AdamW).

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AdamConfig {
    pub learning_rate: f64,
    #[serde(default = "default_beta1")]
    pub beta1: f64,
    #[serde(default = "default_beta2")]
    pub beta2: f64,
    #[serde(default = "default_eps")]
    pub eps: f64,
    /// Decoupled decay: each step multiplies the weights by (1 − lr · weight_decay).
    #[serde(default)]
    pub weight_decay: f64,
}

fn default_beta1() -> f64 {
    0.9
}
fn default_beta2() -> f64 {
    0.999
}
fn default_eps() -> f64 {
    1e-8
}

impl AdamConfig {
    pub fn with_learning_rate(learning_rate: f64) -> Self {
        AdamConfig {
            learning_rate,
            beta1: default_beta1(),
            beta2: default_beta2(),
            eps: default_eps(),
            weight_decay: 0.0,
        }
    }

    /// The scalars of step `t` (1-based): what every backend's update multiplies by.
    pub fn step_scalars(&self, t: u64) -> StepScalars {
        let bc1 = 1.0 - self.beta1.powf(t as f64);
        StepScalars {
            step_size: self.learning_rate / bc1,
            bc2: 1.0 - self.beta2.powf(t as f64),
            decay: 1.0 - self.learning_rate * self.weight_decay,
        }
    }
}

/// What an Adam step multiplies by ([`AdamConfig::step_scalars`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepScalars {
    /// lr / (1 − β₁ᵗ).
    pub step_size: f64,
    /// 1 − β₂ᵗ.
    pub bc2: f64,
    /// 1 − lr · weight_decay.
    pub decay: f64,
}

/// Optimiser state: the moment estimates are part of what a checkpoint saves.
#[derive(Debug, Clone, PartialEq)]
pub struct Adam {
    pub config: AdamConfig,
    pub step: u64,
    pub m: Vec<f64>,
    pub v: Vec<f64>,
}

impl Adam {
    pub fn new(config: AdamConfig, n_params: usize) -> Self {
        // Zeros written rather than mapped lazily (`vec![0.0; n]` would take zeroed pages from
        // the system that fault on first write): the moments are written at the first step
        // anyway, and a background learning's copy into them must not fault in the caller.
        let zeros = |n: usize| {
            let mut v = Vec::with_capacity(n);
            v.resize(n, 0.0);
            v
        };
        Adam {
            config,
            step: 0,
            m: zeros(n_params),
            v: zeros(n_params),
        }
    }

    pub fn update(&mut self, params: &mut [f64], grad: &[f64]) {
        assert_eq!(params.len(), grad.len());
        let (m, v, s) = self.next_step(params.len());
        #[cfg(target_arch = "x86_64")]
        if super::kernel::vector_paths() {
            if std::arch::is_x86_feature_detected!("avx512f") {
                // SAFETY: the CPU supports AVX-512F, checked just above.
                return unsafe { update_avx512(params, grad, m, v, s) };
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU supports AVX2, checked just above.
                return unsafe { update_avx2(params, grad, m, v, s) };
            }
        }
        update_elements(params, grad, m, v, s)
    }

    /// [`Adam::update`] from an f32 gradient (widened exactly, so the parameters get the bits
    /// of the update from a widened copy), also writing the new parameters rounded to f32
    /// (`rounded`): one pass over the parameters where f32 training would otherwise make
    /// three. The step stays in f64: the master weights' precision.
    pub fn update_rounding(&mut self, params: &mut [f64], grad: &[f32], rounded: &mut [f32]) {
        assert_eq!(params.len(), grad.len());
        assert_eq!(params.len(), rounded.len());
        let (m, v, s) = self.next_step(params.len());
        #[cfg(target_arch = "x86_64")]
        if super::kernel::vector_paths() {
            if std::arch::is_x86_feature_detected!("avx512f") {
                // SAFETY: the CPU supports AVX-512F, checked just above.
                return unsafe { update_rounding_avx512(params, grad, m, v, rounded, s) };
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU supports AVX2, checked just above.
                return unsafe { update_rounding_avx2(params, grad, m, v, rounded, s) };
            }
        }
        update_rounding_elements(params, grad, m, v, rounded, s)
    }

    /// Counts the step; the moments and this step's scalars.
    fn next_step(&mut self, n: usize) -> (&mut [f64], &mut [f64], Scalars) {
        assert_eq!(n, self.m.len());
        let c = self.config;
        self.step += 1;
        let StepScalars {
            step_size,
            bc2,
            decay,
        } = c.step_scalars(self.step);
        let scalars = (c.beta1, c.beta2, c.eps, step_size, bc2, decay);
        (&mut self.m, &mut self.v, scalars)
    }
}

type Scalars = (f64, f64, f64, f64, f64, f64);

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn update_avx2(p: &mut [f64], g: &[f64], m: &mut [f64], v: &mut [f64], s: Scalars) {
    update_elements(p, g, m, v, s)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn update_rounding_avx2(
    p: &mut [f64],
    g: &[f32],
    m: &mut [f64],
    v: &mut [f64],
    r: &mut [f32],
    s: Scalars,
) {
    update_rounding_elements(p, g, m, v, r, s)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn update_avx512(p: &mut [f64], g: &[f64], m: &mut [f64], v: &mut [f64], s: Scalars) {
    update_elements(p, g, m, v, s)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn update_rounding_avx512(
    p: &mut [f64],
    g: &[f32],
    m: &mut [f64],
    v: &mut [f64],
    r: &mut [f32],
    s: Scalars,
) {
    update_rounding_elements(p, g, m, v, r, s)
}

/// One Adam step of one element. Each element sees the same IEEE operations in any vector
/// width (no fused multiply-add), so every path gives the same bits.
#[inline(always)]
fn step_element(p: &mut f64, g: f64, m: &mut f64, v: &mut f64, s: Scalars) {
    let (b1, b2, eps, step_size, bc2, decay) = s;
    *m = b1 * *m + (1.0 - b1) * g;
    *v = b2 * *v + (1.0 - b2) * g * g;
    let denom = (*v / bc2).sqrt() + eps;
    *p = *p * decay - step_size * *m / denom;
}

/// Iterators rather than indices so that the loop vectorises.
#[inline(always)]
fn update_elements(p: &mut [f64], g: &[f64], m: &mut [f64], v: &mut [f64], s: Scalars) {
    for (((p, &g), m), v) in p.iter_mut().zip(g).zip(m.iter_mut()).zip(v.iter_mut()) {
        step_element(p, g, m, v, s);
    }
}

#[inline(always)]
fn update_rounding_elements(
    p: &mut [f64],
    g: &[f32],
    m: &mut [f64],
    v: &mut [f64],
    r: &mut [f32],
    s: Scalars,
) {
    let moments = m.iter_mut().zip(v.iter_mut());
    for (((p, &g), (m, v)), r) in p.iter_mut().zip(g).zip(moments).zip(r.iter_mut()) {
        step_element(p, g as f64, m, v, s);
        *r = *p as f32;
    }
}

impl crate::persist::Snapshot for Adam {
    fn save(&self, w: &mut crate::persist::Writer) {
        w.u64(self.step);
        w.f64s(&self.m);
        w.f64s(&self.v);
    }
    fn restore(
        &mut self,
        r: &mut crate::persist::Reader<'_>,
    ) -> Result<(), crate::error::PersistError> {
        self.step = r.u64()?;
        r.f64s_into("Adam first moments", &mut self.m)?;
        r.f64s_into("Adam second moments", &mut self.v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_step_moves_each_weight_by_the_learning_rate() {
        // With bias correction, Adam's first step is lr · sign(g) (up to eps).
        let mut adam = Adam::new(AdamConfig::with_learning_rate(0.1), 3);
        let mut p = vec![1.0, 1.0, 1.0];
        adam.update(&mut p, &[2.0, -0.5, 1e-3]);
        for (pi, e) in p.iter().zip([0.9, 1.1, 0.9]) {
            assert!((pi - e).abs() < 1e-6, "{p:?}");
        }
    }

    #[test]
    fn the_step_from_an_f32_gradient_has_the_bits_of_the_step_from_its_widened_copy() {
        let n = 37; // a vector remainder too
        let config = AdamConfig {
            weight_decay: 0.01,
            ..AdamConfig::with_learning_rate(1e-3)
        };
        let (mut a, mut b) = (Adam::new(config, n), Adam::new(config, n));
        let mut p: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut q = p.clone();
        let mut rounded = vec![0.0f32; n];
        for step in 0..3 {
            let g32: Vec<f32> = (0..n).map(|i| ((i + step) as f32 * 0.71).cos()).collect();
            let g64: Vec<f64> = g32.iter().map(|&g| g as f64).collect();
            a.update(&mut p, &g64);
            b.update_rounding(&mut q, &g32, &mut rounded);
        }
        assert_eq!(p, q);
        assert_eq!((&a.m, &a.v), (&b.m, &b.v));
        assert!(rounded.iter().zip(&q).all(|(&r, &x)| r == x as f32));
    }

    #[test]
    fn the_vector_paths_give_the_bits_of_the_element_loop() {
        let n = 1003; // every vector width's remainder
        let config = AdamConfig {
            weight_decay: 0.01,
            ..AdamConfig::with_learning_rate(1e-3)
        };
        let mut dispatched = Adam::new(config, n);
        let (mut m, mut v) = (vec![0.0; n], vec![0.0; n]);
        let mut p: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut q = p.clone();
        let (mut rounded, mut r) = (vec![0.0f32; n], vec![0.0f32; n]);
        for step in 0..4u64 {
            let g32: Vec<f32> = (0..n)
                .map(|i| ((i as u64 + step) as f32 * 0.71).cos())
                .collect();
            let scalars = |t: u64| {
                let s = config.step_scalars(t);
                let (b1, b2, eps) = (config.beta1, config.beta2, config.eps);
                (b1, b2, eps, s.step_size, s.bc2, s.decay)
            };
            if step % 2 == 0 {
                let g64: Vec<f64> = g32.iter().map(|&g| g as f64 * 1.3).collect();
                dispatched.update(&mut p, &g64);
                update_elements(&mut q, &g64, &mut m, &mut v, scalars(step + 1));
            } else {
                dispatched.update_rounding(&mut p, &g32, &mut rounded);
                update_rounding_elements(&mut q, &g32, &mut m, &mut v, &mut r, scalars(step + 1));
                assert!(rounded
                    .iter()
                    .zip(&r)
                    .all(|(a, b)| a.to_bits() == b.to_bits()));
            }
            assert!(p.iter().zip(&q).all(|(a, b)| a.to_bits() == b.to_bits()));
            assert!(dispatched
                .m
                .iter()
                .zip(&m)
                .all(|(a, b)| a.to_bits() == b.to_bits()));
            assert!(dispatched
                .v
                .iter()
                .zip(&v)
                .all(|(a, b)| a.to_bits() == b.to_bits()));
        }
    }

    #[test]
    fn minimises_a_quadratic() {
        let mut adam = Adam::new(AdamConfig::with_learning_rate(0.05), 2);
        let mut p = vec![3.0, -2.0];
        for _ in 0..2000 {
            let g = [2.0 * (p[0] - 1.0), 8.0 * (p[1] + 0.5)];
            adam.update(&mut p, &g);
        }
        assert!(
            (p[0] - 1.0).abs() < 1e-3 && (p[1] + 0.5).abs() < 1e-3,
            "{p:?}"
        );
    }
}
