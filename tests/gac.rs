//! The GAC guide policy: the dual's analytic gradient (eqs 60–61) and Hessian against finite
//! differences, the constraints at the optimum, and a second solver (ω eliminated in closed
//! form, η by bisection on KL = ε) for the optimum itself.

use limbic::gac::{make_negative_definite, GacConfig, GuideProblem};
use limbic::Rng;

const CFG: GacConfig = GacConfig {
    kl_bound: 1e-4,
    entropy_bound: 0.05,
    min_curvature: 1e-3,
};

/// Feasible guides: broad ones (each dimension's entropy ½ log(2πe σ²) ≥ 0.2 > κ, so only
/// the KL bound binds) and tight ones (H(πθ) just above κ, so the entropy bound binds too).
fn random_problem(rng: &mut Rng, m: usize) -> GuideProblem {
    let mut p = GuideProblem::new(m);
    let tight = rng.uniform() < 0.5;
    let log_2pi = (2.0 * std::f64::consts::PI).ln();
    let tight_sigma2 =
        ((2.0 * (CFG.entropy_bound + rng.uniform_in(1e-6, 1e-4))) / m as f64 - 1.0 - log_2pi).exp();
    for i in 0..m {
        p.mu[i] = rng.uniform_in(-0.5, 0.5);
        p.sigma2[i] = if tight {
            tight_sigma2
        } else {
            rng.uniform_in(0.09, 0.3)
        };
        p.g0[i] = 5.0 * rng.normal();
    }
    let a: Vec<f64> = (0..m * m).map(|_| rng.normal()).collect();
    for j in 0..m {
        for i in 0..m {
            p.h0[j * m + i] = -(0..m).map(|k| a[k * m + i] * a[k * m + j]).sum::<f64>() * 3.0;
        }
    }
    make_negative_definite(&mut p.h0, m, CFG.min_curvature);
    p
}

#[test]
fn dual_gradient_and_hessian_match_finite_differences() {
    let mut rng = Rng::seed_from_u64(31);
    for m in 1..=4 {
        for _ in 0..10 {
            let mut p = random_problem(&mut rng, m);
            let (eta, omega) = (rng.uniform_in(0.5, 50.0), rng.uniform_in(0.0, 20.0));
            let pt = p.dual(eta, omega, &CFG);
            let h = 1e-5 * eta.max(1.0);
            let fd_eta = (p.dual(eta + h, omega, &CFG).value - p.dual(eta - h, omega, &CFG).value)
                / (2.0 * h);
            let fd_omega = (p.dual(eta, omega + h, &CFG).value
                - p.dual(eta, omega - h, &CFG).value)
                / (2.0 * h);
            let rel = |a: f64, b: f64| (a - b).abs() / (1e-8 + b.abs());
            assert!(
                rel(pt.grad[0], fd_eta) < 1e-5,
                "m={m}: ∂g/∂η {} vs {fd_eta}",
                pt.grad[0]
            );
            assert!(
                rel(pt.grad[1], fd_omega) < 1e-5,
                "m={m}: ∂g/∂ω {} vs {fd_omega}",
                pt.grad[1]
            );
            let d_eta = |p: &mut GuideProblem, e: f64, o: f64| p.dual(e, o, &CFG).grad;
            let (gp, gm) = (d_eta(&mut p, eta + h, omega), d_eta(&mut p, eta - h, omega));
            let (gq, gn) = (d_eta(&mut p, eta, omega + h), d_eta(&mut p, eta, omega - h));
            assert!(
                rel(pt.hess[0], (gp[0] - gm[0]) / (2.0 * h)) < 1e-4,
                "∂²g/∂η²"
            );
            assert!(
                rel(pt.hess[1], (gq[0] - gn[0]) / (2.0 * h)) < 1e-4,
                "∂²g/∂η∂ω"
            );
            assert!(
                rel(pt.hess[2], (gq[1] - gn[1]) / (2.0 * h)) < 1e-4,
                "∂²g/∂ω²"
            );
        }
    }
}

/// Second solver: for fixed η the best ω makes H(π̂) = κ (or is 0), which has a closed form;
/// then η solves KL(η) = ε by bisection in log η (KL falls as η grows), or sits at its floor.
fn reference_duals(p: &mut GuideProblem, m: usize) -> (f64, f64) {
    let omega_for = |p: &mut GuideProblem, eta: f64| {
        // H = ½(m + m log 2π s + log|F|) = κ  ⇒  s = exp((2κ − m − log|F|)/m) / 2π
        let at_zero = p.dual(eta, 0.0, &CFG);
        if at_zero.entropy >= CFG.entropy_bound {
            return 0.0;
        }
        let log_det_f =
            2.0 * at_zero.entropy - m as f64 - m as f64 * ((2.0 * std::f64::consts::PI) * eta).ln();
        let s = ((2.0 * CFG.entropy_bound - m as f64 - log_det_f) / m as f64).exp()
            / (2.0 * std::f64::consts::PI);
        (s - eta).max(0.0)
    };
    let kl = |p: &mut GuideProblem, eta: f64| {
        let o = omega_for(p, eta);
        p.dual(eta, o, &CFG).kl
    };
    let (mut lo, mut hi) = (1e-10f64.ln(), 1e12f64.ln());
    if kl(p, lo.exp()) <= CFG.kl_bound {
        let e = lo.exp();
        return (e, omega_for(p, e));
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if kl(p, mid.exp()) > CFG.kl_bound {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let e = (0.5 * (lo + hi)).exp();
    (e, omega_for(p, e))
}

#[test]
fn the_optimum_satisfies_the_constraints_and_matches_a_second_solver() {
    let mut rng = Rng::seed_from_u64(32);
    let mut both_active = 0;
    for m in 1..=4 {
        for _ in 0..10 {
            let mut p = random_problem(&mut rng, m);
            let guide = p.solve(&CFG, (1.0, 0.0));
            assert!(
                guide.kl <= CFG.kl_bound * (1.0 + 1e-6),
                "KL {} > ε: {guide:?} grad {:?}",
                guide.kl,
                p.dual(guide.eta, guide.omega, &CFG).grad
            );
            assert!(
                guide.entropy >= CFG.entropy_bound - 1e-8,
                "entropy {} < κ",
                guide.entropy
            );
            if guide.eta > 1e-6 {
                assert!(
                    (guide.kl / CFG.kl_bound - 1.0).abs() < 1e-4,
                    "active KL {} ≠ ε",
                    guide.kl
                );
            }
            if guide.omega > 0.0 {
                assert!(
                    (guide.entropy - CFG.entropy_bound).abs() < 1e-8,
                    "active entropy {}",
                    guide.entropy
                );
                both_active += usize::from(guide.eta > 1e-6);
            }
            let (eta, omega) = reference_duals(&mut p, m);
            assert!(
                (guide.eta / eta - 1.0).abs() < 1e-4,
                "η {} vs {eta}",
                guide.eta
            );
            assert!(
                (guide.omega - omega).abs() < 1e-4 * (1.0 + omega),
                "ω {} vs {omega}",
                guide.omega
            );
            // The mean moves from μ along F g₀ by a KL-sized amount.
            let moved: f64 = (0..m)
                .map(|i| (p.mean[i] - p.mu[i]).powi(2) / p.sigma2[i])
                .sum();
            assert!(moved <= 2.0 * CFG.kl_bound * (1.0 + 1e-6));
        }
    }
    assert!(
        both_active > 5,
        "both constraints should bind in the tight problems ({both_active})"
    );
}

#[test]
fn conflicting_bounds_are_reported_not_run_away_from() {
    // σ² = 0.05: H(πθ) = −0.08 < κ, and no π̂ within KL 1e-4 of πθ has entropy 0.05.
    let mut p = GuideProblem::new(1);
    p.sigma2[0] = 0.05;
    p.g0[0] = 4.0;
    p.h0[0] = -2.0;
    assert!(limbic::gac::guide_entropy(&p.sigma2) < CFG.entropy_bound);
    let guide = p.solve(&CFG, (1.0, 0.0));
    assert!(!guide.feasible);
    assert!(p.mean[0].is_finite() && p.cov[0].is_finite());
}

#[test]
fn curvature_is_made_safe() {
    let mut h = vec![2.0, 0.5, 0.5, -1.0];
    make_negative_definite(&mut h, 2, 0.1);
    let mut l = h.iter().map(|v| -v).collect::<Vec<_>>();
    assert!(
        limbic::control::linalg::cholesky(&mut l, 2),
        "−H must be positive definite: {h:?}"
    );
    // A matrix that is already negative definite enough is left alone.
    let mut g = vec![-3.0, 0.2, 0.2, -2.0];
    make_negative_definite(&mut g, 2, 0.1);
    for (a, b) in g.iter().zip([-3.0, 0.2, 0.2, -2.0]) {
        assert!((a - b).abs() < 1e-12);
    }
}
