//! The amygdala network of paper §IV-B (Fig. 4, Table I): populations LA, BA, ITCd, ITCv of N
//! cells and one CeM cell with shunting short-term-memory dynamics (eq 38)
//!
//!   τx dxᵢ/dt = −A xᵢ + (B − xᵢ) Sᵢ⁺ − (C + xᵢ) Sᵢ⁻,
//!
//! with the excitatory and inhibitory inputs of Table I, and long-term-memory weights that
//! learn by the Oja-like rules of eq (39) (every step) and eq (40) (once per episode, against
//! the moving reward baseline of eq 41).
//!
//! **Integration.** With the inputs S± held over a step, eq (38) is linear in xᵢ, so each step
//! uses its exact solution (exponential Euler):
//! x ← x∞ + (x − x∞) e^{−(A + S⁺ + S⁻) Δt/τx}, x∞ = (B S⁺ − C S⁻)/(A + S⁺ + S⁻).
//! It is stable for every Δt and keeps x in [−C, B]; for constant inputs it converges to the
//! equilibria of eqs (42)–(44) (with the paper's A = 10, τx = 0.1, Δt = 1e-3 explicit Euler
//! would also be stable — its limit is Δt < 2τx/(A + S⁺ + S⁻) — but not bound-preserving for
//! large inputs).
//!
//! **Which weights learn from what** (paper §IV-B, READING-NOTES §8): W_LA→BA, W_LA→ITCd and
//! W_BA→CeM receive the positive reinforcing signal R⁺; W_BA→ITCv and W_ITCv→CeM the
//! complementary R⁻. The paper gives the stimulus weights W_E→LA a decay rate (D = 0.01) but no
//! reinforcing signal; with R⁺ their Oja equilibrium for a unit CS would be W = 0 (the forgetting
//! term R²W outgrows the Hebbian term), silencing LA, so limbic lets them only decay slowly — a
//! sensory trace that starts at `initial_stimulus_weight`. The one-to-one ITCd→ITCv inhibition is
//! fixed (the paper's "all weights but W_ITCd"). The decay rates are the paper's, with its
//! D_LA^ITCv read as LA→ITCd and D_ITCv^ITCv as ITCv→CeM.

use crate::rng::Rng;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AmygdalaConfig {
    /// Cells per population (paper: 20).
    pub cells: usize,
    /// Stimulus inputs E_k.
    pub inputs: usize,
    /// Passive decay A, upper bound B, lower bound −C, time constant τx (paper: 10, 2, 0, 0.1).
    pub a: f64,
    pub b: f64,
    pub c: f64,
    pub tau_x: f64,
    /// τ_W of the weight dynamics (paper: 0.4).
    pub tau_w: f64,
    /// Gains f_L (stimulus to LA) and f_C (ITCv inhibition of CeM) (paper: 5, 10).
    pub f_l: f64,
    pub f_c: f64,
    /// Decay rates D of W_E→LA, W_LA→BA, W_LA→ITCd, W_BA→ITCv, W_BA→CeM, W_ITCv→CeM
    /// (paper: 0.01, 0.01, 0.8, 0.8, 1.2, 1.2).
    pub decay: [f64; 6],
    /// Fixed one-to-one ITCd→ITCv inhibition weight (not given by the paper).
    pub itcd_to_itcv: f64,
    /// Initial learned weights are drawn uniformly from [0, initial_weight].
    pub initial_weight: f64,
    /// Initial stimulus weights W_E→LA (all equal).
    pub initial_stimulus_weight: f64,
}

impl AmygdalaConfig {
    /// The parameters of the paper's fear-conditioning simulation (§IV-B).
    pub fn paper() -> Self {
        AmygdalaConfig {
            cells: 20,
            // The conditioned and the unconditioned stimulus both reach LA (§IV-B: "the LA can
            // receive and process some conditioned or unconditioned stimuli").
            inputs: 2,
            a: 10.0,
            b: 2.0,
            c: 0.0,
            tau_x: 0.1,
            tau_w: 0.4,
            f_l: 5.0,
            f_c: 10.0,
            decay: [0.01, 0.01, 0.8, 0.8, 1.2, 1.2],
            itcd_to_itcv: 1.0,
            initial_weight: 0.1,
            initial_stimulus_weight: 1.0,
        }
    }
}

/// The excitatory/inhibitory drive that Table I gives each population, kept for tests.
#[derive(Debug, Clone, Default)]
pub struct Drives {
    pub la: Vec<f64>,
    pub ba: Vec<f64>,
    pub itcd: Vec<f64>,
    pub itcv_exc: Vec<f64>,
    pub itcv_inh: Vec<f64>,
    pub cem_exc: f64,
    pub cem_inh: f64,
}

/// Scratch for [`Amygdala::step`]'s drives, so that a step allocates nothing. Not part of the
/// network's state: never saved, and any two are equal.
#[derive(Debug, Clone, Default)]
pub struct DrivesScratch(Drives);

impl PartialEq for DrivesScratch {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Amygdala {
    pub config: AmygdalaConfig,
    #[serde(skip)]
    scratch: DrivesScratch,
    // STM activities.
    pub la: Vec<f64>,
    pub ba: Vec<f64>,
    pub itcd: Vec<f64>,
    pub itcv: Vec<f64>,
    pub cem: f64,
    // LTM weights, row-major [post][pre].
    pub w_e_la: Vec<f64>,
    pub w_la_ba: Vec<f64>,
    pub w_la_itcd: Vec<f64>,
    pub w_ba_itcv: Vec<f64>,
    pub w_ba_cem: Vec<f64>,
    pub w_itcv_cem: Vec<f64>,
}

fn relu(v: f64) -> f64 {
    v.max(0.0)
}

/// One exact step of eq (38) with the inputs held.
fn shunt(x: f64, s_plus: f64, s_minus: f64, cfg: &AmygdalaConfig, dt: f64) -> f64 {
    let rate = cfg.a + s_plus + s_minus;
    let target = (cfg.b * s_plus - cfg.c * s_minus) / rate;
    target + (x - target) * (-rate * dt / cfg.tau_x).exp()
}

/// W ← W + (Δt/τ_W)(−D W + R [post]⁺ [pre]⁺ᵀ − R² W)   (eq 39; `coincidence` is the
/// [post]⁺[pre]⁺ᵀ term, R its reinforcing signal).
fn oja_step(w: &mut [f64], post: &[f64], pre: &[f64], decay: f64, r: f64, rate: f64) {
    let n_pre = pre.len();
    for (i, &p) in post.iter().enumerate() {
        let p = relu(p);
        for (j, &q) in pre.iter().enumerate() {
            let k = i * n_pre + j;
            w[k] += rate * (-decay * w[k] + r * p * relu(q) - r * r * w[k]);
        }
    }
}

impl Amygdala {
    pub fn new(config: AmygdalaConfig, rng: &mut Rng) -> Self {
        let (n, k) = (config.cells, config.inputs);
        let mut init = |len: usize| {
            (0..len)
                .map(|_| rng.uniform_in(0.0, config.initial_weight))
                .collect::<Vec<_>>()
        };
        Amygdala {
            la: vec![0.0; n],
            ba: vec![0.0; n],
            itcd: vec![0.0; n],
            itcv: vec![0.0; n],
            cem: 0.0,
            w_e_la: vec![config.initial_stimulus_weight; n * k],
            w_la_ba: init(n * n),
            w_la_itcd: init(n * n),
            w_ba_itcv: init(n * n),
            w_ba_cem: init(n),
            w_itcv_cem: init(n),
            config,
            scratch: DrivesScratch::default(),
        }
    }

    /// Table I's inputs S⁺, S⁻ from the current activities.
    pub fn drives(&self, e: &[f64], e_ild: f64, e_ilv: f64) -> Drives {
        let mut d = Drives::default();
        self.drives_into(e, e_ild, e_ilv, &mut d);
        d
    }

    /// [`Amygdala::drives`] into `d`, reusing its vectors.
    pub fn drives_into(&self, e: &[f64], e_ild: f64, e_ilv: f64, d: &mut Drives) {
        let cfg = &self.config;
        let n = cfg.cells;
        let dot = |w: &[f64], x: &[f64], i: usize| -> f64 {
            (0..x.len()).map(|j| w[i * x.len() + j] * relu(x[j])).sum()
        };
        let fill = |v: &mut Vec<f64>, f: &dyn Fn(usize) -> f64| {
            v.clear();
            v.extend((0..n).map(f));
        };
        fill(&mut d.la, &|i| {
            cfg.f_l
                * (0..e.len())
                    .map(|j| self.w_e_la[i * e.len() + j] * e[j])
                    .sum::<f64>()
        });
        fill(&mut d.ba, &|i| dot(&self.w_la_ba, &self.la, i));
        fill(&mut d.itcd, &|i| dot(&self.w_la_itcd, &self.la, i) + e_ild);
        fill(&mut d.itcv_exc, &|i| {
            dot(&self.w_ba_itcv, &self.ba, i) + e_ilv
        });
        fill(&mut d.itcv_inh, &|i| cfg.itcd_to_itcv * relu(self.itcd[i]));
        d.cem_exc = dot(&self.w_ba_cem, &self.ba, 0);
        d.cem_inh = cfg.f_c * dot(&self.w_itcv_cem, &self.itcv, 0);
    }

    /// Advance the activities by Δt under stimulus `e` and IL inputs (eq 38, Table I).
    pub fn step(&mut self, e: &[f64], e_ild: f64, e_ilv: f64, dt: f64) {
        assert_eq!(e.len(), self.config.inputs, "stimulus size");
        let mut d = std::mem::take(&mut self.scratch.0);
        self.drives_into(e, e_ild, e_ilv, &mut d);
        let cfg = &self.config;
        for i in 0..cfg.cells {
            self.la[i] = shunt(self.la[i], d.la[i], 0.0, cfg, dt);
            self.ba[i] = shunt(self.ba[i], d.ba[i], 0.0, cfg, dt);
            self.itcd[i] = shunt(self.itcd[i], d.itcd[i], 0.0, cfg, dt);
            self.itcv[i] = shunt(self.itcv[i], d.itcv_exc[i], d.itcv_inh[i], cfg, dt);
        }
        self.cem = shunt(self.cem, d.cem_exc, d.cem_inh, cfg, dt);
        self.scratch.0 = d;
    }

    /// Per-step learning (eq 39) with reinforcing signals R⁺ and R⁻ over Δt (the stimulus
    /// weights only decay, see the module notes).
    pub fn learn_step(&mut self, e: &[f64], r_plus: f64, r_minus: f64, dt: f64) {
        let cfg = &self.config;
        let rate = dt / cfg.tau_w;
        let [d_e, d_lb, d_li, d_bi, d_bc, d_ic] = cfg.decay;
        let cem = [self.cem];
        oja_step(&mut self.w_e_la, &self.la, e, d_e, 0.0, rate);
        oja_step(&mut self.w_la_ba, &self.ba, &self.la, d_lb, r_plus, rate);
        oja_step(
            &mut self.w_la_itcd,
            &self.itcd,
            &self.la,
            d_li,
            r_plus,
            rate,
        );
        oja_step(
            &mut self.w_ba_itcv,
            &self.itcv,
            &self.ba,
            d_bi,
            r_minus,
            rate,
        );
        oja_step(&mut self.w_ba_cem, &cem, &self.ba, d_bc, r_plus, rate);
        oja_step(&mut self.w_itcv_cem, &cem, &self.itcv, d_ic, r_minus, rate);
    }
}

/// Σ_t [post]⁺ [pre]⁺ᵀ over an episode for each learned weight matrix (eq 40).
#[derive(Debug, Clone, PartialEq)]
pub struct Coincidences {
    la_ba: Vec<f64>,
    la_itcd: Vec<f64>,
    ba_itcv: Vec<f64>,
    ba_cem: Vec<f64>,
    itcv_cem: Vec<f64>,
}

fn outer_add(sum: &mut [f64], post: &[f64], pre: &[f64]) {
    let n_pre = pre.len();
    for (i, &p) in post.iter().enumerate() {
        let p = relu(p);
        for (j, &q) in pre.iter().enumerate() {
            sum[i * n_pre + j] += p * relu(q);
        }
    }
}

impl Coincidences {
    pub fn zeros(net: &Amygdala) -> Self {
        Coincidences {
            la_ba: vec![0.0; net.w_la_ba.len()],
            la_itcd: vec![0.0; net.w_la_itcd.len()],
            ba_itcv: vec![0.0; net.w_ba_itcv.len()],
            ba_cem: vec![0.0; net.w_ba_cem.len()],
            itcv_cem: vec![0.0; net.w_itcv_cem.len()],
        }
    }

    pub fn accumulate(&mut self, net: &Amygdala, _stimulus: &[f64]) {
        let cem = [net.cem];
        outer_add(&mut self.la_ba, &net.ba, &net.la);
        outer_add(&mut self.la_itcd, &net.itcd, &net.la);
        outer_add(&mut self.ba_itcv, &net.itcv, &net.ba);
        outer_add(&mut self.ba_cem, &cem, &net.ba);
        outer_add(&mut self.itcv_cem, &cem, &net.itcv);
    }
}

/// eq (40): ΔW = Δt/(τ_W T)(−D W + dR Σ_t [post]⁺[pre]⁺ᵀ − dR² W), with dR⁺ = `ers` for the
/// paths LA→BA, LA→ITCd, BA→CeM and dR⁻ = −ers for BA→ITCv, ITCv→CeM. A negative dR makes
/// the Hebbian term anti-Hebbian; weights stay ≥ 0, since Table I fixes the sign of every
/// connection.
pub fn oja_episode_update(net: &mut Amygdala, c: &Coincidences, ers: f64, dt: f64, steps: usize) {
    let cfg = net.config.clone();
    let rate = dt / (cfg.tau_w * steps as f64);
    let [_, d_lb, d_li, d_bi, d_bc, d_ic] = cfg.decay;
    let update = |w: &mut [f64], sum: &[f64], d: f64, r: f64| {
        for (w, s) in w.iter_mut().zip(sum) {
            *w += rate * (-d * *w + r * s - r * r * *w);
            *w = w.max(0.0);
        }
    };
    update(&mut net.w_la_ba, &c.la_ba, d_lb, ers);
    update(&mut net.w_la_itcd, &c.la_itcd, d_li, ers);
    update(&mut net.w_ba_cem, &c.ba_cem, d_bc, ers);
    update(&mut net.w_ba_itcv, &c.ba_itcv, d_bi, -ers);
    update(&mut net.w_itcv_cem, &c.itcv_cem, d_ic, -ers);
}

/// Activities (STM) and weights (LTM); the sizes and constants come from the configuration.
impl crate::persist::Snapshot for Amygdala {
    fn save(&self, w: &mut crate::persist::Writer) {
        for v in [&self.la, &self.ba, &self.itcd, &self.itcv] {
            w.f64s(v);
        }
        w.f64(self.cem);
        for v in [
            &self.w_e_la,
            &self.w_la_ba,
            &self.w_la_itcd,
            &self.w_ba_itcv,
            &self.w_ba_cem,
            &self.w_itcv_cem,
        ] {
            w.f64s(v);
        }
    }
    fn restore(
        &mut self,
        r: &mut crate::persist::Reader<'_>,
    ) -> Result<(), crate::error::PersistError> {
        for v in [&mut self.la, &mut self.ba, &mut self.itcd, &mut self.itcv] {
            r.f64s_into("amygdala activities", v)?;
        }
        self.cem = r.f64()?;
        for v in [
            &mut self.w_e_la,
            &mut self.w_la_ba,
            &mut self.w_la_itcd,
            &mut self.w_ba_itcv,
            &mut self.w_ba_cem,
            &mut self.w_itcv_cem,
        ] {
            r.f64s_into("amygdala weights", v)?;
        }
        Ok(())
    }
}

impl crate::persist::Snapshot for Coincidences {
    fn save(&self, w: &mut crate::persist::Writer) {
        for v in [
            &self.la_ba,
            &self.la_itcd,
            &self.ba_itcv,
            &self.ba_cem,
            &self.itcv_cem,
        ] {
            w.f64s(v);
        }
    }
    fn restore(
        &mut self,
        r: &mut crate::persist::Reader<'_>,
    ) -> Result<(), crate::error::PersistError> {
        for v in [
            &mut self.la_ba,
            &mut self.la_itcd,
            &mut self.ba_itcv,
            &mut self.ba_cem,
            &mut self.itcv_cem,
        ] {
            r.f64s_into("amygdala coincidences", v)?;
        }
        Ok(())
    }
}
