//! iLQR with box-constrained controls (Tassa, Mansard & Todorov 2014) on a learned model:
//! the inner optimiser of H-step model-based control (Algorithm 1).
//!
//! It minimises the discounted cost J = Σ_{k<H} γ^k c(x_k, u_k) + c_H(x_H) with
//! c = −r = (x − xᵍ)ᵀQ(x − xᵍ) + uᵀRu (eq 12, READING-NOTES §1) subject to x_{k+1} = f(x_k, u_k)
//! and l ≤ u_k ≤ u. The terminal cost is either the state term of the running cost (the
//! traditional baseline) or −γ^H V(x_H) from a value function (eq 13, the paper's H-step
//! control). Each iteration linearises the model along the nominal trajectory, runs the
//! backward pass (a box QP per step yields the feed-forward step and the free set for the
//! feedback gain; Levenberg–Marquardt-style regularisation μ on V_xx, raised when a QP Hessian
//! is not positive definite) and a forward pass with a backtracking line search on the actual
//! cost, with clamped controls.

use super::box_qp::{BoxQp, QpError};

mod backward;
mod budget;
mod evaluate;
mod forward;
mod interface;
use super::dynamics::Dynamics;
use budget::{fits, Phase};
pub use budget::{PhaseCosts, SolveLimits, Spread};
pub use interface::{ControlError, IlqrConfig, IlqrStats, IlqrTimings, Terminal, TerminalValue};

use crate::reward::QuadraticReward;
use std::time::Instant;

/// Reusable iLQR workspace for one state/control size; grows with the horizon.
#[derive(Debug, Clone)]
pub struct Ilqr {
    pub config: IlqrConfig,
    n: usize,
    m: usize,
    xs: Vec<f64>,
    new_xs: Vec<f64>,
    new_us: Vec<f64>,
    next: Vec<f64>,
    fx: Vec<f64>,
    fu: Vec<f64>,
    k: Vec<f64>,
    gain: Vec<f64>,
    vx: Vec<f64>,
    vxx: Vec<f64>,
    qx: Vec<f64>,
    qu: Vec<f64>,
    qxx: Vec<f64>,
    quu: Vec<f64>,
    qux: Vec<f64>,
    quu_reg: Vec<f64>,
    qux_reg: Vec<f64>,
    reg: Vec<f64>,
    quu_k: Vec<f64>,
    term_grad: Vec<f64>,
    term_hess: Vec<f64>,
    tmp: Vec<f64>,
    tmp2: Vec<f64>,
    lower_k: Vec<f64>,
    upper_k: Vec<f64>,
    free_rhs: Vec<f64>,
    qp: BoxQp,
    mu: f64,
    timings: IlqrTimings,
    /// Limits of the next solves (none by default); see [`SolveLimits`].
    pub limits: SolveLimits,
    /// Measured phase costs that predict what fits a deadline.
    pub costs: PhaseCosts,
    batch_xs: Vec<f64>,
    batch_us: Vec<f64>,
    batch_plans: usize,
    adopted: evaluate::Adopted,
    evaluation_timings: IlqrTimings,
    /// The line search's candidates of the last batched pass (states [k][c][n], controls).
    cand_xs: Vec<f64>,
    cand_us: Vec<f64>,
    cand_count: usize,
}

/// Line-search step sizes evaluated together. Measured (`limbic bench`, cart-pole H = 6): about
/// two trials per iteration, but a pair evaluated side by side was no faster than trials one at
/// a time — the model pass of two candidates costs 1.2× one, and every candidate's terminal
/// value must be priced — so the search tries one step size at a time.
const LINE_SEARCH_BATCH: usize = 1;

impl Ilqr {
    pub fn new(config: IlqrConfig, n: usize, m: usize) -> Self {
        let z = |len: usize| vec![0.0; len];
        Ilqr {
            mu: config.mu_init,
            config,
            n,
            m,
            xs: Vec::new(),
            new_xs: Vec::new(),
            new_us: Vec::new(),
            next: Vec::new(),
            fx: Vec::new(),
            fu: Vec::new(),
            k: Vec::new(),
            gain: Vec::new(),
            vx: z(n),
            vxx: z(n * n),
            qx: z(n),
            qu: z(m),
            qxx: z(n * n),
            quu: z(m * m),
            qux: z(m * n),
            quu_reg: z(m * m),
            qux_reg: z(m * n),
            reg: z(m * n.max(m)),
            quu_k: z(m),
            term_grad: z(n),
            term_hess: z(n * n),
            tmp: z(n * n),
            tmp2: z(n * m),
            lower_k: z(m),
            upper_k: z(m),
            free_rhs: z(n.max(m)),
            qp: BoxQp::new(m),
            timings: IlqrTimings::default(),
            limits: SolveLimits::default(),
            costs: PhaseCosts::default(),
            batch_xs: Vec::new(),
            batch_us: Vec::new(),
            batch_plans: 0,
            adopted: evaluate::Adopted::default(),
            evaluation_timings: IlqrTimings::default(),
            cand_xs: Vec::new(),
            cand_us: Vec::new(),
            cand_count: 0,
        }
    }

    fn reserve(&mut self, h: usize) {
        let (n, m) = (self.n, self.m);
        self.xs.resize((h + 1) * n, 0.0);
        self.new_xs.resize((h + 1) * n, 0.0);
        self.new_us.resize(h * m, 0.0);
        self.next.resize(h * n, 0.0);
        self.fx.resize(h * n * n, 0.0);
        self.fu.resize(h * n * m, 0.0);
        self.k.resize(h * m, 0.0);
        self.gain.resize(h * m * n, 0.0);
    }

    /// The feedback gains K_0..K_{H−1} of the last backward pass (n × m each, element (i, a)
    /// at i·m + a: the control a's gain on the state i).
    pub fn gains(&self, horizon: usize) -> &[f64] {
        &self.gain[..horizon * self.m * self.n]
    }

    /// The planned states x_0..x_H of the last solve.
    pub fn states(&self, horizon: usize) -> &[f64] {
        &self.xs[..(horizon + 1) * self.n]
    }

    /// Optimise the controls `us` (H · m values: the initial guess on entry, the solution on
    /// exit) from the state `x0`.
    #[allow(clippy::too_many_arguments)]
    pub fn solve(
        &mut self,
        model: &mut dyn Dynamics,
        reward: &QuadraticReward,
        discount: f64,
        terminal: &mut Terminal,
        x0: &[f64],
        lower: &[f64],
        upper: &[f64],
        us: &mut [f64],
    ) -> Result<IlqrStats, ControlError> {
        let (n, m) = (self.n, self.m);
        check(x0, n, "initial state")?;
        if lower.len() != m || upper.len() != m {
            return Err(ControlError::Dimension {
                what: "control bounds",
                expected: m,
                got: lower.len(),
            });
        }
        for i in 0..m {
            if lower[i] > upper[i] || !lower[i].is_finite() || !upper[i].is_finite() {
                return Err(QpError::InvertedBounds {
                    index: i,
                    lower: lower[i],
                    upper: upper[i],
                }
                .into());
            }
            if reward.r_diag[i] <= 0.0 {
                return Err(ControlError::ControlCostNotPositive {
                    index: i,
                    value: reward.r_diag[i],
                });
            }
        }
        if us.is_empty() || !us.len().is_multiple_of(m) {
            return Err(ControlError::EmptyHorizon);
        }
        check(us, us.len(), "initial controls")?;
        let h = us.len() / m;
        self.reserve(h);
        for k in 0..h {
            for j in 0..m {
                us[k * m + j] = us[k * m + j].clamp(lower[j], upper[j]);
            }
        }
        let mut stats = IlqrStats::default();
        self.timings = IlqrTimings::default();
        // The plan evaluation that chose an adopted start belongs to this decision.
        let evaluation = std::mem::take(&mut self.evaluation_timings);
        stats.timings.forward += evaluation.forward;
        self.timings.terminal += evaluation.terminal;
        self.timings.terminal_forward += evaluation.terminal_forward;
        let limits = self.limits;
        // Whether fx, fu belong to the current trajectory (after a rejected line search they
        // still do: the trajectory did not change).
        let mut linearized;
        let mut cost = match self.take_adopted(x0, us) {
            // An evaluated start (anytime planning): its rollout is in xs already.
            Some(cost) => {
                linearized = false;
                cost
            }
            None => {
                // The initial rollout and the first linearisation in one pass of the model.
                let t = Instant::now();
                self.xs[..n].copy_from_slice(x0);
                model.rollout_linearize(
                    us,
                    h,
                    &mut self.xs,
                    &mut self.next,
                    &mut self.fx,
                    &mut self.fu,
                );
                stats.timings.jacobians += t.elapsed().as_secs_f64();
                linearized = true;
                let t = Instant::now();
                let c = self.trajectory_cost(reward, discount, terminal, us);
                stats.timings.forward += t.elapsed().as_secs_f64();
                c
            }
        };
        stats.initial_cost = cost;
        self.mu = self.config.mu_init;
        let max_iterations = limits
            .max_iterations
            .map_or(self.config.max_iterations, |l| {
                l.min(self.config.max_iterations)
            });
        for iter in 1..=max_iterations {
            let needed: &[Phase] = if linearized {
                &[Phase::Backward, Phase::Trial]
            } else {
                &[Phase::Linearize, Phase::Backward, Phase::Trial]
            };
            if !fits(&limits, self.costs.predict(needed, h)) {
                self.costs.skipped(needed);
                stats.budget_stopped = true;
                break;
            }
            stats.iterations = iter;
            if !linearized {
                let t = Instant::now();
                model.linearize(
                    &self.xs[..h * n],
                    us,
                    h,
                    &mut self.next,
                    &mut self.fx,
                    &mut self.fu,
                );
                let s = t.elapsed().as_secs_f64();
                stats.timings.jacobians += s;
                self.costs.observe(Phase::Linearize, s, h);
                linearized = true;
            }

            // Backward pass, raising μ until every QP Hessian is positive definite.
            let t_backward = Instant::now();
            let (dv1, dv2) = loop {
                match self.backward(
                    reward,
                    discount,
                    terminal,
                    us,
                    lower,
                    upper,
                    h,
                    &mut stats.timings,
                ) {
                    Ok(dv) => break dv,
                    Err(ControlError::Qp(QpError::NotPositiveDefinite)) => {
                        self.mu =
                            (self.mu * self.config.mu_factor).max(self.config.mu_min.max(1e-6));
                        if self.mu > self.config.mu_max {
                            return Err(ControlError::Regularisation);
                        }
                    }
                    Err(e) => return Err(e),
                }
            };
            self.costs
                .observe(Phase::Backward, t_backward.elapsed().as_secs_f64(), h);

            // Forward pass with a backtracking line search on the actual cost: step sizes
            // 1, 1/2, 1/4, ..., LINE_SEARCH_BATCH of them per batched pass (the first step
            // size that is accepted wins, as in a sequential search).
            let t = Instant::now();
            let mut accepted = None;
            let mut alpha = 1.0;
            let mut trial = 0;
            while trial < self.config.line_search_steps && accepted.is_none() {
                // (the first pass was part of the iteration that was judged to fit)
                if trial > 0 && !fits(&limits, self.costs.predict(&[Phase::Trial], h)) {
                    self.costs.skipped(&[Phase::Trial]);
                    stats.budget_stopped = true;
                    break;
                }
                let pair = (self.config.line_search_steps - trial).min(LINE_SEARCH_BATCH);
                let mut alphas = [0.0; LINE_SEARCH_BATCH];
                for (c, a) in alphas.iter_mut().enumerate() {
                    *a = alpha * 0.5f64.powi(c as i32);
                }
                let mut costs = [0.0; LINE_SEARCH_BATCH];
                let t_trial = Instant::now();
                stats.trials += pair;
                self.forward_batch(
                    model,
                    reward,
                    discount,
                    terminal,
                    us,
                    lower,
                    upper,
                    h,
                    &alphas[..pair],
                    &mut costs,
                );
                self.costs
                    .observe(Phase::Trial, t_trial.elapsed().as_secs_f64(), h);
                for c in 0..pair {
                    let (a, new_cost) = (alphas[c], costs[c]);
                    let expected = -(a * dv1 + a * a * dv2);
                    let improvement = cost - new_cost;
                    if new_cost.is_finite()
                        && improvement > 0.0
                        && (expected <= 0.0 || improvement / expected > 1e-4)
                    {
                        self.take_candidate(c, h);
                        accepted = Some(new_cost);
                        break;
                    }
                }
                trial += pair;
                alpha *= 0.5f64.powi(pair as i32);
            }
            stats.timings.forward += t.elapsed().as_secs_f64();
            match accepted {
                Some(new_cost) => {
                    us.copy_from_slice(&self.new_us[..h * m]);
                    std::mem::swap(&mut self.xs, &mut self.new_xs);
                    linearized = false;
                    let relative = (cost - new_cost) / cost.abs().max(1e-12);
                    cost = new_cost;
                    self.mu /= self.config.mu_factor;
                    if self.mu < self.config.mu_min {
                        self.mu = 0.0;
                    }
                    if relative < self.config.tolerance {
                        stats.converged = true;
                        break;
                    }
                }
                None if stats.budget_stopped => break,
                None => {
                    // No improving step: converged if the expected improvement is negligible,
                    // otherwise regularise more and try again.
                    if -(dv1 + dv2) <= self.config.tolerance * cost.abs().max(1e-12) {
                        stats.converged = true;
                        break;
                    }
                    self.mu = (self.mu * self.config.mu_factor).max(self.config.mu_min.max(1e-6));
                    if self.mu > self.config.mu_max {
                        break;
                    }
                }
            }
        }
        stats.cost = cost;
        stats.timings.terminal += self.timings.terminal;
        stats.timings.terminal_forward += self.timings.terminal_forward;
        Ok(stats)
    }
}

fn check(v: &[f64], expected: usize, what: &'static str) -> Result<(), ControlError> {
    if v.len() != expected {
        return Err(ControlError::Dimension {
            what,
            expected,
            got: v.len(),
        });
    }
    match v.iter().position(|x| !x.is_finite()) {
        Some(index) => Err(ControlError::NonFinite { what, index }),
        None => Ok(()),
    }
}

/// The feed-forward steps k of the last solve: the box QP of the next solve's first backward
/// pass starts from them (a warm start across decisions), so they are part of a saved state.
/// Everything else is rebuilt by each solve.
impl crate::persist::Snapshot for Ilqr {
    fn save(&self, w: &mut crate::persist::Writer) {
        w.f64s(&self.k);
    }
    fn restore(
        &mut self,
        r: &mut crate::persist::Reader<'_>,
    ) -> Result<(), crate::error::PersistError> {
        let k = r.f64s()?;
        if !k.len().is_multiple_of(self.m.max(1)) {
            return Err(crate::error::PersistError::Corrupt(
                "iLQR warm start of an impossible length".into(),
            ));
        }
        self.k = k;
        Ok(())
    }
}
