//! The planner's f32 copy of an MLP against the f64 network it is copied from: outputs, input
//! gradients and (block) Hessians within the documented 1e-5 relative tolerance, for every
//! activation and depth, including the Hessian block of the trailing inputs alone.

use limbic::nn::{Activation, Mlp, Mlp32, MlpSpec};
use limbic::Rng;

/// ‖a − b‖ / max(‖b‖, 1e-3) (Frobenius).
fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    let num: f64 = a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum();
    let den: f64 = b.iter().map(|y| y * y).sum();
    num.sqrt() / den.sqrt().max(1e-3)
}

#[test]
fn value_gradient_and_hessian_agree_with_f64() {
    let mut rng = Rng::seed_from_u64(4);
    let mut worst = 0.0f64;
    for act in [Activation::Tanh, Activation::Silu, Activation::Softplus] {
        for sizes in [
            vec![6, 128, 128, 1],
            vec![27, 128, 128, 1],
            vec![5, 1],
            vec![4, 9, 1],
        ] {
            let mlp = Mlp::new(MlpSpec::new(sizes.clone(), act), &mut rng);
            let mut fast = Mlp32::from_mlp(&mlp);
            let mut ws = mlp.workspace();
            let n = sizes[0];
            for first in [0, n - 1, n / 2] {
                let nd = n - first;
                for _ in 0..5 {
                    let x: Vec<f64> = (0..n).map(|_| 1.5 * rng.normal()).collect();
                    let (mut g64, mut h64) = (vec![0.0; n], vec![0.0; nd * nd]);
                    let y64 =
                        mlp.input_gradient_hessian_from(&mut ws, &x, first, &mut g64, &mut h64);
                    let (mut g32, mut h32) = (vec![0.0; n], vec![0.0; nd * nd]);
                    let y32 = fast.gradient_hessian_from(&x, first, &mut g32, &mut h32);
                    let ey = (y32 - y64).abs() / y64.abs().max(1.0);
                    let eg = rel_err(&g32, &g64);
                    let eh = rel_err(&h32, &h64);
                    worst = worst.max(ey).max(eg).max(eh);
                    assert!(
                        ey < 1e-5 && eg < 1e-5 && eh < 1e-5,
                        "{act:?} {sizes:?} first {first}: {ey:e} {eg:e} {eh:e}"
                    );
                    assert_eq!(
                        fast.forward(&x)[0] as f64,
                        y32,
                        "the value is the forward pass's"
                    );
                }
            }
        }
    }
    eprintln!("worst relative error {worst:.2e}");
}

#[test]
fn a_multi_output_forward_agrees_and_refresh_follows_the_weights() {
    let mut rng = Rng::seed_from_u64(5);
    let mut mlp = Mlp::new(
        MlpSpec::new(vec![5, 128, 128, 1], Activation::Silu),
        &mut rng,
    );
    let actor = Mlp::new(
        MlpSpec::new(vec![21, 128, 128, 6], Activation::Silu),
        &mut rng,
    );
    let mut fast = Mlp32::from_mlp(&actor);
    let mut ws = actor.workspace();
    let x: Vec<f64> = (0..21).map(|_| rng.normal()).collect();
    let y64 = actor.forward(&mut ws, &x, 1).to_vec();
    let y32: Vec<f64> = fast.forward(&x).iter().map(|&v| v as f64).collect();
    assert!(rel_err(&y32, &y64) < 1e-5);
    let mut copy = Mlp32::from_mlp(&mlp);
    let x5 = &x[..5];
    let before = copy.forward(x5)[0];
    mlp.params_mut().iter_mut().for_each(|p| *p *= 0.5);
    copy.refresh(&mlp);
    let mut ws = mlp.workspace();
    let want = mlp.forward(&mut ws, x5, 1)[0];
    let after = copy.forward(x5)[0];
    assert_ne!(before, after);
    assert!((after as f64 - want).abs() < 1e-5 * want.abs().max(1.0));
}
