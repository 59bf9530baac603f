//! The statistics of the experiment tables (`jobs::experiment::statistics`) against closed
//! forms, hand enumeration and a second implementation: the reference values marked "scipy"
//! were computed with scipy 1.17.1 (`scipy.stats.ttest_ind(equal_var=False)`,
//! `mannwhitneyu`, `scipy.special`), written down once.

use limbic_harness::jobs::experiment::statistics::*;

fn close(a: f64, b: f64, tol: f64, what: &str) {
    assert!(
        (a - b).abs() <= tol * b.abs().max(1e-300),
        "{what}: {a} against {b}"
    );
}

#[test]
fn the_sample_deviation_divides_by_n_minus_one() {
    let (m, s) = mean_and_sample_std(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]);
    assert_eq!(m, 5.0);
    // Σ(x − 5)² = 32: the population deviation is 2, the sample one √(32/7).
    close(s, (32.0f64 / 7.0).sqrt(), 1e-15, "sample std");
    assert!(
        mean_and_sample_std(&[3.0]).1.is_nan(),
        "one value has no spread"
    );
}

#[test]
fn quantiles_interpolate_between_order_statistics() {
    let (median, q1, q3) = median_and_quartiles(&[7.0, 1.0, 3.0, 5.0]);
    // Sorted 1, 3, 5, 7: positions 1.5, 0.75 and 2.25.
    assert_eq!((median, q1, q3), (4.0, 2.5, 5.5));
    assert_eq!(median_and_quartiles(&[2.0, 9.0, 4.0]).0, 4.0);
}

#[test]
fn special_functions_meet_closed_forms_and_scipy() {
    // I_x(a, 1) = xᵃ and I_x(1, b) = 1 − (1 − x)ᵇ.
    close(
        regularized_incomplete_beta(0.3, 2.7, 1.0),
        0.3f64.powf(2.7),
        1e-12,
        "I(a,1)",
    );
    close(
        regularized_incomplete_beta(0.8, 1.0, 3.5),
        1.0 - 0.2f64.powf(3.5),
        1e-12,
        "I(1,b)",
    );
    // scipy.special.betainc
    close(
        regularized_incomplete_beta(0.3, 2.5, 0.5),
        0.018927124071945658,
        1e-12,
        "betainc",
    );
    close(
        regularized_incomplete_beta(0.62, 7.3, 4.1),
        0.4217838755249242,
        1e-12,
        "betainc",
    );
    close(
        regularized_incomplete_beta(0.01, 0.5, 12.0),
        0.37306529393795795,
        1e-12,
        "betainc",
    );
    // Γ(n) = (n − 1)!, Γ(½) = √π, and scipy.special.gammaln.
    close(ln_gamma(6.0), 120.0f64.ln(), 1e-14, "lnΓ(6)");
    close(
        ln_gamma(0.5),
        std::f64::consts::PI.sqrt().ln(),
        1e-13,
        "lnΓ(½)",
    );
    close(ln_gamma(0.3), 1.0957979948180756, 1e-13, "gammaln");
    close(ln_gamma(100.7), 362.3567752034306, 1e-14, "gammaln");
    // scipy.special.erfc: the Chebyshev fit's 1.2e-7.
    close(erfc(1.0), 0.15729920705028516, 1.2e-7, "erfc(1)");
    close(erfc(2.5), 0.00040695201744495886, 1.2e-7, "erfc(2.5)");
    close(erfc(-0.7), 1.6778011938374182, 1.2e-7, "erfc(−0.7)");
}

#[test]
fn students_t_meets_its_closed_forms() {
    for t in [0.0, 0.4, 1.0, 2.5, 12.0] {
        // One degree of freedom (Cauchy) and two.
        let one = 1.0 - 2.0 * f64::atan(t) / std::f64::consts::PI;
        close(student_t_two_sided(t, 1.0), one, 1e-12, "df 1");
        let two = 1.0 - t / (2.0 + t * t).sqrt();
        close(student_t_two_sided(t, 2.0), two, 1e-12, "df 2");
    }
    // 2 · scipy.stats.t.sf(2.3, 7.4): fractional degrees of freedom, as Welch's are.
    close(
        student_t_two_sided(2.3, 7.4),
        0.05302914225287356,
        1e-12,
        "df 7.4",
    );
}

const A: [f64; 5] = [-58.4, -61.2, -55.0, -70.3, -49.9];
const B: [f64; 6] = [-74.7, -80.1, -66.2, -90.5, -71.0, -77.7];

#[test]
fn welch_matches_scipy() {
    let w = welch_t(&A, &B).unwrap();
    close(w.statistic, 3.67969024462011, 1e-12, "t");
    close(w.df, 8.895042511309196, 1e-12, "df");
    close(w.p_value, 0.005180842316841883, 1e-10, "p");
    assert_eq!(w.n, (5, 6));
    assert!(welch_t(&[1.0], &B).is_none(), "one value");
    assert!(welch_t(&[1.0, 1.0], &[2.0, 2.0]).is_none(), "no spread");
}

#[test]
fn mann_whitney_is_exact_for_seed_counts() {
    // Every value of one sample below every value of the other: U = 0, and only the two
    // extreme splits of C(6, 3) = 20 are as far from the centre.
    let m = mann_whitney_u(&[1.0, 2.0, 3.0], &[4.0, 5.0, 6.0]).unwrap();
    assert_eq!((m.statistic, m.p_value, m.exact), (0.0, 0.1, true));
    // scipy's exact method (no ties).
    let m = mann_whitney_u(&A, &B).unwrap();
    assert_eq!(m.statistic, 29.0);
    close(m.p_value, 0.008658008658008658, 1e-12, "exact p");
    // With ties: midranks, and the share of the 462 splits found by enumerating them in
    // Python with scipy's rankdata: 79.
    let m = mann_whitney_u(&[1.0, 2.0, 2.0, 3.0, 5.0], &[2.0, 3.0, 3.0, 4.0, 6.0, 7.0]).unwrap();
    assert_eq!(m.statistic, 7.0);
    close(m.p_value, 79.0 / 462.0, 1e-12, "exact p with ties");
}

#[test]
// Normal draws rounded to 3 digits; −0.318 is one of them, not 1/π.
#[allow(clippy::approx_constant)]
fn mann_whitney_falls_back_on_the_normal_approximation() {
    let x = [
        0.346, 0.822, 0.33, -1.303, 0.905, 0.446, -0.537, 0.581, 0.365, 0.294, 0.028, 0.547,
        -0.736, -0.163, -0.482, 0.599, 0.04, -0.292, -0.782, -0.257, 0.008, -0.276, 1.294, 1.007,
        -2.711, -1.889, -0.175, -0.422, 0.214, 0.217,
    ];
    let y = [
        2.618, -0.612, 0.122, 2.543, 1.147, 1.163, -0.014, -1.148, 0.667, 0.609, -0.727, -0.183,
        0.428, -0.445, 0.402, 0.595, 0.536, -0.006, 1.094, 1.391, 0.821, -0.318, 1.232, -0.001,
        1.379,
    ];
    let m = mann_whitney_u(&x, &y).unwrap();
    assert!(!m.exact, "C(55, 30) splits are too many to enumerate");
    assert_eq!(m.statistic, 250.0);
    // scipy, method="asymptotic" with the continuity correction; erfc's 1.2e-7.
    close(m.p_value, 0.03534059796598986, 1e-6, "asymptotic p");
}

#[test]
fn the_bootstrap_interval_is_reproducible_and_calibrated() {
    let v = [3.0, 1.0, 4.0, 1.0, 5.0, 9.0, 2.0, 6.0];
    let a = bootstrap_mean_interval(&v, 0.95, 5_000, 7);
    assert_eq!(
        a,
        bootstrap_mean_interval(&v, 0.95, 5_000, 7),
        "same seed, same interval"
    );
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    assert!(a.0 < mean && mean < a.1, "{a:?} around {mean}");
    assert_eq!(bootstrap_mean_interval(&[2.5; 6], 0.95, 100, 1), (2.5, 2.5));
    // A large sample: the interval approaches mean ± 1.96 s/√n.
    let mut rng = limbic::Rng::seed_from_u64(11);
    let big: Vec<f64> = (0..2_000).map(|_| 10.0 + 3.0 * rng.normal()).collect();
    let (m, s) = mean_and_sample_std(&big);
    let (lo, hi) = bootstrap_mean_interval(&big, 0.95, 4_000, 3);
    let half = 1.96 * s / (big.len() as f64).sqrt();
    close(hi - lo, 2.0 * half, 0.08, "width");
    close(0.5 * (lo + hi), m, 0.002, "centre");
}

#[test]
fn the_bootstrap_interval_of_a_difference_is_reproducible_and_calibrated() {
    let (a, b) = ([3.0, 1.0, 4.0, 1.0, 5.0], [9.0, 2.0, 6.0, 5.0, 3.0]);
    let i = bootstrap_difference_interval(&a, &b, 0.95, 5_000, 7);
    assert_eq!(i, bootstrap_difference_interval(&a, &b, 0.95, 5_000, 7));
    assert!(i.0 < -2.2 && -2.2 < i.1, "{i:?} around the difference −2.2");
    // A constant second sample shifts the first one's interval by its value, draw for draw.
    assert_eq!(
        bootstrap_difference_interval(&[2.5; 4], &[1.0; 3], 0.95, 100, 1),
        (1.5, 1.5)
    );
    // Large samples: the interval approaches d ± 1.96 √(s_a²/n_a + s_b²/n_b).
    let mut rng = limbic::Rng::seed_from_u64(12);
    let big_a: Vec<f64> = (0..1_500).map(|_| 10.0 + 3.0 * rng.normal()).collect();
    let big_b: Vec<f64> = (0..1_000).map(|_| 7.0 + 2.0 * rng.normal()).collect();
    let ((ma, sa), (mb, sb)) = (mean_and_sample_std(&big_a), mean_and_sample_std(&big_b));
    let (lo, hi) = bootstrap_difference_interval(&big_a, &big_b, 0.95, 4_000, 3);
    let half = 1.96 * (sa * sa / 1_500.0 + sb * sb / 1_000.0).sqrt();
    close(hi - lo, 2.0 * half, 0.08, "width");
    close(0.5 * (lo + hi), ma - mb, 0.01, "centre");
}
