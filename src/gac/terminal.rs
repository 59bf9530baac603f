//! The terminal value of H-step control (eqs 17–19): at the predicted terminal state x_H the
//! guide policy π̂ is formed around the actor (eqs 52–55, Q expanded at u₀ = μθ(x_H)); its mean
//! û_H (clamped into the action box) is the greedy terminal action, and
//!
//!   V(x_H) = Q(x_H, û_H),  Vₓ = ∇ₓQ(x, û_H)|x_H,  Vₓₓ = ∇²ₓQ(x, û_H)|x_H,
//!
//! with û_H held fixed in the derivatives as in the paper. Vₓₓ is projected onto the negative
//! semi-definite matrices so that the iLQR backward pass sees a concave value (READING-NOTES §3).
//! The same guide mean, at the current state, is the model-free GAC action of H = 0 (eq 37).

use super::guide::{make_negative_definite, Guide, GuideProblem};
use crate::actor_critic::ActorCritic;
use crate::control::TerminalValue;

/// Scratch space for the guide computation, sized for n states and m controls.
#[derive(Debug, Clone)]
pub struct GuideWorkspace {
    n: usize,
    m: usize,
    pub problem: GuideProblem,
    u0: Vec<f64>,
    grad: Vec<f64>,
    hess: Vec<f64>,
    /// The last solve's duals, the next solve's starting point.
    duals: (f64, f64),
}

impl GuideWorkspace {
    pub fn new(n: usize, m: usize) -> Self {
        GuideWorkspace {
            n,
            m,
            problem: GuideProblem::new(m),
            u0: vec![0.0; m],
            grad: vec![0.0; n + m],
            hess: vec![0.0; (n + m) * (n + m)],
            duals: (1.0, 0.0),
        }
    }

    /// π̂ at state x (eqs 52–55); `action` receives its mean clamped into [lower, upper].
    pub fn guide_action(
        &mut self,
        ac: &mut ActorCritic,
        x: &[f64],
        lower: &[f64],
        upper: &[f64],
        action: &mut [f64],
    ) -> Guide {
        let (n, m) = (self.n, self.m);
        ac.policy(x, &mut self.u0);
        ac.q_action_derivatives(x, &self.u0, &mut self.grad, &mut self.hess[..m * m]);
        let p = &mut self.problem;
        let var = ac.guide_variance();
        for i in 0..m {
            p.mu[i] = self.u0[i];
            p.sigma2[i] = var;
            p.g0[i] = self.grad[n + i];
            for j in 0..m {
                p.h0[j * m + i] = self.hess[j * m + i];
            }
        }
        make_negative_definite(&mut p.h0, m, ac.config.gac.min_curvature);
        let guide = p.solve(&ac.config.gac, self.duals);
        if guide.feasible {
            self.duals = (guide.eta, guide.omega);
        }
        for i in 0..m {
            action[i] = p.mean[i].clamp(lower[i], upper[i]);
        }
        guide
    }
}

/// The critic-based terminal value handed to iLQR.
pub struct CriticTerminal<'a> {
    pub ac: &'a mut ActorCritic,
    pub ws: &'a mut GuideWorkspace,
    pub lower: &'a [f64],
    pub upper: &'a [f64],
    /// Receives û_H.
    pub u_hat: &'a mut [f64],
}

impl TerminalValue for CriticTerminal<'_> {
    fn value(&mut self, x: &[f64], grad: &mut [f64], hess: &mut [f64]) -> f64 {
        let (n, m) = (self.ws.n, self.ws.m);
        let k = n + m;
        self.ws
            .guide_action(self.ac, x, self.lower, self.upper, self.u_hat);
        let v = self
            .ac
            .q_derivatives(x, self.u_hat, &mut self.ws.grad, &mut self.ws.hess);
        grad[..n].copy_from_slice(&self.ws.grad[..n]);
        for j in 0..n {
            for i in 0..n {
                hess[j * n + i] = self.ws.hess[j * k + i];
            }
        }
        make_negative_definite(hess, n, 0.0);
        v
    }

    fn value_only(&mut self, x: &[f64], _grad: &mut [f64], _hess: &mut [f64]) -> f64 {
        self.ws
            .guide_action(self.ac, x, self.lower, self.upper, self.u_hat);
        self.ac.q_only(x, self.u_hat)
    }
}

/// The duals that warm-start the next guide solve; everything else is scratch.
impl crate::persist::Snapshot for GuideWorkspace {
    fn save(&self, w: &mut crate::persist::Writer) {
        w.f64(self.duals.0);
        w.f64(self.duals.1);
    }
    fn restore(
        &mut self,
        r: &mut crate::persist::Reader<'_>,
    ) -> Result<(), crate::error::PersistError> {
        self.duals = (r.f64()?, r.f64()?);
        Ok(())
    }
}
