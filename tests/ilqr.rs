//! iLQR against closed forms: the discrete-time Riccati solution on a linear plant with
//! quadratic cost and no bounds, and clarabel solving the whole-horizon QP when the controls
//! are boxed.

use limbic::control::{BoxQp, Ilqr, IlqrConfig, LinearDynamics, QpSolver, Terminal};
use limbic::reward::QuadraticReward;
use limbic::Rng;

fn config(solver: QpSolver) -> IlqrConfig {
    IlqrConfig {
        max_iterations: 50,
        tolerance: 1e-14,
        mu_init: 0.0,
        mu_min: 1e-9,
        mu_max: 1e10,
        mu_factor: 2.0,
        line_search_steps: 20,
        qp_solver: solver,
    }
}

struct Lq {
    sys: LinearDynamics,
    reward: QuadraticReward,
    x0: Vec<f64>,
}

fn problem(seed: u64, n: usize, m: usize) -> Lq {
    let mut rng = Rng::seed_from_u64(seed);
    let mut a: Vec<f64> = (0..n * n).map(|_| 0.3 * rng.normal()).collect();
    for i in 0..n {
        a[i * n + i] += 1.0;
    }
    let b: Vec<f64> = (0..n * m).map(|_| rng.normal()).collect();
    Lq {
        sys: LinearDynamics { a, b, n, m },
        reward: QuadraticReward {
            goal: vec![0.0; n],
            q_diag: (0..n).map(|_| rng.uniform_in(0.5, 2.0)).collect(),
            r_diag: (0..m).map(|_| rng.uniform_in(0.1, 1.0)).collect(),
        },
        x0: (0..n).map(|_| 2.0 * rng.normal()).collect(),
    }
}

/// Finite-horizon Riccati recursion for cost Σ xᵀQx + uᵀRu + x_Hᵀ Q x_H; returns u_0..u_{H-1}
/// along the optimal trajectory.
fn riccati_controls(p: &Lq, h: usize) -> Vec<f64> {
    use nalgebra::{DMatrix, DVector};
    let (n, m) = (p.sys.n, p.sys.m);
    let a = DMatrix::from_column_slice(n, n, &p.sys.a);
    let b = DMatrix::from_column_slice(n, m, &p.sys.b);
    let q = DMatrix::from_diagonal(&DVector::from_vec(p.reward.q_diag.clone()));
    let r = DMatrix::from_diagonal(&DVector::from_vec(p.reward.r_diag.clone()));
    let mut pk = q.clone();
    let mut gains = vec![DMatrix::zeros(m, n); h];
    for k in (0..h).rev() {
        let s = &r + b.transpose() * &pk * &b;
        let kk = s.lu().solve(&(b.transpose() * &pk * &a)).unwrap();
        pk = &q + a.transpose() * &pk * (&a - &b * &kk);
        gains[k] = kk;
    }
    let mut x = DVector::from_vec(p.x0.clone());
    let mut us = Vec::new();
    for kk in &gains {
        let u = -kk * &x;
        x = &a * &x + &b * &u;
        us.extend(u.iter());
    }
    us
}

#[test]
fn unbounded_ilqr_is_the_riccati_solution() {
    for (seed, n, m, h) in [(1, 3, 1, 10), (2, 4, 2, 15), (3, 5, 3, 8)] {
        let mut p = problem(seed, n, m);
        let expected = riccati_controls(&p, h);
        for solver in [QpSolver::ProjectedNewton, QpSolver::Clarabel] {
            let mut ilqr = Ilqr::new(config(solver), n, m);
            let mut us = vec![0.0; h * m];
            let (lo, up) = (vec![-1e3; m], vec![1e3; m]); // far from active
            let stats = ilqr
                .solve(
                    &mut p.sys,
                    &p.reward,
                    1.0,
                    &mut Terminal::RunningReward,
                    &p.x0,
                    &lo,
                    &up,
                    &mut us,
                )
                .unwrap();
            let tol = if solver == QpSolver::ProjectedNewton {
                1e-8
            } else {
                1e-6
            };
            for (a, b) in us.iter().zip(&expected) {
                assert!(
                    (a - b).abs() < tol * (1.0 + b.abs()),
                    "{solver:?} seed {seed}: {a} vs {b}"
                );
            }
            assert!(stats.cost < stats.initial_cost);
        }
    }
}

/// The whole-horizon problem as one QP in U = (u_0, ..., u_{H-1}), solved by clarabel.
fn whole_horizon_qp(p: &Lq, h: usize, lo: f64, up: f64) -> Vec<f64> {
    let (n, m) = (p.sys.n, p.sys.m);
    let nu = h * m;
    // x_k = Φ_k x0 + Γ_k U, built column by column by simulating unit inputs.
    let sim = |x0: &[f64], us: &[f64]| {
        let mut sys = p.sys.clone();
        let mut xs = vec![x0.to_vec()];
        for k in 0..h {
            let mut next = vec![0.0; n];
            limbic::control::Dynamics::step(&mut sys, &xs[k], &us[k * m..(k + 1) * m], &mut next);
            xs.push(next);
        }
        xs
    };
    let free = sim(&p.x0, &vec![0.0; nu]);
    let mut gamma = vec![vec![vec![0.0; nu]; n]; h + 1];
    for c in 0..nu {
        let mut e = vec![0.0; nu];
        e[c] = 1.0;
        let xs = sim(&vec![0.0; n], &e);
        for k in 0..=h {
            for i in 0..n {
                gamma[k][i][c] = xs[k][i];
            }
        }
    }
    let mut hess = vec![0.0; nu * nu];
    let mut grad = vec![0.0; nu];
    for k in 1..=h {
        for i in 0..n {
            let q = p.reward.q_diag[i];
            for c in 0..nu {
                grad[c] += 2.0 * q * gamma[k][i][c] * free[k][i];
                for d in 0..nu {
                    hess[d * nu + c] += 2.0 * q * gamma[k][i][c] * gamma[k][i][d];
                }
            }
        }
    }
    for c in 0..nu {
        hess[c * nu + c] += 2.0 * p.reward.r_diag[c % m];
    }
    let mut qp = BoxQp::new(nu);
    let mut u = vec![0.0; nu];
    qp.solve(
        QpSolver::Clarabel,
        &hess,
        &grad,
        &vec![lo; nu],
        &vec![up; nu],
        &mut u,
    )
    .unwrap();
    u
}

#[test]
fn boxed_ilqr_matches_clarabel_on_the_whole_horizon_qp() {
    for (seed, n, m, h, bound) in [(4, 3, 1, 10, 0.5), (5, 4, 2, 12, 0.3), (6, 2, 1, 20, 0.2)] {
        let mut p = problem(seed, n, m);
        let reference = whole_horizon_qp(&p, h, -bound, bound);
        assert!(
            reference.iter().any(|u| (u.abs() - bound).abs() < 1e-6),
            "bounds should be active: {reference:?}"
        );
        let mut ilqr = Ilqr::new(config(QpSolver::ProjectedNewton), n, m);
        let mut us = vec![0.0; h * m];
        ilqr.solve(
            &mut p.sys,
            &p.reward,
            1.0,
            &mut Terminal::RunningReward,
            &p.x0,
            &vec![-bound; m],
            &vec![bound; m],
            &mut us,
        )
        .unwrap();
        for j in 0..m {
            assert!(
                (us[j] - reference[j]).abs() < 1e-6,
                "seed {seed}: first action {us:?} vs {reference:?}"
            );
        }
        for (a, b) in us.iter().zip(&reference) {
            assert!((a - b).abs() < 1e-5, "seed {seed}: {a} vs {b}");
        }
    }
}

#[test]
fn bad_inputs_are_typed_errors() {
    use limbic::control::{ControlError, QpError};
    let mut p = problem(7, 2, 1);
    let mut ilqr = Ilqr::new(config(QpSolver::ProjectedNewton), 2, 1);
    let mut us = vec![0.0; 5];
    let mut solve = |p: &mut Lq, x0: &[f64], lo: f64, up: f64, us: &mut [f64]| {
        ilqr.solve(
            &mut p.sys,
            &p.reward.clone(),
            1.0,
            &mut Terminal::RunningReward,
            x0,
            &[lo],
            &[up],
            us,
        )
    };
    assert!(matches!(
        solve(&mut p, &[0.0, f64::NAN], -1.0, 1.0, &mut us),
        Err(ControlError::NonFinite { .. })
    ));
    assert!(matches!(
        solve(&mut p, &[0.0, 0.0], 1.0, -1.0, &mut us),
        Err(ControlError::Qp(QpError::InvertedBounds { .. }))
    ));
    assert!(matches!(
        solve(&mut p, &[0.0, 0.0], -1.0, 1.0, &mut []),
        Err(ControlError::EmptyHorizon)
    ));
    p.reward.r_diag[0] = 0.0;
    assert!(matches!(
        solve(&mut p, &[0.0, 0.0], -1.0, 1.0, &mut us),
        Err(ControlError::ControlCostNotPositive { .. })
    ));
}
