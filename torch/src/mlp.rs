//! [`TorchMlp`]: limbic's network interface (`limbic::nn::Network`) on tch tensors, on CPU or
//! CUDA. The same function as the native `Mlp` with the same parameter layout, trained by the
//! same Adam arithmetic (elementwise, as `limbic::nn::adam` writes it); gradients and input
//! derivatives come from libtorch's autograd.

use crate::graph::{self, MlpGraph};
use limbic::nn::{Adam, AdamConfig, MlpSpec, Network};
use tch::{Device, Tensor};

pub struct TorchMlp {
    spec: MlpSpec,
    graph: MlpGraph,
    adam: AdamConfig,
    step: u64,
    /// First and second moments, one tensor per parameter tensor (weights, biases interleaved
    /// as in `params()`).
    m: Vec<Tensor>,
    v: Vec<Tensor>,
    /// The parameters on the host, refreshed after every change (what `parameters` returns).
    host: Vec<f64>,
    device: Device,
}

impl TorchMlp {
    /// A network with limbic-format `params` on `device`.
    pub fn new(spec: MlpSpec, params: &[f64], adam: AdamConfig, device: Device) -> Self {
        let graph = MlpGraph::new(&spec, params, device, true);
        let zeros = |t: &Tensor| t.zeros_like().detach();
        let (mut m, mut v) = (Vec::new(), Vec::new());
        for p in graph
            .weights
            .iter()
            .zip(&graph.biases)
            .flat_map(|(w, b)| [w, b])
        {
            m.push(zeros(p));
            v.push(zeros(p));
        }
        TorchMlp {
            host: params.to_vec(),
            spec,
            graph,
            adam,
            step: 0,
            m,
            v,
            device,
        }
    }

    /// A copy of a native network: its parameters and its Adam state.
    pub fn from_native(net: &limbic::nn::NativeNetwork, device: Device) -> Self {
        let mut t = Self::new(
            net.spec().clone(),
            net.parameters(),
            net.adam.config,
            device,
        );
        t.set_adam_state(&net.adam);
        t
    }

    pub fn device(&self) -> Device {
        self.device
    }

    fn params(&self) -> impl Iterator<Item = &Tensor> {
        self.graph
            .weights
            .iter()
            .zip(&self.graph.biases)
            .flat_map(|(w, b)| [w, b])
    }

    /// Adam's step count and moments in limbic's layout (to continue a native optimiser).
    pub fn set_adam_state(&mut self, adam: &Adam) {
        self.step = adam.step;
        let mut at = 0;
        let device = self.device;
        let shapes: Vec<Vec<i64>> = self.params().map(|p| p.size()).collect();
        for (k, shape) in shapes.iter().enumerate() {
            let n: i64 = shape.iter().product();
            let n = n as usize;
            self.m[k] = crate::tensor(&adam.m[at..at + n], device).view(shape.as_slice());
            self.v[k] = crate::tensor(&adam.v[at..at + n], device).view(shape.as_slice());
            at += n;
        }
    }

    /// Adam's state in limbic's layout.
    pub fn adam_state(&self) -> Adam {
        let mut a = Adam::new(self.adam, self.host.len());
        a.step = self.step;
        a.m = self.m.iter().flat_map(crate::values).collect();
        a.v = self.v.iter().flat_map(crate::values).collect();
        a
    }

    fn refresh_host(&mut self) {
        self.host = self.graph.parameters();
    }

    fn input(&self, x: &[f64], batch: usize) -> Tensor {
        crate::tensor(x, self.device).view([batch as i64, self.spec.sizes[0] as i64])
    }
}

impl Network for TorchMlp {
    fn spec(&self) -> &MlpSpec {
        &self.spec
    }

    fn forward(&mut self, x: &[f64], batch: usize, y: &mut [f64]) {
        let out = tch::no_grad(|| self.graph.forward(&self.input(x, batch)));
        y.copy_from_slice(&crate::values(&out));
    }

    fn train_step(
        &mut self,
        x: &[f64],
        batch: usize,
        loss: &mut dyn FnMut(&[f64], &mut [f64]) -> f64,
    ) -> f64 {
        let out = self.graph.forward(&self.input(x, batch));
        let host_out = crate::values(&out);
        let mut d_out = vec![0.0; host_out.len()];
        let value = loss(&host_out, &mut d_out);
        // ∂/∂θ of Σ out ⊙ (∂L/∂out) is ∂L/∂θ by the chain rule.
        let seed = crate::tensor(&d_out, self.device).view(out.size().as_slice());
        (out * seed).sum(graph::KIND).backward();
        let c = self.adam;
        self.step += 1;
        let limbic::nn::adam::StepScalars {
            step_size,
            bc2,
            decay,
        } = c.step_scalars(self.step);
        tch::no_grad(|| {
            let params: Vec<Tensor> = self.params().map(|p| p.shallow_clone()).collect();
            for (k, p) in params.iter().enumerate() {
                let g = p.grad();
                self.m[k] = &self.m[k] * c.beta1 + &g * (1.0 - c.beta1);
                self.v[k] = &self.v[k] * c.beta2 + &g * &g * (1.0 - c.beta2);
                let denom = (&self.v[k] / bc2).sqrt() + c.eps;
                let new = p * decay - &self.m[k] * step_size / denom;
                let mut p = p.shallow_clone();
                p.copy_(&new);
                let mut g = g;
                let _ = g.zero_();
            }
        });
        self.refresh_host();
        value
    }

    fn input_jacobian(&mut self, x: &[f64], batch: usize, y: &mut [f64], jac: &mut [f64]) {
        let n_in = self.spec.sizes[0];
        let n_out = *self.spec.sizes.last().expect("layers");
        for s in 0..batch {
            let xs = graph::leaf(&x[s * n_in..(s + 1) * n_in], self.device);
            let out = self.graph.forward(&xs.unsqueeze(0)).squeeze_dim(0);
            let j = graph::jacobian(&out, &xs); // [n_out, n_in] row-major
            y[s * n_out..(s + 1) * n_out].copy_from_slice(&crate::values(&out));
            // limbic's layout is column-major per sample: the transpose's row-major order.
            jac[s * n_out * n_in..(s + 1) * n_out * n_in].copy_from_slice(&crate::values(&j.tr()));
        }
    }

    fn input_gradient_hessian(&mut self, x: &[f64], grad: &mut [f64], hess: &mut [f64]) -> f64 {
        let xs = graph::leaf(x, self.device);
        let out = self.graph.forward(&xs.unsqueeze(0)).view(-1).get(0);
        let (g, h) = graph::gradient_hessian(&out, &xs);
        grad.copy_from_slice(&crate::values(&g));
        hess.copy_from_slice(&crate::values(&h.tr()));
        f64::try_from(&out.detach()).expect("a scalar")
    }

    fn parameters(&self) -> &[f64] {
        &self.host
    }

    fn set_parameters(&mut self, params: &[f64]) {
        assert_eq!(params.len(), self.host.len(), "parameter count");
        let fresh = MlpGraph::new(&self.spec, params, self.device, true);
        self.graph = fresh;
        self.host = params.to_vec();
    }
}
