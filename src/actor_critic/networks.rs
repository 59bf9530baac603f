use super::ActorCriticConfig;
use crate::dynamics::{Normalizer, ReplayBuffer};
use crate::nn::{AdamConfig, Mlp, MlpSpec, MlpWorkspace, NativeNetwork, Network, Precision};
use crate::persist::Snapshot;
use crate::rng::Rng;
use serde::Serialize;

/// Actor, critic and target critic with the normalisation they share.
#[derive(Debug, Clone)]
pub struct ActorCritic {
    pub config: ActorCriticConfig,
    n: usize,
    m: usize,
    /// Centre and half-width of the action box.
    centre: Vec<f64>,
    half: Vec<f64>,
    pub(crate) critic: NativeNetwork,
    pub(crate) target: Mlp,
    target_ws: MlpWorkspace,
    pub(crate) actor: NativeNetwork,
    pub(crate) state_norm: Normalizer,
    scratch: Scratch,
    /// Bumped by every change of the networks (their f32 copies follow it).
    pub(super) version: u64,
    pub(super) inference: super::inference::Inference,
}

#[derive(Debug, Clone, Default)]
struct Scratch {
    xn: Vec<f64>,
    xu: Vec<f64>,
    xnu: Vec<f64>,
    r: Vec<f64>,
    y: Vec<f64>,
    q: Vec<f64>,
    jac: Vec<f64>,
    single: Vec<f64>,
    out: Vec<f64>,
    grad: Vec<f64>,
    hess: Vec<f64>,
    /// Executed actions in normalised units and their Q, for the imitation term.
    taken: Vec<f64>,
    q_taken: Vec<f64>,
}

#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct TrainStats {
    /// Mean squared Bellman error over the updates (eq 10).
    pub critic_loss: f64,
    /// Mean Q(x, μθ(x)) over the actor's batches (the objective of eq 9).
    pub actor_q: f64,
    pub updates: usize,
}

impl ActorCritic {
    pub fn new(
        config: ActorCriticConfig,
        n: usize,
        lower: &[f64],
        upper: &[f64],
        rng: &mut Rng,
    ) -> Self {
        let m = lower.len();
        let mut critic_sizes = vec![n + m];
        critic_sizes.extend_from_slice(&config.hidden);
        critic_sizes.push(1);
        let mut actor_sizes = vec![n];
        actor_sizes.extend_from_slice(&config.hidden);
        actor_sizes.push(m);
        let critic = NativeNetwork::new(
            MlpSpec::new(critic_sizes, config.activation),
            AdamConfig::with_learning_rate(config.critic_learning_rate),
            &mut rng.fork(),
        );
        let actor = NativeNetwork::new(
            MlpSpec::new(actor_sizes, config.activation),
            AdamConfig::with_learning_rate(config.actor_learning_rate),
            &mut rng.fork(),
        );
        let target = critic.mlp.clone();
        let target_ws = target.workspace();
        ActorCritic {
            n,
            m,
            centre: lower
                .iter()
                .zip(upper)
                .map(|(l, u)| 0.5 * (l + u))
                .collect(),
            half: lower
                .iter()
                .zip(upper)
                .map(|(l, u)| 0.5 * (u - l))
                .collect(),
            critic,
            target,
            target_ws,
            actor,
            state_norm: Normalizer::identity(n),
            scratch: Scratch::default(),
            version: 0,
            // f64 unless the agent asks for its planning precision.
            inference: super::inference::Inference::with_precision(crate::nn::Precision::F64),
            config,
        }
    }

    /// The critic's network, the state normalisation, and the action box's centre and
    /// half-width (its input is [(x − m)/s, (u − centre)/half]); for cross-checks.
    pub fn critic_parts(&self) -> (&NativeNetwork, &Normalizer, &[f64], &[f64]) {
        (&self.critic, &self.state_norm, &self.centre, &self.half)
    }

    /// The networks, target and normaliser without buffers or inference copies (a background
    /// learning's copy, made in the caller's thread).
    pub fn training_copy(&self) -> Self {
        let target = self.target.clone();
        ActorCritic {
            config: self.config.clone(),
            n: self.n,
            m: self.m,
            centre: self.centre.clone(),
            half: self.half.clone(),
            critic: self.critic.without_buffers(),
            target_ws: target.workspace(),
            target,
            actor: self.actor.without_buffers(),
            state_norm: self.state_norm.clone(),
            scratch: Scratch::default(),
            version: self.version,
            inference: super::inference::Inference::with_precision(self.inference.precision),
        }
    }

    /// [`ActorCritic::training_copy`] into this one's allocations.
    pub fn copy_training_state_from(&mut self, other: &ActorCritic) {
        if (self.n, self.m) != (other.n, other.m) || self.target.spec() != other.target.spec() {
            *self = other.training_copy();
            return;
        }
        self.config.clone_from(&other.config);
        self.centre.clone_from(&other.centre);
        self.half.clone_from(&other.half);
        self.critic.copy_state_from(&other.critic);
        self.actor.copy_state_from(&other.actor);
        self.target
            .params_mut()
            .copy_from_slice(other.target.params());
        self.state_norm.clone_from(&other.state_norm);
        self.version = other.version;
        self.inference.invalidate();
    }

    /// The actor's layer sizes and activation.
    pub fn actor_spec(&self) -> &MlpSpec {
        self.actor.spec()
    }

    pub fn guide_variance(&self) -> f64 {
        self.config.guide_std * self.config.guide_std
    }

    fn encode_state(&self, x: &[f64], out: &mut [f64]) {
        self.state_norm.encode_into(x, out)
    }

    /// μθ(x): the actor's action, inside the box.
    pub fn policy(&mut self, x: &[f64], u: &mut [f64]) {
        let (n, m) = (self.n, self.m);
        let mut xn = std::mem::take(&mut self.scratch.single);
        xn.resize(n, 0.0);
        self.encode_state(x, &mut xn);
        let mut out = std::mem::take(&mut self.scratch.out);
        out.resize(m, 0.0);
        if let Some(f) = self.fast() {
            for (o, &y) in out.iter_mut().zip(f.actor.forward(&xn)) {
                *o = y as f64;
            }
        } else {
            self.actor.forward(&xn, 1, &mut out);
        }
        for j in 0..m {
            u[j] = self.centre[j] + self.half[j] * out[j].tanh();
        }
        self.scratch.out = out;
        self.scratch.single = xn;
    }

    /// Q(x, u) with its gradient (n + m) and Hessian ((n + m)², column-major) with respect to
    /// the raw (x, u), through the normalisation.
    pub fn q_derivatives(
        &mut self,
        x: &[f64],
        u: &[f64],
        grad: &mut [f64],
        hess: &mut [f64],
    ) -> f64 {
        let (n, m) = (self.n, self.m);
        let k = n + m;
        let mut xu = std::mem::take(&mut self.scratch.single);
        xu.resize(k, 0.0);
        self.encode_state(x, &mut xu[..n]);
        for j in 0..m {
            xu[n + j] = (u[j] - self.centre[j]) / self.half[j];
        }
        let q = self.critic_derivatives(&xu, 0, grad, hess);
        self.scratch.single = xu;
        let scale = |i: usize| {
            if i < n {
                1.0 / self.state_norm.std[i]
            } else {
                1.0 / self.half[i - n]
            }
        };
        for i in 0..k {
            grad[i] *= scale(i);
            for j in 0..k {
                hess[j * k + i] *= scale(i) * scale(j);
            }
        }
        q
    }

    /// Q(x, u), its full gradient (n + m) and the Hessian ∇²ᵤQ alone (m × m), through the
    /// normalisation: what the guide policy of eqs (52–53) needs.
    pub fn q_action_derivatives(
        &mut self,
        x: &[f64],
        u: &[f64],
        grad: &mut [f64],
        hess_uu: &mut [f64],
    ) -> f64 {
        let (n, m) = (self.n, self.m);
        let k = n + m;
        let mut xu = std::mem::take(&mut self.scratch.single);
        xu.resize(k, 0.0);
        self.encode_state(x, &mut xu[..n]);
        for j in 0..m {
            xu[n + j] = (u[j] - self.centre[j]) / self.half[j];
        }
        let q = self.critic_derivatives(&xu, n, grad, hess_uu);
        self.scratch.single = xu;
        for i in 0..k {
            grad[i] /= if i < n {
                self.state_norm.std[i]
            } else {
                self.half[i - n]
            };
        }
        for j in 0..m {
            for i in 0..m {
                hess_uu[j * m + i] /= self.half[i] * self.half[j];
            }
        }
        q
    }

    /// Q(x, u) alone (one forward pass of the critic).
    pub fn q_only(&mut self, x: &[f64], u: &[f64]) -> f64 {
        let (n, m) = (self.n, self.m);
        let mut xu = std::mem::take(&mut self.scratch.single);
        xu.resize(n + m, 0.0);
        self.encode_state(x, &mut xu[..n]);
        for j in 0..m {
            xu[n + j] = (u[j] - self.centre[j]) / self.half[j];
        }
        let mut q = [0.0];
        if let Some(f) = self.fast() {
            q[0] = f.critic.forward(&xu)[0] as f64;
        } else {
            self.critic.forward(&xu, 1, &mut q);
        }
        self.scratch.single = xu;
        q[0]
    }

    /// The critic's value, gradient and Hessian of inputs[first..] at a normalised input, in
    /// the inference precision.
    fn critic_derivatives(
        &mut self,
        xu: &[f64],
        first: usize,
        grad: &mut [f64],
        hess: &mut [f64],
    ) -> f64 {
        match self.fast() {
            Some(f) => f.critic.gradient_hessian_from(xu, first, grad, hess),
            None => self
                .critic
                .input_gradient_hessian_from(xu, first, grad, hess),
        }
    }

    pub fn q_value(&mut self, x: &[f64], u: &[f64]) -> f64 {
        let k = self.n + self.m;
        let (mut g, mut h) = (
            std::mem::take(&mut self.scratch.grad),
            std::mem::take(&mut self.scratch.hess),
        );
        g.resize(k, 0.0);
        h.resize(k * k, 0.0);
        let q = self.q_derivatives(x, u, &mut g, &mut h);
        self.scratch.grad = g;
        self.scratch.hess = h;
        q
    }

    /// The squared TD error of eq (46): [Q(x,u) − (r + γ Q′(x′, μθ(x′)))]².
    pub fn squared_td_error(&mut self, x: &[f64], u: &[f64], r: f64, next: &[f64]) -> f64 {
        let (n, m) = (self.n, self.m);
        let k = n + m;
        let mut xu = std::mem::take(&mut self.scratch.single);
        xu.resize(k, 0.0);
        self.encode_state(next, &mut xu[..n]);
        self.scratch.out.resize(m, 0.0);
        self.actor.forward(&xu[..n], 1, &mut self.scratch.out);
        for j in 0..m {
            xu[n + j] = self.scratch.out[j].tanh();
        }
        let q_next = self.target.forward(&mut self.target_ws, &xu, 1)[0];
        self.encode_state(x, &mut xu[..n]);
        for j in 0..m {
            xu[n + j] = (u[j] - self.centre[j]) / self.half[j];
        }
        let mut q = [0.0];
        self.critic.forward(&xu, 1, &mut q);
        self.scratch.single = xu;
        let e = q[0] - (r + self.config.discount * q_next);
        e * e
    }

    /// `config.updates_per_episode` steps of eq (10) for the critic and eq (9) for the actor on
    /// minibatches drawn from `data`, each followed by the target critic's Polyak update.
    pub fn train(&mut self, data: &ReplayBuffer, rng: &mut Rng) -> TrainStats {
        self.train_in(Precision::F64, data, rng)
    }

    /// [`ActorCritic::train`] with the critic's and actor's passes in `precision` (f32: on the
    /// deterministic kernel with f64 master weights, [`crate::nn::train32`]).
    pub fn train_in(
        &mut self,
        precision: Precision,
        data: &ReplayBuffer,
        rng: &mut Rng,
    ) -> TrainStats {
        self.touch();
        let (parts, critic, actor) = self.split();
        match precision {
            Precision::F64 => train_loop(parts, critic, actor, data, rng),
            Precision::F32 => train_loop(
                parts,
                &mut critic.f32_trainer(),
                &mut actor.f32_trainer(),
                data,
                rng,
            ),
        }
    }

    /// [`ActorCritic::train`] with the critic's and actor's arithmetic done by `critic` and
    /// `actor` (holding their parameters: a second backend, e.g. libtorch); the target critic
    /// and the normaliser stay here. The caller copies the trained parameters back
    /// ([`ActorCritic::networks_mut`]).
    pub fn train_on(
        &mut self,
        critic: &mut dyn Network,
        actor: &mut dyn Network,
        data: &ReplayBuffer,
        rng: &mut Rng,
    ) -> TrainStats {
        self.touch();
        let (parts, _, _) = self.split();
        train_loop(parts, critic, actor, data, rng)
    }

    /// Disjoint borrows: what training touches besides the two networks, and the networks.
    fn split(&mut self) -> (TrainingParts<'_>, &mut NativeNetwork, &mut NativeNetwork) {
        let ActorCritic {
            config,
            n,
            m,
            centre,
            half,
            critic,
            target,
            target_ws,
            actor,
            state_norm,
            scratch,
            ..
        } = self;
        let parts = TrainingParts {
            config,
            n: *n,
            m: *m,
            centre,
            half,
            target,
            target_ws,
            state_norm,
            scratch,
        };
        (parts, critic, actor)
    }

    /// The critic and the actor (to take back what a second backend trained).
    pub fn networks_mut(&mut self) -> (&mut NativeNetwork, &mut NativeNetwork) {
        self.touch();
        (&mut self.critic, &mut self.actor)
    }
}

/// Everything training touches besides the critic and the actor.
struct TrainingParts<'a> {
    config: &'a ActorCriticConfig,
    n: usize,
    m: usize,
    centre: &'a [f64],
    half: &'a [f64],
    target: &'a mut Mlp,
    target_ws: &'a mut MlpWorkspace,
    state_norm: &'a mut Normalizer,
    scratch: &'a mut Scratch,
}

fn train_loop(
    p: TrainingParts<'_>,
    critic: &mut dyn Network,
    actor: &mut dyn Network,
    data: &ReplayBuffer,
    rng: &mut Rng,
) -> TrainStats {
    let (n, m) = (p.n, p.m);
    let k = n + m;
    let mut stats = TrainStats::default();
    if data.is_empty() || p.config.updates_per_episode == 0 {
        return stats;
    }
    let mut states = Vec::with_capacity(data.len() * n);
    for t in data.iter() {
        states.extend_from_slice(t.state);
    }
    *p.state_norm = Normalizer::fit(&states, n);
    let b = p.config.batch_size.min(data.len());
    let gamma = p.config.discount;
    let s = &mut *p.scratch;
    s.xn.resize(b * n, 0.0);
    s.xu.resize(b * k, 0.0);
    s.xnu.resize(b * k, 0.0);
    s.r.resize(b, 0.0);
    s.y.resize(b, 0.0);
    s.q.resize(b, 0.0);
    s.out.resize(b * m, 0.0);
    s.jac.resize(b * k, 0.0);
    let imitation = p.config.imitation;
    if imitation > 0.0 {
        s.taken.resize(b * m, 0.0);
        s.q_taken.resize(b, 0.0);
    }
    for _ in 0..p.config.updates_per_episode {
        let s = &mut *p.scratch;
        for i in 0..b {
            let t = data.get(rng.below(data.len()));
            p.state_norm
                .encode_into(t.state, &mut s.xu[i * k..i * k + n]);
            for j in 0..m {
                s.xu[i * k + n + j] = (t.action[j] - p.centre[j]) / p.half[j];
            }
            p.state_norm
                .encode_into(t.next_state, &mut s.xn[i * n..(i + 1) * n]);
            s.r[i] = t.reward;
        }
        // TD target y = r + γ Q_φ′(x′, μθ(x′)) (eq 10, the expectation over πθ at its mean).
        actor.forward(&s.xn, b, &mut s.out);
        for i in 0..b {
            s.xnu[i * k..i * k + n].copy_from_slice(&s.xn[i * n..(i + 1) * n]);
            for j in 0..m {
                s.xnu[i * k + n + j] = s.out[i * m + j].tanh();
            }
        }
        let q_next = p.target.forward(p.target_ws, &s.xnu, b);
        for i in 0..b {
            s.y[i] = s.r[i] + gamma * q_next[i];
        }
        let y = &s.y;
        stats.critic_loss += critic.train_step(&s.xu, b, &mut |q, d| {
            let mut loss = 0.0;
            for i in 0..b {
                let e = q[i] - y[i];
                loss += e * e / b as f64;
                d[i] = 2.0 * e / b as f64;
            }
            loss
        });
        // DPG (eq 9): ascend Q(x, μθ(x)); the actor's outputs pass through tanh.
        for i in 0..b {
            s.xn[i * n..(i + 1) * n].copy_from_slice(&s.xu[i * k..i * k + n]);
        }
        if imitation > 0.0 {
            // Q(x, a) of the executed actions by the critic just updated, the one that also
            // rates μθ(x) below ([`super::imitation`]).
            critic.forward(&s.xu, b, &mut s.q_taken);
            for i in 0..b {
                s.taken[i * m..(i + 1) * m].copy_from_slice(&s.xu[i * k + n..(i + 1) * k]);
            }
        }
        let (critic, xu, xnu, jac, q) = (&mut *critic, &s.xu, &mut s.xnu, &mut s.jac, &mut s.q);
        let (taken, q_taken) = (&s.taken, &s.q_taken);
        stats.actor_q -= actor.train_step(&s.xn, b, &mut |out, d| {
            for i in 0..b {
                xnu[i * k..i * k + n].copy_from_slice(&xu[i * k..i * k + n]);
                for j in 0..m {
                    xnu[i * k + n + j] = out[i * m + j].tanh();
                }
            }
            critic.input_jacobian(xnu, b, q, jac);
            let mut objective = 0.0;
            for i in 0..b {
                objective += q[i] / b as f64;
                for j in 0..m {
                    let t = out[i * m + j].tanh();
                    d[i * m + j] = -jac[i * k + n + j] * (1.0 - t * t) / b as f64;
                }
            }
            if imitation > 0.0 {
                super::imitation::add_gradient(imitation, out, taken, q, q_taken, d);
            }
            -objective
        });
        let tau = p.config.polyak;
        for (t, c) in p.target.params_mut().iter_mut().zip(critic.parameters()) {
            *t = tau * c + (1.0 - tau) * *t;
        }
        stats.updates += 1;
    }
    stats.critic_loss /= stats.updates as f64;
    stats.actor_q /= stats.updates as f64;
    stats
}

impl ActorCritic {
    /// The arithmetic of the planning evaluations: [`ActorCritic::policy`], `q_only`,
    /// `q_action_derivatives`, `q_derivatives`. Training is f64 either way. The default of a
    /// new `ActorCritic` is f64; the agent sets its controller's `planning_precision`.
    pub fn set_inference_precision(&mut self, precision: Precision) {
        self.inference.precision = precision;
    }

    pub fn inference_precision(&self) -> Precision {
        self.inference.precision
    }

    /// Mark the networks changed (their f32 copies are rebuilt before the next use).
    pub(crate) fn touch(&mut self) {
        self.version += 1;
    }

    /// The f32 copies when planning in f32 ([`super::inference`]), rebuilt first if stale.
    pub(super) fn fast(&mut self) -> Option<&mut super::inference::Inference> {
        self.inference
            .current(self.version, &self.actor.mlp, &self.critic.mlp)
    }
}

impl Snapshot for ActorCritic {
    fn save(&self, w: &mut crate::persist::Writer) {
        self.critic.save(w);
        self.target.save(w);
        self.actor.save(w);
        self.state_norm.save(w);
    }
    fn restore(
        &mut self,
        r: &mut crate::persist::Reader<'_>,
    ) -> Result<(), crate::error::PersistError> {
        self.touch();
        self.critic.restore(r)?;
        self.target.restore(r)?;
        self.actor.restore(r)?;
        self.state_norm.restore(r)
    }
}
