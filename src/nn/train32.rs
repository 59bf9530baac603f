//! Training in f32 on the planner's deterministic kernel, with f64 master weights.
//!
//! Learning used to cost seconds per episode because every product of the forward and backward
//! passes ran in f64 through a general GEMM. Here the three products of a layer — the forward
//! z = W a + b, the backward δ_in = Wᵀ δ and the weight gradient ∂W = δ aᵀ — all run through
//! [`super::kernel::gemm_acc`], whose result per element is one fused multiply-add per inner
//! index in ascending order, so the gradients have the same bits on AVX-512, AVX2 and portable
//! code. The transposes the kernel needs (Wᵀ, and aᵀ for ∂W) are copies kept beside the weights.
//! A last layer narrower than the kernel's block of rows (the critic's one output, the model's
//! ten) runs its forward product and weight gradient transposed, with the batch along the
//! rows: the same multiply-adds per element, in full vectors.
//!
//! Mixed precision: the parameters and Adam's moments stay the f64 ones of the
//! [`NativeNetwork`] (what the planner copies from, what a checkpoint saves); each step rounds
//! the fresh parameters to f32 for the next pass, in Adam's pass over them. The loss and its
//! gradient with respect to the outputs stay f64 in the caller.
//!
//! [`Trainer32`] borrows a network for one training call and implements [`Network`], so the
//! training loops of the ensemble (eq 1) and of the actor-critic (eqs 9–10) run unchanged on it;
//! its buffers and passes are [`super::workspace32::Workspace32`]'s.

use super::network::{NativeNetwork, Network};
use super::MlpSpec;

/// A [`NativeNetwork`] trained in f32 for the length of one borrow.
pub struct Trainer32<'a> {
    net: &'a mut NativeNetwork,
}

impl NativeNetwork {
    /// This network trained in f32 while the borrow lasts.
    pub fn f32_trainer(&mut self) -> Trainer32<'_> {
        Trainer32::new(self)
    }
}

impl<'a> Trainer32<'a> {
    pub fn new(net: &'a mut NativeNetwork) -> Self {
        let (spec, params, ws) = net.f32_parts();
        ws.load(spec, params);
        Trainer32 { net }
    }
}

impl Network for Trainer32<'_> {
    fn spec(&self) -> &MlpSpec {
        self.net.spec()
    }

    /// The f32 forward pass, widened to f64.
    fn forward(&mut self, x: &[f64], batch: usize, y: &mut [f64]) {
        let ws = self.net.f32_workspace();
        ws.forward(x, batch);
        for (dst, &v) in y.iter_mut().zip(ws.outputs(batch)) {
            *dst = v as f64;
        }
    }

    fn train_step(
        &mut self,
        x: &[f64],
        batch: usize,
        loss: &mut dyn FnMut(&[f64], &mut [f64]) -> f64,
    ) -> f64 {
        let ws = self.net.f32_workspace();
        ws.forward(x, batch);
        let n = ws.n_outputs() * batch;
        let mut out = std::mem::take(&mut ws.out);
        out.clear();
        out.extend(ws.outputs(batch).iter().map(|&v| v as f64));
        ws.out = out;
        ws.d_out.resize(n, 0.0);
        let value = loss(&ws.out, &mut ws.d_out[..n]);
        for (d, &g) in ws.delta[0].iter_mut().zip(&ws.d_out[..n]) {
            *d = g as f32;
        }
        ws.backward(batch, true, false);
        let (mlp, adam, ws) = self.net.f32_training_parts();
        adam.update_rounding(mlp.params_mut(), &ws.grad32, &mut ws.params);
        ws.refresh_transposes();
        value
    }

    /// Reverse mode, one pass per output (the critic has one): the layout of
    /// [`super::Mlp::input_jacobian`].
    fn input_jacobian(&mut self, x: &[f64], batch: usize, y: &mut [f64], jac: &mut [f64]) {
        let ws = self.net.f32_workspace();
        ws.forward(x, batch);
        let (n_in, n_out) = (ws.layers[0].n_in, ws.n_outputs());
        for (dst, &v) in y.iter_mut().zip(ws.outputs(batch)) {
            *dst = v as f64;
        }
        for o in 0..n_out {
            let d = &mut ws.delta[0][..n_out * batch];
            d.fill(0.0);
            d.iter_mut().skip(o).step_by(n_out).for_each(|v| *v = 1.0);
            ws.backward(batch, false, true);
            for s in 0..batch {
                for j in 0..n_in {
                    jac[s * n_out * n_in + j * n_out + o] = ws.delta[0][s * n_in + j] as f64;
                }
            }
        }
    }

    fn input_gradient_hessian(&mut self, x: &[f64], grad: &mut [f64], hess: &mut [f64]) -> f64 {
        self.net.input_gradient_hessian(x, grad, hess)
    }

    fn parameters(&self) -> &[f64] {
        self.net.parameters()
    }

    fn set_parameters(&mut self, params: &[f64]) {
        self.net.set_parameters(params);
        let (spec, params, ws) = self.net.f32_parts();
        ws.load(spec, params);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nn::{Activation, AdamConfig, Mlp};
    use crate::rng::Rng;

    fn network(sizes: Vec<usize>) -> NativeNetwork {
        let mut rng = Rng::seed_from_u64(4);
        let spec = MlpSpec::new(sizes, Activation::Silu);
        NativeNetwork::from_mlp(
            Mlp::new(spec, &mut rng),
            AdamConfig::with_learning_rate(1e-3),
        )
    }

    #[test]
    fn gradients_match_the_f64_backward_pass() {
        let mut net = network(vec![6, 37, 29, 4]);
        let batch = 19;
        let mut rng = Rng::seed_from_u64(9);
        let x: Vec<f64> = (0..6 * batch).map(|_| rng.normal()).collect();
        let d_out: Vec<f64> = (0..4 * batch).map(|_| rng.normal()).collect();
        let mut ws = net.mlp.workspace();
        net.mlp.forward(&mut ws, &x, batch);
        let mut reference = vec![0.0; net.mlp.params().len()];
        net.mlp.backward(&mut ws, &x, batch, &d_out, &mut reference);
        let (spec, params, w32) = net.f32_parts();
        w32.load(spec, params);
        w32.forward(&x, batch);
        for (d, &g) in w32.delta[0].iter_mut().zip(&d_out) {
            *d = g as f32;
        }
        w32.backward(batch, true, false);
        let scale = reference.iter().fold(0.0f64, |m, g| m.max(g.abs()));
        for (i, (&a, &b)) in w32.grad32.iter().zip(&reference).enumerate() {
            assert!(
                (a as f64 - b).abs() < 1e-5 * scale,
                "parameter {i}: {a} vs {b}"
            );
        }
    }

    #[test]
    fn input_jacobian_matches_the_f64_forward_mode() {
        for n_out in [1, 3] {
            let mut net = network(vec![5, 33, 21, n_out]);
            let batch = 7;
            let mut rng = Rng::seed_from_u64(2);
            let x: Vec<f64> = (0..5 * batch).map(|_| rng.normal()).collect();
            let (mut y, mut jac) = (vec![0.0; n_out * batch], vec![0.0; n_out * 5 * batch]);
            let (mut y64, mut jac64) = (y.clone(), jac.clone());
            net.input_jacobian(&x, batch, &mut y64, &mut jac64);
            net.f32_trainer()
                .input_jacobian(&x, batch, &mut y, &mut jac);
            for (a, b) in y.iter().zip(&y64).chain(jac.iter().zip(&jac64)) {
                assert!((a - b).abs() < 1e-5 * (1.0 + b.abs()), "{a} vs {b}");
            }
        }
    }

    fn squared_error_step(t: &mut Trainer32<'_>, x: &[f64]) -> f64 {
        t.train_step(x, x.len() / 3, &mut |out, d| {
            d.iter_mut().zip(out).for_each(|(d, &o)| *d = o - 1.0);
            out.iter().map(|o| 0.5 * (o - 1.0) * (o - 1.0)).sum()
        })
    }

    #[test]
    fn a_training_step_moves_the_f64_parameters_and_refreshes_the_copy() {
        let mut net = network(vec![3, 8, 1]);
        let before = net.mlp.params().to_vec();
        let x = [0.1, -0.4, 0.7, 0.2, 0.5, -0.3];
        let mut t = net.f32_trainer();
        let l0 = squared_error_step(&mut t, &x);
        let mut y = [0.0; 2];
        t.forward(&x, 2, &mut y);
        let l1: f64 = y.iter().map(|o| 0.5 * (o - 1.0) * (o - 1.0)).sum();
        assert!(l1 < l0, "one step towards the target: {l0} -> {l1}");
        assert_ne!(before, net.mlp.params());
        assert_eq!(net.adam.step, 1);
        // The f32 copy is the f64 parameters rounded.
        let rounded: Vec<f32> = net.mlp.params().iter().map(|&p| p as f32).collect();
        assert_eq!(net.f32_workspace().params, rounded);
    }

    #[test]
    fn training_split_over_calls_gives_the_bits_of_one_call() {
        // Wide enough (batch 20 > 1 output) for the narrow layer's transposed products.
        let mut rng = Rng::seed_from_u64(3);
        let x: Vec<f64> = (0..3 * 20).map(|_| rng.normal()).collect();
        let (mut one, mut split) = (network(vec![3, 24, 1]), network(vec![3, 24, 1]));
        let mut t = one.f32_trainer();
        for _ in 0..4 {
            squared_error_step(&mut t, &x);
        }
        for _ in 0..4 {
            squared_error_step(&mut split.f32_trainer(), &x);
        }
        assert_eq!(one.mlp.params(), split.mlp.params());
        assert_eq!((&one.adam.m, &one.adam.v), (&split.adam.m, &split.adam.v));
        assert_eq!(one.adam.step, 4);
    }
}
