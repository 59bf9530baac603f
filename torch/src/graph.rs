//! The functions whose derivatives limbic's planner uses, written as tch graphs so that
//! libtorch's autograd can differentiate them independently of the native closed forms:
//!
//! * an MLP in limbic's parameter format (`limbic::nn::mlp`: per layer the weight `[n_out,
//!   n_in]` column-major — which is `Wᵀ` row-major, the `[n_in, n_out]` tensor used here — then
//!   the bias);
//! * the ensemble mean μ̄(x, u) of eq (2) through the input and output normalisation;
//! * the critic Q(x, u) through the state normalisation and the action box;
//! * the GAC dual g(η, ω) of eq (58) in the form of `limbic::gac::guide`.

use limbic::nn::{Activation, MlpSpec};
use tch::{Device, Kind, Tensor};

/// An MLP's parameters as leaf tensors (weights `[n_in, n_out]`, biases `[n_out]`).
pub struct MlpGraph {
    pub weights: Vec<Tensor>,
    pub biases: Vec<Tensor>,
    pub activation: Activation,
}

pub fn activate(activation: Activation, z: &Tensor) -> Tensor {
    match activation {
        Activation::Tanh => z.tanh(),
        Activation::Silu => z * z.sigmoid(),
        // Written as the native code computes it (exact for large z, unlike torch's
        // thresholded softplus).
        Activation::Softplus => z.relu() + (-z.abs()).exp().log1p(),
    }
}

impl MlpGraph {
    /// The MLP of `spec` with limbic-format `params`, on `device`; with `requires_grad` the
    /// parameters are leaves that collect gradients.
    pub fn new(spec: &MlpSpec, params: &[f64], device: Device, requires_grad: bool) -> Self {
        assert_eq!(params.len(), spec.n_params(), "parameter count");
        let (mut weights, mut biases, mut at) = (Vec::new(), Vec::new(), 0);
        for w in spec.sizes.windows(2) {
            let (n_in, n_out) = (w[0], w[1]);
            let wt = Tensor::from_slice(&params[at..at + n_in * n_out])
                .view([n_in as i64, n_out as i64])
                .to_device(device)
                .set_requires_grad(requires_grad);
            at += n_in * n_out;
            let b = Tensor::from_slice(&params[at..at + n_out])
                .to_device(device)
                .set_requires_grad(requires_grad);
            at += n_out;
            weights.push(wt);
            biases.push(b);
        }
        MlpGraph {
            weights,
            biases,
            activation: spec.activation,
        }
    }

    /// `x`: `[B, n_in]` → `[B, n_out]` (hidden layers activated, the output linear).
    pub fn forward(&self, x: &Tensor) -> Tensor {
        let last = self.weights.len() - 1;
        let mut h = x.shallow_clone();
        for (l, (w, b)) in self.weights.iter().zip(&self.biases).enumerate() {
            let z = h.matmul(w) + b;
            h = if l < last {
                activate(self.activation, &z)
            } else {
                z
            };
        }
        h
    }

    /// The parameters' gradients after a backward pass, in limbic's parameter layout.
    pub fn gradient(&self) -> Vec<f64> {
        let mut g = Vec::new();
        for (w, b) in self.weights.iter().zip(&self.biases) {
            g.extend(crate::values(&w.grad()));
            g.extend(crate::values(&b.grad()));
        }
        g
    }

    /// The parameters in limbic's layout.
    pub fn parameters(&self) -> Vec<f64> {
        let mut p = Vec::new();
        for (w, b) in self.weights.iter().zip(&self.biases) {
            p.extend(crate::values(w));
            p.extend(crate::values(b));
        }
        p
    }
}

/// (x − mean) / std elementwise, with constants from the host.
fn encode(x: &Tensor, mean: &[f64], std: &[f64]) -> Tensor {
    let d = x.device();
    (x - crate::tensor(mean, d)) / crate::tensor(std, d)
}

/// The ensemble mean μ̄(x, u) = x + m_Δ + s_Δ · 1/N Σₙ μₙ(enc(x, u)), `x` `[D]`, `u` `[A]`.
pub struct EnsembleGraph<'a> {
    pub members: &'a [MlpGraph],
    pub input_mean: &'a [f64],
    pub input_std: &'a [f64],
    pub output_mean: &'a [f64],
    pub output_std: &'a [f64],
}

impl EnsembleGraph<'_> {
    pub fn mean_next(&self, x: &Tensor, u: &Tensor) -> Tensor {
        let d = x.size()[0];
        let input = encode(&Tensor::cat(&[x, u], 0), self.input_mean, self.input_std).unsqueeze(0);
        let sum = self
            .members
            .iter()
            .map(|m| m.forward(&input).squeeze_dim(0).narrow(0, 0, d))
            .reduce(|a, b| a + b)
            .expect("at least one member");
        let mean = sum / self.members.len() as f64;
        let dev = x.device();
        x + crate::tensor(self.output_mean, dev) + crate::tensor(self.output_std, dev) * mean
    }
}

/// Q(x, u) of the critic: its input is [(x − m)/s, (u − centre)/half].
pub struct CriticGraph<'a> {
    pub critic: &'a MlpGraph,
    pub state_mean: &'a [f64],
    pub state_std: &'a [f64],
    pub action_centre: &'a [f64],
    pub action_half: &'a [f64],
}

impl CriticGraph<'_> {
    pub fn q(&self, x: &Tensor, u: &Tensor) -> Tensor {
        let input = Tensor::cat(
            &[
                encode(x, self.state_mean, self.state_std),
                encode(u, self.action_centre, self.action_half),
            ],
            0,
        );
        self.critic.forward(&input.unsqueeze(0)).view(-1).get(0)
    }
}

/// The GAC dual (eq 58 as `limbic::gac::guide` writes it, without its constant):
/// g(η, ω) = ηε − ωκ + ½[(η+ω) log|2π(η+ω)F| − η log|2πΣ| + g₀ᵀFg₀], F = (ηΣ⁻¹ − H₀)⁻¹.
/// `h0` is column-major m × m (symmetric).
pub fn gac_dual(
    eta: &Tensor,
    omega: &Tensor,
    sigma2: &[f64],
    g0: &[f64],
    h0: &[f64],
    kl_bound: f64,
    entropy_bound: f64,
) -> Tensor {
    let m = sigma2.len() as i64;
    let dev = eta.device();
    let log_2pi = (2.0 * std::f64::consts::PI).ln();
    let inv_sigma = crate::tensor(&sigma2.iter().map(|s| 1.0 / s).collect::<Vec<_>>(), dev).diag(0);
    let h0 = crate::tensor(h0, dev).view([m, m]).tr();
    let a = eta * inv_sigma - h0;
    let f = a.inverse();
    let log_det_f = -a.logdet();
    let s = eta + omega;
    let g0 = crate::tensor(g0, dev);
    let gfg = g0.dot(&f.mv(&g0));
    let log_det_sigma: f64 = sigma2.iter().map(|v| v.ln()).sum();
    let mf = m as f64;
    let log_det_2pi_sf = (s.log() + log_2pi) * mf + log_det_f;
    eta * kl_bound - omega * entropy_bound
        + (&s * log_det_2pi_sf - eta * (mf * log_2pi + log_det_sigma) + gfg) * 0.5
}

/// A scalar tensor's gradient with respect to `inputs`, kept differentiable (for Hessians).
pub fn gradient(y: &Tensor, inputs: &[&Tensor], create_graph: bool) -> Vec<Tensor> {
    Tensor::run_backward(&[y], inputs, true, create_graph)
}

/// ∂y/∂x of a vector `y` `[n]` with respect to `x` `[k]`: `[n, k]`, one backward pass per row.
pub fn jacobian(y: &Tensor, x: &Tensor) -> Tensor {
    let n = y.size()[0];
    let rows: Vec<Tensor> = (0..n)
        .map(|i| gradient(&y.get(i), &[x], false).remove(0))
        .collect();
    Tensor::stack(&rows, 0)
}

/// ∇ₓy and ∇²ₓy of a scalar `y`: `[k]` and `[k, k]`.
pub fn gradient_hessian(y: &Tensor, x: &Tensor) -> (Tensor, Tensor) {
    let g = gradient(y, &[x], true).remove(0);
    let k = g.size()[0];
    let rows: Vec<Tensor> = (0..k)
        .map(|i| gradient(&g.get(i), &[x], false).remove(0))
        .collect();
    (g.detach(), Tensor::stack(&rows, 0))
}

/// A leaf tensor of `values` that collects gradients.
pub fn leaf(values: &[f64], device: Device) -> Tensor {
    crate::tensor(values, device).set_requires_grad(true)
}

/// The kind every tensor here has.
pub const KIND: Kind = Kind::Double;
