//! The projected-Newton box QP against clarabel on random problems with 1 to 6 variables, and
//! the KKT conditions of its solutions.

use limbic::control::{BoxQp, QpError, QpSolver};
use limbic::Rng;

/// A random positive-definite H = M Mᵀ + δ I, gradient and box.
fn random_problem(rng: &mut Rng, n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
    let m: Vec<f64> = (0..n * n).map(|_| rng.normal()).collect();
    let mut h = vec![0.0; n * n];
    for j in 0..n {
        for i in 0..n {
            h[j * n + i] = (0..n).map(|k| m[k * n + i] * m[k * n + j]).sum::<f64>()
                + if i == j { 0.1 } else { 0.0 };
        }
    }
    let g: Vec<f64> = (0..n).map(|_| 3.0 * rng.normal()).collect();
    let lower: Vec<f64> = (0..n).map(|_| -rng.uniform_in(0.1, 1.5)).collect();
    let upper: Vec<f64> = (0..n).map(|_| rng.uniform_in(0.1, 1.5)).collect();
    (h, g, lower, upper)
}

#[test]
fn projected_newton_and_clarabel_agree_on_random_problems() {
    let mut rng = Rng::seed_from_u64(21);
    let mut clamped_seen = 0;
    for n in 1..=6 {
        for _ in 0..40 {
            let (h, g, lo, up) = random_problem(&mut rng, n);
            let mut qp = BoxQp::new(n);
            let mut x_pn = vec![0.0; n];
            qp.solve(QpSolver::ProjectedNewton, &h, &g, &lo, &up, &mut x_pn)
                .unwrap();
            let free_pn = qp.free.clone();
            let mut x_cl = vec![0.0; n];
            qp.solve(QpSolver::Clarabel, &h, &g, &lo, &up, &mut x_cl)
                .unwrap();
            for i in 0..n {
                assert!(
                    (x_pn[i] - x_cl[i]).abs() < 1e-6,
                    "n={n}: {x_pn:?} vs {x_cl:?}"
                );
            }
            assert_eq!(free_pn, qp.free, "free sets differ: {x_pn:?}");
            clamped_seen += free_pn.iter().filter(|f| !**f).count();
            // KKT: zero gradient on free variables, outward gradient on clamped ones.
            for i in 0..n {
                let grad: f64 = g[i] + (0..n).map(|j| h[j * n + i] * x_pn[j]).sum::<f64>();
                if free_pn[i] {
                    assert!(grad.abs() < 1e-8, "free gradient {grad}");
                } else if x_pn[i] == lo[i] {
                    assert!(grad > 0.0);
                } else {
                    assert_eq!(x_pn[i], up[i]);
                    assert!(grad < 0.0);
                }
            }
        }
    }
    assert!(
        clamped_seen > 50,
        "the random problems should exercise the bounds ({clamped_seen})"
    );
}

#[test]
fn bad_problems_are_reported() {
    let mut qp = BoxQp::new(2);
    let mut x = [0.0; 2];
    let h = [1.0, 0.0, 0.0, -1.0];
    assert_eq!(
        qp.solve(
            QpSolver::ProjectedNewton,
            &h,
            &[0.0, 0.0],
            &[-1.0, -1.0],
            &[1.0, 1.0],
            &mut x
        ),
        Err(QpError::NotPositiveDefinite)
    );
    let e = qp.solve(
        QpSolver::ProjectedNewton,
        &[1.0, 0.0, 0.0, 1.0],
        &[0.0; 2],
        &[0.5, -1.0],
        &[-0.5, 1.0],
        &mut x,
    );
    assert!(matches!(e, Err(QpError::InvertedBounds { index: 0, .. })));
}
