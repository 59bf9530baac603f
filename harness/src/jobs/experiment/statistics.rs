//! How sure a comparison over seeds is: the sample mean and deviation, a percentile-bootstrap
//! interval of the mean, median and quartiles, and two two-sided tests of one row against a
//! reference row — Welch's t (unequal variances) and the Mann–Whitney U (ranks, exact for the
//! small seed counts of the experiments).
//!
//! Every function is deterministic: the bootstrap draws from a seeded [`Rng`], so a table
//! recomputed from the same data gives the same digits.

use limbic::Rng;

/// The resamples of [`bootstrap_mean_interval`] used by the tables.
pub const BOOTSTRAP_RESAMPLES: usize = 10_000;
/// Its generator's seed (part of what makes a table reproducible).
pub const BOOTSTRAP_SEED: u64 = 25;

/// Mean and sample standard deviation (divides by n − 1; NaN for fewer than two values).
pub fn mean_and_sample_std(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    if v.len() < 2 {
        return (mean, f64::NAN);
    }
    let ss = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>();
    (mean, (ss / (n - 1.0)).sqrt())
}

/// The q-quantile (0 ≤ q ≤ 1) of sorted values by linear interpolation between order
/// statistics (Hyndman & Fan's type 7, numpy's and R's default).
pub fn quantile_sorted(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let h = (sorted.len() - 1) as f64 * q.clamp(0.0, 1.0);
    let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

/// Median and the first and third quartiles.
pub fn median_and_quartiles(v: &[f64]) -> (f64, f64, f64) {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    (
        quantile_sorted(&s, 0.5),
        quantile_sorted(&s, 0.25),
        quantile_sorted(&s, 0.75),
    )
}

/// The percentile bootstrap interval of the mean at `level` (e.g. 0.95): the means of
/// `resamples` resamples with replacement, drawn from `Rng::seed_from_u64(seed)`, and their
/// (1 − level)/2 and (1 + level)/2 quantiles.
pub fn bootstrap_mean_interval(v: &[f64], level: f64, resamples: usize, seed: u64) -> (f64, f64) {
    if v.is_empty() || resamples == 0 {
        return (f64::NAN, f64::NAN);
    }
    let mut rng = Rng::seed_from_u64(seed);
    let mut means: Vec<f64> = (0..resamples)
        .map(|_| (0..v.len()).map(|_| v[rng.below(v.len())]).sum::<f64>() / v.len() as f64)
        .collect();
    means.sort_by(f64::total_cmp);
    let tail = (1.0 - level) / 2.0;
    (
        quantile_sorted(&means, tail),
        quantile_sorted(&means, 1.0 - tail),
    )
}

/// The percentile bootstrap interval at `level` of the difference of means mean(a) − mean(b)
/// of two independent samples: each resample redraws a and b with replacement, each from its
/// own values (a first, then b, from `Rng::seed_from_u64(seed)`).
pub fn bootstrap_difference_interval(
    a: &[f64],
    b: &[f64],
    level: f64,
    resamples: usize,
    seed: u64,
) -> (f64, f64) {
    if a.is_empty() || b.is_empty() || resamples == 0 {
        return (f64::NAN, f64::NAN);
    }
    let mut rng = Rng::seed_from_u64(seed);
    let mut resampled_mean =
        |v: &[f64]| (0..v.len()).map(|_| v[rng.below(v.len())]).sum::<f64>() / v.len() as f64;
    let mut differences: Vec<f64> = (0..resamples)
        .map(|_| resampled_mean(a) - resampled_mean(b))
        .collect();
    differences.sort_by(f64::total_cmp);
    let tail = (1.0 - level) / 2.0;
    (
        quantile_sorted(&differences, tail),
        quantile_sorted(&differences, 1.0 - tail),
    )
}

/// A two-sided test's outcome.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TestOutcome {
    /// Welch: t; Mann–Whitney: U of the first sample.
    pub statistic: f64,
    /// Welch: the Welch–Satterthwaite degrees of freedom; Mann–Whitney: NaN.
    pub df: f64,
    pub p_value: f64,
    /// The two sample sizes.
    pub n: (usize, usize),
    /// Mann–Whitney: whether p is exact (every split enumerated) or the normal approximation.
    pub exact: bool,
}

/// Welch's two-sided t test of mean(a) = mean(b). None when it is undefined: fewer than two
/// values on a side, or no spread on either.
pub fn welch_t(a: &[f64], b: &[f64]) -> Option<TestOutcome> {
    if a.len() < 2 || b.len() < 2 {
        return None;
    }
    let (ma, sa) = mean_and_sample_std(a);
    let (mb, sb) = mean_and_sample_std(b);
    let (va, vb) = (sa * sa / a.len() as f64, sb * sb / b.len() as f64);
    if va + vb == 0.0 {
        return None;
    }
    let t = (ma - mb) / (va + vb).sqrt();
    let df =
        (va + vb).powi(2) / (va * va / (a.len() as f64 - 1.0) + vb * vb / (b.len() as f64 - 1.0));
    Some(TestOutcome {
        statistic: t,
        df,
        p_value: student_t_two_sided(t, df),
        n: (a.len(), b.len()),
        exact: true,
    })
}

/// P(|T| ≥ |t|) for Student's t with `df` degrees of freedom: I_{df/(df+t²)}(df/2, 1/2).
pub fn student_t_two_sided(t: f64, df: f64) -> f64 {
    if !t.is_finite() {
        return if t.is_nan() { f64::NAN } else { 0.0 };
    }
    regularized_incomplete_beta(df / (df + t * t), 0.5 * df, 0.5)
}

/// The most splits [`mann_whitney_u`] enumerates for an exact p (10 against 10 seeds:
/// C(20, 10) = 184 756).
const EXACT_SPLITS: f64 = 250_000.0;

/// The Mann–Whitney U test, two-sided, with midranks for ties. Exact — the share of all
/// C(na + nb, na) ways of splitting the pooled values whose U lies at least as far from
/// na·nb/2 as the observed one — when there are at most 250 000 splits; otherwise the normal
/// approximation with the tie and continuity corrections.
pub fn mann_whitney_u(a: &[f64], b: &[f64]) -> Option<TestOutcome> {
    let (na, nb) = (a.len(), b.len());
    if na == 0 || nb == 0 {
        return None;
    }
    let pooled: Vec<f64> = a.iter().chain(b).copied().collect();
    let ranks = midranks(&pooled);
    let u_of = |first: &[usize]| {
        first.iter().map(|&i| ranks[i]).sum::<f64>() - (na * (na + 1)) as f64 / 2.0
    };
    let first: Vec<usize> = (0..na).collect();
    let u = u_of(&first);
    let centre = (na * nb) as f64 / 2.0;
    let distance = (u - centre).abs();
    if binomial(na + nb, na) <= EXACT_SPLITS {
        let (mut extreme, mut total) = (0u64, 0u64);
        let mut split: Vec<usize> = (0..na).collect();
        loop {
            total += 1;
            // Ranks are multiples of ½, so U's distances compare exactly up to rounding.
            if (u_of(&split) - centre).abs() >= distance - 1e-9 {
                extreme += 1;
            }
            if !next_combination(&mut split, na + nb) {
                break;
            }
        }
        return Some(TestOutcome {
            statistic: u,
            df: f64::NAN,
            p_value: extreme as f64 / total as f64,
            n: (na, nb),
            exact: true,
        });
    }
    let n = (na + nb) as f64;
    let ties = tie_term(&pooled);
    let variance = (na * nb) as f64 / 12.0 * ((n + 1.0) - ties / (n * (n - 1.0)));
    let z = ((distance - 0.5).max(0.0)) / variance.sqrt();
    Some(TestOutcome {
        statistic: u,
        df: f64::NAN,
        p_value: erfc(z / std::f64::consts::SQRT_2).min(1.0),
        n: (na, nb),
        exact: false,
    })
}

/// 1-based ranks with ties given the mean of the ranks they span.
fn midranks(v: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..v.len()).collect();
    order.sort_by(|&i, &j| v[i].total_cmp(&v[j]));
    let mut ranks = vec![0.0; v.len()];
    let mut i = 0;
    while i < order.len() {
        let mut j = i;
        while j + 1 < order.len() && v[order[j + 1]] == v[order[i]] {
            j += 1;
        }
        let rank = (i + j) as f64 / 2.0 + 1.0;
        for &k in &order[i..=j] {
            ranks[k] = rank;
        }
        i = j + 1;
    }
    ranks
}

/// Σ (t³ − t) over the groups of tied values.
fn tie_term(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let mut sum = 0.0;
    let mut i = 0;
    while i < s.len() {
        let mut j = i;
        while j + 1 < s.len() && s[j + 1] == s[i] {
            j += 1;
        }
        let t = (j - i + 1) as f64;
        sum += t * t * t - t;
        i = j + 1;
    }
    sum
}

/// The next k-subset of 0..n in lexicographic order; false after the last.
fn next_combination(c: &mut [usize], n: usize) -> bool {
    let k = c.len();
    for i in (0..k).rev() {
        if c[i] < n - k + i {
            c[i] += 1;
            for j in i + 1..k {
                c[j] = c[j - 1] + 1;
            }
            return true;
        }
    }
    false
}

fn binomial(n: usize, k: usize) -> f64 {
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

/// ln Γ(x) for x > 0 (Lanczos, g = 7, nine terms; relative error below 1e-14).
pub fn ln_gamma(x: f64) -> f64 {
    const G: f64 = 7.0;
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection: Γ(x) Γ(1 − x) = π / sin(πx).
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = C[0];
    for (i, &c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    let t = x + G + 0.5;
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// I_x(a, b), the regularised incomplete beta function, by its continued fraction (modified
/// Lentz), on the side of x where it converges fast.
pub fn regularized_incomplete_beta(x: f64, a: f64, b: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let front =
        (ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln()).exp();
    if x < (a + 1.0) / (a + b + 2.0) {
        front * beta_fraction(x, a, b) / a
    } else {
        1.0 - front * beta_fraction(1.0 - x, b, a) / b
    }
}

fn beta_fraction(x: f64, a: f64, b: f64) -> f64 {
    const TINY: f64 = 1e-300;
    let mut c = 1.0;
    let mut d = 1.0 - (a + b) * x / (a + 1.0);
    d = 1.0 / if d.abs() < TINY { TINY } else { d };
    let mut h = d;
    for m in 1..=300 {
        let m = m as f64;
        for numerator in [
            m * (b - m) * x / ((a + 2.0 * m - 1.0) * (a + 2.0 * m)),
            -(a + m) * (a + b + m) * x / ((a + 2.0 * m) * (a + 2.0 * m + 1.0)),
        ] {
            d = 1.0 + numerator * d;
            d = 1.0 / if d.abs() < TINY { TINY } else { d };
            c = 1.0 + numerator / c;
            if c.abs() < TINY {
                c = TINY;
            }
            h *= d * c;
        }
        if (d * c - 1.0).abs() < 1e-15 {
            break;
        }
    }
    h
}

/// The complementary error function: its Chebyshev fit (Numerical Recipes' `erfcc`, relative
/// error below 1.2e-7), enough for p-values.
pub fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let r = t * poly.exp();
    if x >= 0.0 {
        r
    } else {
        2.0 - r
    }
}
