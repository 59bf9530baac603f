//! Emotion modulation of the planning horizon (paper §IV-B, eqs 40–47): the state and reward
//! prediction errors and the episodic reward drive the amygdala network; its output
//! e = x_CeM sets the horizon. Two wirings are selectable (`emotion.variant`,
//! [`super::errors::Variant`]); both share the network, its learning rule and eq (47).
//!
//! **`limbic` (the default).** The errors are judged against the model's residual and their
//! own running statistics ([`super::errors`]), and every sign of trouble lengthens the horizon:
//! calm (1 − surprise, the larger squashed error) is LA's stimulus and excites the habit's
//! pathway LA → BA → CeM; surprise drives E_ILv, whose ITCv inhibits CeM and lowers e; an
//! episode below the baseline (ERS < 0, on the scale of the returns' own spread) adds tonic
//! E_ILv through the next episode (`ers_gain`). Calm and success let e rise and the habit
//! (H = 0) take over. Optionally (`deliberation_every`), a probe now and then compares the
//! habit with what planning finds ([`super::deliberation`]) and a habit that planning beats
//! keeps E_ILv up: the errors alone cannot tell a consistently poor habit from a good one.
//!
//! **`paper`** (its exact wiring, for comparison):
//! * **SPE (eq 45)** = KL(p(x̂) ‖ p(x)) between the ensemble's moment-matched prediction
//!   N(μ̂, diag σ̂²) of the state just observed and the observation's own distribution
//!   N(x, σ_obs² I) (READING-NOTES §6: a configured observation noise). Squashed by
//!   tanh(SPE / spe_scale) into [0, 1).
//! * **RPE (eq 46)** = the critic's squared TD error on the last transition, squashed the same
//!   way by `rpe_scale`.
//! * **ERS** = tanh((R − R̄)/ers_scale) with the episode return R and the baseline of eq (41).
//! * **Wiring (READING-NOTES §7).** The squashed SPE is the stimulus E of LA as a rate code:
//!   every LA cell receives the same scalar through its own weight. The squashed RPE, times
//!   `rpe_gain`, is E_ILv (E_ILd = 0). So a large SPE excites LA → BA → CeM and raises e,
//!   while a large RPE excites ITCv, which inhibits CeM and lowers e. At an episode's end the
//!   weights learn by eq (40) with dR⁺ = ERS and dR⁻ = −dR⁺ (READING-NOTES §8).
//!
//! **Horizon (eq 47, READING-NOTES §2).** H = clamp(round(H_max − k·e), 0, H_max). With
//! e ∈ [0, B] the default k = H_max / B lets the emotion span every horizon; the paper's
//! k = 5e-3 stays reachable through the configuration.

use super::amygdala::{oja_episode_update, Amygdala, AmygdalaConfig, Coincidences};
use super::deliberation::{action_value, cost_value, DeliberationMeasure, Probe};
use super::errors::{squash, RunningLog, Variant};
use crate::config::Check;
use crate::error::ConfigError;
use crate::persist::Snapshot;
use crate::rng::Rng;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EmotionConfig {
    pub amygdala: AmygdalaConfig,
    pub h_max: usize,
    /// k of eq (47).
    pub k: f64,
    /// Integration step of the network within one control period, s.
    pub network_dt: f64,
    /// σ_obs of the observation's distribution in the SPE.
    pub observation_std: f64,
    pub spe_scale: f64,
    pub rpe_scale: f64,
    pub rpe_gain: f64,
    pub ers_scale: f64,
    /// α of the moving reward baseline (eq 41).
    pub baseline_rate: f64,
    /// How the errors reach the network ([`Variant`]; `paper` is the paper's exact wiring).
    #[serde(default)]
    pub variant: Variant,
    /// Steps over which the running statistics of the errors average (variant `limbic`).
    #[serde(default = "default_window")]
    pub window: usize,
    /// The squashing σ(slope · (z − offset)) of the errors' z-scores (variant `limbic`).
    #[serde(default = "default_slope")]
    pub surprise_slope: f64,
    #[serde(default = "default_offset")]
    pub surprise_offset: f64,
    /// Tonic E_ILv through the next episode per unit of negative ERS (variant `limbic`).
    #[serde(default)]
    pub ers_gain: f64,
    /// The value of deliberation (variant `limbic`; 0: off; [`super::deliberation`]). Every
    /// `deliberation_every` decisions the controller plans at H_max from the habit's own
    /// rollout; what the plan is worth against that rollout (`deliberation_measure`: the cost
    /// it gains relative to the running mean of |J(habit)| over the errors' `window`, or how
    /// far it moves the action taken now), squashed against `deliberation_scale`, tells the
    /// emotion whether the habit is good enough here, and `deliberation_gain` times that value
    /// is tonic E_ILv until the next probe.
    #[serde(default)]
    pub deliberation_every: usize,
    /// What a probe's value measures ([`DeliberationMeasure`]: `cost` or `action`).
    #[serde(default)]
    pub deliberation_measure: DeliberationMeasure,
    #[serde(default = "default_deliberation_scale")]
    pub deliberation_scale: f64,
    /// Steps over which the `cost` measure's |J(habit)|‾ averages (None: the errors' `window`).
    /// A long memory keeps what was at stake while the habit could not balance, so that small
    /// gains around a balanced pole count as small.
    #[serde(default)]
    pub deliberation_window: Option<usize>,
    #[serde(default)]
    pub deliberation_gain: f64,
    /// The value of deliberation v also bounds the horizon from below until the next probe:
    /// H ≥ round(`deliberation_floor` · v · H_max) (0: off). Through E_ILv alone the value
    /// cannot bring planning fully back, because ITCv's hold on CeM is bounded by its learned
    /// weight; the floor lets a habit that planning clearly beats be planned around at H_max.
    #[serde(default)]
    pub deliberation_floor: f64,
    /// The share ρ of each probe in the value in force, v ← (1 − ρ) v + ρ v_probe (1: the last
    /// probe alone). Whether the habit is good enough is a property of the regime more than of
    /// one state, and a single probe whose two solver iterations found nothing would otherwise
    /// drop planning until the next one.
    #[serde(default = "default_deliberation_smoothing")]
    pub deliberation_smoothing: f64,
    /// A probe keeps the planner's warm start: J(habit) comes from pricing the habit's own
    /// rollout separately, and the probe's solve continues the previous plan, as MB's does
    /// (false: the probe plans from the habit's rollout, forgetting the plan it had).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub deliberation_warm: bool,
    /// The emotion-modulated controller's own `controller.replan_every` (null: that one): a
    /// setting of the emotion's, so that holding its plans leaves the MB and iLQR baselines as
    /// the paper's Algorithm 1, which solves at every decision.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub replan_every: Option<usize>,
    /// Eq (47)'s horizon as a gate: a decision that plans at all (H > 0) plans at H_max. A
    /// short horizon is often too short to learn the task from (a long pole swings up over
    /// more than a few steps), and with plans held between solves a full one costs about the
    /// same in the median decision.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub all_or_none: bool,
    /// The emotion's plans end at the running reward of eq (12), as the iLQR baseline's do,
    /// instead of the critic's value (eqs 17–19). The critic's value is what lets a short
    /// horizon see past its end; over a horizon that spans the task's own time scale it only
    /// adds its errors (on the Jaco arm with H_max = 25, seed 0, episodes 11–50: the hand stops
    /// 2.5 cm from the goal on average with the critic's value, 0.4 cm with the running reward).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub running_reward_terminal: bool,
}

fn default_deliberation_scale() -> f64 {
    0.05
}
fn default_deliberation_smoothing() -> f64 {
    1.0
}

fn default_window() -> usize {
    1000
}
fn default_slope() -> f64 {
    2.0
}
fn default_offset() -> f64 {
    1.0
}

impl EmotionConfig {
    pub fn validate(&self, c: &Check, max_horizon: usize) -> Result<(), ConfigError> {
        c.count("h_max", self.h_max, 1, max_horizon)?;
        c.non_negative("k", self.k)?;
        c.in_range("network_dt", self.network_dt, 1e-6, 1.0)?;
        c.positive("observation_std", self.observation_std)?;
        c.positive("spe_scale", self.spe_scale)?;
        c.positive("rpe_scale", self.rpe_scale)?;
        c.non_negative("rpe_gain", self.rpe_gain)?;
        c.positive("ers_scale", self.ers_scale)?;
        c.in_range("baseline_rate", self.baseline_rate, 1e-6, 1.0)?;
        c.count("window", self.window, 2, 100_000_000)?;
        c.in_range("surprise_slope", self.surprise_slope, 1e-3, 1e3)?;
        c.in_range("surprise_offset", self.surprise_offset, -10.0, 10.0)?;
        c.in_range("ers_gain", self.ers_gain, 0.0, 1e6)?;
        c.count("deliberation_every", self.deliberation_every, 0, 1_000_000)?;
        c.in_range("deliberation_scale", self.deliberation_scale, 1e-6, 1e6)?;
        c.in_range("deliberation_gain", self.deliberation_gain, 0.0, 1e6)?;
        if let Some(w) = self.deliberation_window {
            c.count("deliberation_window", w, 1, 100_000_000)?;
        }
        c.in_range("deliberation_floor", self.deliberation_floor, 0.0, 1.0)?;
        if let Some(n) = self.replan_every {
            c.count("replan_every", n, 1, max_horizon)?;
        }
        c.in_range(
            "deliberation_smoothing",
            self.deliberation_smoothing,
            1e-6,
            1.0,
        )?;
        let a = c.section("amygdala");
        a.count("cells", self.amygdala.cells, 1, 10_000)?;
        a.count("inputs", self.amygdala.inputs, 1, 1)?;
        a.positive("a", self.amygdala.a)?;
        a.positive("b", self.amygdala.b)?;
        a.non_negative("c", self.amygdala.c)?;
        a.positive("tau_x", self.amygdala.tau_x)?;
        a.positive("tau_w", self.amygdala.tau_w)?;
        Ok(())
    }
}

/// One step's emotional reading.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct EmotionReading {
    /// The squashed SPE and RPE that reached the network, in (0, 1).
    pub spe: f64,
    pub rpe: f64,
    pub emotion: f64,
    pub horizon: usize,
    /// The raw errors they came from (eq 45's KL, eq 46's squared TD error; 0 without a
    /// transition yet this episode).
    pub spe_raw: f64,
    pub rpe_raw: f64,
    /// The value of deliberation in force after this step's decision (0 without probes).
    pub deliberation: f64,
}

#[derive(Debug, Clone)]
pub struct EmotionModulator {
    pub config: EmotionConfig,
    pub network: Amygdala,
    coincidences: Coincidences,
    steps_this_episode: usize,
    /// R̄ of eq (41); None before the first episode ends.
    pub baseline: Option<f64>,
    /// The raw SPE and RPE of the last transition, not yet fed to the network.
    pending: Option<(f64, f64)>,
    /// Running statistics of ln SPE and ln RPE (variant `limbic`).
    pub spe_stats: RunningLog,
    pub rpe_stats: RunningLog,
    /// The ERS of the last episode's end (0 before one).
    pub last_ers: f64,
    /// Running mean absolute deviation of the returns about R̄ (variant `limbic`).
    pub return_deviation: Option<f64>,
    /// The value of deliberation of the last probe, and the running mean of |J(habit)|
    /// (None before the first probe).
    pub deliberation: f64,
    pub habit_cost_magnitude: Option<f64>,
}

/// KL(N(μ̂, diag σ̂²) ‖ N(x, σ_o² I)).
pub fn state_prediction_error(
    pred_mean: &[f64],
    pred_var: &[f64],
    observed: &[f64],
    obs_std: f64,
) -> f64 {
    let v0 = obs_std * obs_std;
    let mut kl = 0.0;
    for i in 0..observed.len() {
        let v1 = pred_var[i].max(1e-300);
        let d = pred_mean[i] - observed[i];
        kl += 0.5 * (v1 / v0 + d * d / v0 - 1.0 + (v0 / v1).ln());
    }
    kl
}

impl EmotionModulator {
    pub fn new(config: EmotionConfig, rng: &mut Rng) -> Self {
        let network = Amygdala::new(config.amygdala.clone(), rng);
        EmotionModulator {
            coincidences: Coincidences::zeros(&network),
            network,
            config,
            steps_this_episode: 0,
            baseline: None,
            pending: None,
            spe_stats: RunningLog::default(),
            rpe_stats: RunningLog::default(),
            last_ers: 0.0,
            return_deviation: None,
            deliberation: 0.0,
            habit_cost_magnitude: None,
        }
    }

    /// Whether the decision of the step just taken ([`EmotionModulator::step`]) is a probe of
    /// the value of deliberation: the episode's first, then every `deliberation_every`-th.
    pub fn deliberation_probe_due(&self) -> bool {
        let every = self.config.deliberation_every;
        self.config.variant == Variant::Limbic
            && every > 0
            && self
                .steps_this_episode
                .saturating_sub(1)
                .is_multiple_of(every)
    }

    /// A probe's outcome: the habit's rollout planned from (its cost is the plan's start),
    /// the plan found, and how far it moved the action taken now.
    pub fn observe_deliberation(&mut self, probe: Probe) {
        let Probe {
            habit_cost,
            plan_cost,
            action_shift,
        } = probe;
        if !(habit_cost.is_finite() && plan_cost.is_finite() && action_shift.is_finite()) {
            return;
        }
        // Averaged over the errors' window (or `deliberation_window`; in probes), so that the
        // scale is what is at stake in the task over several episodes, not just in the states
        // of the last few probes: once the habit balances, its small gains there count as small.
        let every = self.config.deliberation_every.max(1) as f64;
        let window = self
            .config
            .deliberation_window
            .unwrap_or(self.config.window);
        let rate = (every / window as f64).min(1.0);
        let magnitude = match self.habit_cost_magnitude {
            None => habit_cost.abs(),
            Some(m) => (1.0 - rate) * m + rate * habit_cost.abs(),
        };
        self.habit_cost_magnitude = Some(magnitude);
        let scale = self.config.deliberation_scale;
        let probed = match self.config.deliberation_measure {
            DeliberationMeasure::Cost => cost_value(habit_cost, plan_cost, scale, magnitude),
            DeliberationMeasure::Action => action_value(action_shift, scale),
        };
        let rho = self.config.deliberation_smoothing;
        self.deliberation = if rho >= 1.0 {
            probed
        } else {
            (1.0 - rho) * self.deliberation + rho * probed
        };
    }

    /// Remember the prediction errors of the transition just observed (raw SPE and RPE).
    pub fn observe_errors(&mut self, spe: f64, rpe: f64) {
        self.pending = Some((spe, rpe));
    }

    /// The squashed SPE and RPE of the pending errors, and the network's inputs (LA stimulus
    /// E, E_ILv) they give. Consumes the pending errors (and, for `limbic`, adds them to the
    /// running statistics after judging them).
    fn inputs(&mut self) -> (f64, f64, f64, f64) {
        let cfg = &self.config;
        match cfg.variant {
            Variant::Paper => {
                let (raw_s, raw_r) = self.pending.take().unwrap_or((0.0, 0.0));
                let spe = (raw_s / cfg.spe_scale).tanh();
                let rpe = (raw_r / cfg.rpe_scale).tanh();
                (spe, rpe, spe, cfg.rpe_gain * rpe)
            }
            Variant::Limbic => {
                // No transition yet this episode: the errors are as usual (z = 0).
                let (zs, zr) = match self.pending.take() {
                    Some((raw_s, raw_r)) => {
                        let z = (self.spe_stats.z(raw_s), self.rpe_stats.z(raw_r));
                        self.spe_stats.update(raw_s, cfg.window);
                        self.rpe_stats.update(raw_r, cfg.window);
                        z
                    }
                    None => (0.0, 0.0),
                };
                let spe = squash(zs, cfg.surprise_slope, cfg.surprise_offset);
                let rpe = squash(zr, cfg.surprise_slope, cfg.surprise_offset);
                // Either error unusually large is a surprise. Calm excites the habit's pathway
                // (LA → BA → CeM); surprise and a failed last episode drive the top-down
                // inhibition (ITCv) that lowers e and lengthens the horizon.
                let surprise = spe.max(rpe);
                let e_ilv = cfg.rpe_gain * surprise
                    + cfg.ers_gain * (-self.last_ers).max(0.0)
                    + cfg.deliberation_gain * self.deliberation;
                (spe, rpe, 1.0 - surprise, e_ilv)
            }
        }
    }

    /// eq (47).
    pub fn horizon_for(&self, e: f64) -> usize {
        let h_max = self.config.h_max as f64;
        (h_max - self.config.k * e).round().clamp(0.0, h_max) as usize
    }

    /// The horizon the value of deliberation asks for at least (0 without probes).
    pub fn deliberation_horizon(&self) -> usize {
        if self.config.variant != Variant::Limbic {
            return 0;
        }
        let h_max = self.config.h_max as f64;
        (self.config.deliberation_floor * self.deliberation * h_max)
            .round()
            .clamp(0.0, h_max) as usize
    }

    /// Drive the network for one control period with the pending errors; returns the reading
    /// whose horizon the controller should use.
    pub fn step(&mut self, control_dt: f64) -> EmotionReading {
        let (spe_raw, rpe_raw) = self.pending.unwrap_or((0.0, 0.0));
        let (spe, rpe, stimulus, e_ilv) = self.inputs();
        let cfg = &self.config;
        let substeps = (control_dt / cfg.network_dt).round().max(1.0) as usize;
        let dt = control_dt / substeps as f64;
        for _ in 0..substeps {
            self.network.step(&[stimulus], 0.0, e_ilv, dt);
        }
        self.coincidences.accumulate(&self.network, &[stimulus]);
        self.steps_this_episode += 1;
        let emotion = self.network.cem;
        EmotionReading {
            spe,
            rpe,
            emotion,
            horizon: self.horizon_for(emotion).max(self.deliberation_horizon()),
            spe_raw,
            rpe_raw,
            deliberation: self.deliberation,
        }
    }

    /// End of an episode with return R: ERS against R̄ (eqs 40–41), the weight update, and a
    /// fresh accumulation. Returns the ERS.
    ///
    /// The paper's ERS is tanh((R − R̄)/ers_scale). In the `limbic` variant the scale is the
    /// running mean absolute deviation of the returns about R̄ (same rate α as eq 41; until
    /// it exists, ers_scale), so that "worse than usual" means the same on any task and at any
    /// stage of learning; and an episode in which the emotion made no decision (the random
    /// warm-up) leaves the baseline alone: it says nothing about the controller.
    pub fn end_episode(&mut self, episode_return: f64, control_dt: f64) -> f64 {
        let limbic = self.config.variant == Variant::Limbic;
        if limbic && self.steps_this_episode == 0 {
            self.pending = None;
            self.last_ers = 0.0;
            return 0.0;
        }
        let baseline = self.baseline.unwrap_or(episode_return);
        let scale = match (limbic, self.return_deviation) {
            (true, Some(dev)) => dev.max(1e-9),
            _ => self.config.ers_scale,
        };
        let ers = ((episode_return - baseline) / scale).tanh();
        if limbic && self.baseline.is_some() {
            let a = self.config.baseline_rate;
            let dev = (episode_return - baseline).abs();
            self.return_deviation = Some(match self.return_deviation {
                None => dev,
                Some(old) => (1.0 - a) * old + a * dev,
            });
        }
        if self.steps_this_episode > 0 {
            oja_episode_update(
                &mut self.network,
                &self.coincidences,
                ers,
                control_dt,
                self.steps_this_episode,
            );
        }
        let a = self.config.baseline_rate;
        self.baseline = Some((1.0 - a) * baseline + a * episode_return);
        self.coincidences = Coincidences::zeros(&self.network);
        self.steps_this_episode = 0;
        self.pending = None;
        self.last_ers = ers;
        ers
    }
}

impl Snapshot for EmotionModulator {
    fn save(&self, w: &mut crate::persist::Writer) {
        self.network.save(w);
        self.coincidences.save(w);
        w.u64(self.steps_this_episode as u64);
        w.opt_f64(self.baseline);
        w.bool(self.pending.is_some());
        let (s, r) = self.pending.unwrap_or((0.0, 0.0));
        w.f64(s);
        w.f64(r);
        self.spe_stats.save(w);
        self.rpe_stats.save(w);
        w.f64(self.last_ers);
        w.opt_f64(self.return_deviation);
        w.f64(self.deliberation);
        w.opt_f64(self.habit_cost_magnitude);
    }
    fn restore(
        &mut self,
        r: &mut crate::persist::Reader<'_>,
    ) -> Result<(), crate::error::PersistError> {
        self.network.restore(r)?;
        self.coincidences.restore(r)?;
        self.steps_this_episode = r.usize()?;
        self.baseline = r.opt_f64()?;
        let has = r.bool()?;
        let p = (r.f64()?, r.f64()?);
        self.pending = has.then_some(p);
        self.spe_stats.restore(r)?;
        self.rpe_stats.restore(r)?;
        self.last_ers = r.f64()?;
        self.return_deviation = r.opt_f64()?;
        self.deliberation = r.f64()?;
        self.habit_cost_magnitude = r.opt_f64()?;
        Ok(())
    }
}
