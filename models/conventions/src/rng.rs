//! The one source of randomness in limbic.
//!
//! Every random draw (weight initialisation, minibatch shuffles, particles, exploration) comes
//! from an [`Rng`] that the caller owns and can save: the whole generator state is four `u64`s,
//! so a restored controller continues with exactly the draws it would have made. The algorithm
//! is xoshiro256++ (Blackman & Vigna 2019), seeded through SplitMix64 as its authors recommend;
//! it is written out here rather than taken from a crate so that its output — and therefore every
//! saved experiment — can never change under a dependency upgrade.

use serde::{Deserialize, Serialize};

/// xoshiro256++ with a Box–Muller normal sampler (the spare normal is part of the state).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Rng {
    s: [u64; 4],
    spare_normal: Option<f64>,
}

fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl Rng {
    /// A generator whose whole future is fixed by `seed`.
    pub fn seed_from_u64(seed: u64) -> Self {
        let mut sm = seed;
        let s = [
            splitmix64(&mut sm),
            splitmix64(&mut sm),
            splitmix64(&mut sm),
            splitmix64(&mut sm),
        ];
        Rng {
            s,
            spare_normal: None,
        }
    }

    /// A stream of its own for one part of a controller, fixed by `seed` and the part's `name`
    /// and independent of `seed_from_u64(seed)`'s: a part that only some configurations have
    /// (the amygdala of the emotion-modulated controller) draws from it, so that every
    /// configuration's main stream, and so its initial networks and warm-up, are the same for a
    /// seed (common random numbers: methods compared seed by seed start alike).
    pub fn named_stream(seed: u64, name: &str) -> Rng {
        // FNV-1a of the name, mixed with the seed through SplitMix64.
        let tag = name.bytes().fold(0xCBF2_9CE4_8422_2325u64, |h, b| {
            (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01B3)
        });
        let mut mixed = seed ^ tag;
        Rng::seed_from_u64(splitmix64(&mut mixed))
    }

    /// An independent stream for a sub-task (e.g. one per ensemble member), derived from this
    /// generator's next output so that the parent stays reproducible.
    pub fn fork(&mut self) -> Rng {
        Rng::seed_from_u64(self.next_u64())
    }

    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[0].wrapping_add(s[3]).rotate_left(23).wrapping_add(s[0]);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// Uniform in [0, 1) with 53 random bits.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [lo, hi).
    pub fn uniform_in(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// Uniform integer in 0..n (n > 0), by Lemire's nearly-divisionless rejection.
    pub fn below(&mut self, n: usize) -> usize {
        assert!(n > 0, "Rng::below(0)");
        let n = n as u64;
        loop {
            let m = (self.next_u64() as u128) * (n as u128);
            let low = m as u64;
            if low >= n.wrapping_neg() % n {
                return (m >> 64) as usize;
            }
        }
    }

    /// Standard normal draw (Box–Muller; both values of a pair are used).
    pub fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare_normal.take() {
            return z;
        }
        // 1 - uniform() is in (0, 1], so the log is finite.
        let r = (-2.0 * (1.0 - self.uniform()).ln()).sqrt();
        let phi = std::f64::consts::TAU * self.uniform();
        self.spare_normal = Some(r * phi.sin());
        r * phi.cos()
    }

    /// Fisher–Yates shuffle.
    pub fn shuffle<T>(&mut self, items: &mut [T]) {
        for i in (1..items.len()).rev() {
            let j = self.below(i + 1);
            items.swap(i, j);
        }
    }

    /// The raw state, for binary checkpoints.
    pub fn state(&self) -> ([u64; 4], Option<f64>) {
        (self.s, self.spare_normal)
    }

    /// Rebuild a generator from [`Rng::state`]. An all-zero state is the one state xoshiro can
    /// never leave, so it is refused.
    pub fn from_state(s: [u64; 4], spare_normal: Option<f64>) -> Option<Rng> {
        if s == [0; 4] {
            return None;
        }
        Some(Rng { s, spare_normal })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reference_output_of_xoshiro256plusplus() {
        // First outputs of the reference C implementation for state s = {1, 2, 3, 4}.
        let mut rng = Rng::from_state([1, 2, 3, 4], None).unwrap();
        let expected: [u64; 3] = [41943041, 58720359, 3588806011781223];
        for e in expected {
            assert_eq!(rng.next_u64(), e);
        }
    }

    #[test]
    fn a_named_stream_is_fixed_by_seed_and_name_and_apart_from_the_main_stream() {
        let first = |mut r: Rng| (0..4).map(|_| r.next_u64()).collect::<Vec<_>>();
        let a = first(Rng::named_stream(5, "amygdala"));
        assert_eq!(a, first(Rng::named_stream(5, "amygdala")));
        assert_ne!(a, first(Rng::named_stream(6, "amygdala")));
        assert_ne!(a, first(Rng::named_stream(5, "other")));
        let main = first(Rng::seed_from_u64(5));
        assert!(a.iter().all(|x| !main.contains(x)));
    }

    #[test]
    fn normal_moments_and_uniform_range() {
        let mut rng = Rng::seed_from_u64(7);
        let n = 200_000;
        let (mut s1, mut s2) = (0.0, 0.0);
        for _ in 0..n {
            let z = rng.normal();
            s1 += z;
            s2 += z * z;
            let u = rng.uniform();
            assert!((0.0..1.0).contains(&u));
        }
        let mean = s1 / n as f64;
        let var = s2 / n as f64 - mean * mean;
        assert!(mean.abs() < 0.01, "mean {mean}");
        assert!((var - 1.0).abs() < 0.01, "var {var}");
    }

    #[test]
    fn below_is_unbiased_enough_and_in_range() {
        let mut rng = Rng::seed_from_u64(3);
        let mut counts = [0usize; 5];
        for _ in 0..50_000 {
            counts[rng.below(5)] += 1;
        }
        for c in counts {
            assert!((c as f64 - 10_000.0).abs() < 400.0, "{counts:?}");
        }
    }

    #[test]
    fn state_round_trip_continues_the_stream() {
        let mut a = Rng::seed_from_u64(11);
        a.normal();
        let (s, spare) = a.state();
        let mut b = Rng::from_state(s, spare).unwrap();
        for _ in 0..10 {
            assert_eq!(a.normal().to_bits(), b.normal().to_bits());
        }
    }
}
