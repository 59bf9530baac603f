//! The MLP's exact derivatives against central finite differences in f64: parameter
//! gradients (backward pass), input Jacobians (batched forward and reverse mode) and, for
//! scalar-output nets, input gradients and Hessians. Acceptance: relative error < 1e-6.

use limbic::nn::{Activation, Mlp, MlpSpec};
use limbic::Rng;

const ACTIVATIONS: [Activation; 3] = [Activation::Tanh, Activation::Silu, Activation::Softplus];

/// ‖a − b‖ / ‖b‖ (Frobenius).
fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    let num: f64 = a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum();
    let den: f64 = b.iter().map(|y| y * y).sum();
    (num / den).sqrt()
}

fn random_inputs(rng: &mut Rng, n: usize) -> Vec<f64> {
    (0..n).map(|_| 1.5 * rng.normal()).collect()
}

#[test]
fn parameter_gradient_matches_finite_differences() {
    let mut rng = Rng::seed_from_u64(1);
    for act in ACTIVATIONS {
        let mut mlp = Mlp::new(MlpSpec::new(vec![4, 6, 5, 3], act), &mut rng);
        let batch = 3;
        let x = random_inputs(&mut rng, 4 * batch);
        // L = Σ c ⊙ y, so ∂L/∂y = c.
        let c = random_inputs(&mut rng, 3 * batch);
        let mut ws = mlp.workspace();
        let loss = |m: &Mlp, ws: &mut limbic::nn::MlpWorkspace| -> f64 {
            m.forward(ws, &x, batch)
                .iter()
                .zip(&c)
                .map(|(y, c)| y * c)
                .sum()
        };
        mlp.forward(&mut ws, &x, batch);
        let mut grad = vec![0.0; mlp.params().len()];
        mlp.backward(&mut ws, &x, batch, &c, &mut grad);
        let mut fd = vec![0.0; grad.len()];
        let h = 1e-5;
        for i in 0..grad.len() {
            let p0 = mlp.params()[i];
            mlp.params_mut()[i] = p0 + h;
            let lp = loss(&mlp, &mut ws);
            mlp.params_mut()[i] = p0 - h;
            let lm = loss(&mlp, &mut ws);
            mlp.params_mut()[i] = p0;
            fd[i] = (lp - lm) / (2.0 * h);
        }
        let e = rel_err(&grad, &fd);
        assert!(e < 1e-6, "{act:?}: parameter gradient relative error {e:e}");
    }
}

#[test]
fn batched_input_jacobian_matches_finite_differences() {
    let mut rng = Rng::seed_from_u64(2);
    for act in ACTIVATIONS {
        // The last two are the critic's shape: one output, many inputs (reverse mode's case).
        for sizes in [
            vec![6, 10, 10, 10],
            vec![3, 8, 2],
            vec![5, 4],
            vec![27, 12, 12, 1],
            vec![7, 1],
        ] {
            let mlp = Mlp::new(MlpSpec::new(sizes.clone(), act), &mut rng);
            let (n_in, n_out) = (mlp.n_inputs(), mlp.n_outputs());
            let batch = 4;
            let x = random_inputs(&mut rng, n_in * batch);
            let mut ws = mlp.workspace();
            let mut jac = vec![0.0; n_out * n_in * batch];
            let y = mlp.input_jacobian(&mut ws, &x, batch, &mut jac).to_vec();
            let mut plain = mlp.workspace();
            assert_eq!(
                y,
                mlp.forward(&mut plain, &x, batch),
                "outputs agree with forward"
            );
            let mut fd = vec![0.0; jac.len()];
            let h = 1e-5;
            for s in 0..batch {
                for j in 0..n_in {
                    let mut xp = x[s * n_in..(s + 1) * n_in].to_vec();
                    let mut xm = xp.clone();
                    xp[j] += h;
                    xm[j] -= h;
                    let yp = mlp.forward(&mut plain, &xp, 1).to_vec();
                    let ym = mlp.forward(&mut plain, &xm, 1).to_vec();
                    for i in 0..n_out {
                        fd[s * n_out * n_in + j * n_out + i] = (yp[i] - ym[i]) / (2.0 * h);
                    }
                }
            }
            let e = rel_err(&jac, &fd);
            assert!(e < 1e-6, "{act:?} {sizes:?}: Jacobian relative error {e:e}");
            // Reverse mode: the same Jacobians to rounding, the same outputs bit for bit.
            let mut rev = vec![f64::NAN; jac.len()];
            let mut ws_rev = mlp.workspace();
            let y_rev = mlp.input_jacobian_reverse(&mut ws_rev, &x, batch, &mut rev);
            assert_eq!(y_rev, &y[..], "{act:?} {sizes:?}: reverse mode's outputs");
            let e = rel_err(&rev, &fd);
            assert!(e < 1e-6, "{act:?} {sizes:?}: reverse Jacobian vs FD {e:e}");
            let e = rel_err(&rev, &jac);
            assert!(
                e < 1e-13,
                "{act:?} {sizes:?}: reverse against forward mode {e:e}"
            );
        }
    }
}

#[test]
fn scalar_gradient_and_hessian_match_finite_differences() {
    let mut rng = Rng::seed_from_u64(3);
    for act in ACTIVATIONS {
        for sizes in [vec![6, 16, 16, 1], vec![4, 9, 1], vec![3, 5, 7, 4, 1]] {
            let mlp = Mlp::new(MlpSpec::new(sizes.clone(), act), &mut rng);
            let n = mlp.n_inputs();
            let x = random_inputs(&mut rng, n);
            let mut ws = mlp.workspace();
            let (mut g, mut hess) = (vec![0.0; n], vec![0.0; n * n]);
            let y = mlp.input_gradient_hessian(&mut ws, &x, &mut g, &mut hess);
            assert_eq!(y, mlp.forward(&mut ws, &x, 1)[0]);

            // Gradient against differences of the value.
            let h = 1e-5;
            let mut fd_g = vec![0.0; n];
            for j in 0..n {
                let (mut xp, mut xm) = (x.clone(), x.clone());
                xp[j] += h;
                xm[j] -= h;
                fd_g[j] =
                    (mlp.forward(&mut ws, &xp, 1)[0] - mlp.forward(&mut ws, &xm, 1)[0]) / (2.0 * h);
            }
            let e = rel_err(&g, &fd_g);
            assert!(e < 1e-6, "{act:?} {sizes:?}: gradient relative error {e:e}");

            // Hessian against differences of the exact gradient (itself checked above).
            let mut fd_h = vec![0.0; n * n];
            let (mut gp, mut gm, mut scratch) = (vec![0.0; n], vec![0.0; n], vec![0.0; n * n]);
            for j in 0..n {
                let (mut xp, mut xm) = (x.clone(), x.clone());
                xp[j] += h;
                xm[j] -= h;
                mlp.input_gradient_hessian(&mut ws, &xp, &mut gp, &mut scratch);
                mlp.input_gradient_hessian(&mut ws, &xm, &mut gm, &mut scratch);
                for i in 0..n {
                    fd_h[j * n + i] = (gp[i] - gm[i]) / (2.0 * h);
                }
            }
            let e = rel_err(&hess, &fd_h);
            assert!(e < 1e-6, "{act:?} {sizes:?}: Hessian relative error {e:e}");
            // And against second differences of the value, a fully independent estimate
            // (coarser: roundoff ~ ε/h²).
            let h2 = 1e-4;
            let f = |xx: &[f64], ws: &mut limbic::nn::MlpWorkspace| mlp.forward(ws, xx, 1)[0];
            let mut fd2 = vec![0.0; n * n];
            for i in 0..n {
                for j in 0..n {
                    let mut pts = [x.clone(), x.clone(), x.clone(), x.clone()];
                    pts[0][i] += h2;
                    pts[0][j] += h2;
                    pts[1][i] += h2;
                    pts[1][j] -= h2;
                    pts[2][i] -= h2;
                    pts[2][j] += h2;
                    pts[3][i] -= h2;
                    pts[3][j] -= h2;
                    let v: Vec<f64> = pts.iter().map(|p| f(p, &mut ws)).collect();
                    fd2[j * n + i] = (v[0] - v[1] - v[2] + v[3]) / (4.0 * h2 * h2);
                }
            }
            let e2 = rel_err(&hess, &fd2);
            assert!(
                e2 < 1e-4,
                "{act:?} {sizes:?}: Hessian vs second differences {e2:e}"
            );
        }
    }
}

#[test]
fn workspace_reuse_gives_identical_results_for_any_batch_order() {
    // A workspace grown by a large batch must give the same bits for a small one.
    let mut rng = Rng::seed_from_u64(4);
    let mlp = Mlp::new(
        MlpSpec::new(vec![6, 32, 32, 10], Activation::Silu),
        &mut rng,
    );
    let x = random_inputs(&mut rng, 6 * 20);
    let mut fresh = mlp.workspace();
    let small = mlp.forward(&mut fresh, &x[..6], 1).to_vec();
    let mut grown = mlp.workspace();
    mlp.forward(&mut grown, &x, 20);
    assert_eq!(small, mlp.forward(&mut grown, &x[..6], 1));
}
