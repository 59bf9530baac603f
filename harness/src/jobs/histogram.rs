//! Durations counted in a fixed histogram: percentiles of any number of samples in constant
//! memory (a long soak must not grow by what it measures). Buckets are log-spaced, 100 per
//! decade from 0.1 µs to 1000 s, so a percentile is within 2.3% of the exact order statistic;
//! the maximum is kept exactly.

const PER_DECADE: f64 = 100.0;
const LOWEST_US: f64 = 0.1;
const BUCKETS: usize = 1000; // ten decades

#[derive(Debug, Clone)]
pub struct Histogram {
    counts: Vec<u64>,
    total: u64,
    max_us: f64,
}

impl Default for Histogram {
    fn default() -> Self {
        Histogram {
            counts: vec![0; BUCKETS],
            total: 0,
            max_us: 0.0,
        }
    }
}

impl Histogram {
    fn bucket(us: f64) -> usize {
        let b = ((us.max(LOWEST_US) / LOWEST_US).log10() * PER_DECADE).floor();
        (b.max(0.0) as usize).min(BUCKETS - 1)
    }

    /// The upper edge of bucket `b`, µs.
    fn upper(b: usize) -> f64 {
        LOWEST_US * 10f64.powf((b + 1) as f64 / PER_DECADE)
    }

    pub fn add(&mut self, us: f64) {
        self.counts[Self::bucket(us)] += 1;
        self.total += 1;
        self.max_us = self.max_us.max(us);
    }

    pub fn count(&self) -> u64 {
        self.total
    }

    pub fn max(&self) -> f64 {
        self.max_us
    }

    /// The q-quantile (0 ≤ q ≤ 1) as its bucket's upper edge (never above the maximum); 0 when
    /// empty.
    pub fn quantile(&self, q: f64) -> f64 {
        if self.total == 0 {
            return 0.0;
        }
        let rank = ((self.total - 1) as f64 * q.clamp(0.0, 1.0)).round() as u64;
        let mut seen = 0;
        for (b, &c) in self.counts.iter().enumerate() {
            seen += c;
            if seen > rank {
                return Self::upper(b).min(self.max_us);
            }
        }
        self.max_us
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_are_within_the_bucket_width_of_the_exact_ones() {
        let mut h = Histogram::default();
        let mut exact: Vec<f64> = (0..10_000)
            .map(|i| 5.0 * (1.0 + (i as f64 * 0.7).sin().abs() * 300.0))
            .collect();
        for &x in &exact {
            h.add(x);
        }
        exact.sort_by(f64::total_cmp);
        for q in [0.0, 0.1, 0.5, 0.9, 0.99, 1.0] {
            let e = exact[((exact.len() - 1) as f64 * q).round() as usize];
            let got = h.quantile(q);
            assert!(got >= e * 0.999 && got <= e * 1.024, "q {q}: {got} vs {e}");
        }
        assert_eq!(h.max(), exact[exact.len() - 1]);
        assert_eq!(h.count(), 10_000);
        assert_eq!(Histogram::default().quantile(0.5), 0.0);
    }
}
