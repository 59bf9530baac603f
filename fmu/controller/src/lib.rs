//! limbic-controller-fmu: the controller as an FMU model (FMI 2.0 and 3.0 Co-Simulation through
//! limbic-fmi), a sampled controller with the task's control period T. In each `fmi2DoStep(t,
//! h)` (or `fmi3DoStep`) that starts at a control instant the FMU takes the observation set for
//! time t, records the transition from its previous decision to it (reward computed from the
//! task or taken from the `reward` input), and decides the action that the master should apply
//! over [t, t + T]; steps h = T/n in between hold it (`limbic_fmi::sample_hold`).
//! In a step flagged `episode_end` it records the last transition and learns instead (when
//! `learning` is on), and the next step starts a new episode. This is exactly the in-process
//! learning loop (`Agent::act`, `record`, `end_episode`), so an FMU run and an in-process run
//! with the same seed are identical.
//!
//! The shared library is task-agnostic: the task comes from `resources/task.json`, and the
//! GUID in `modelDescription.xml` is a hash of that file, checked at instantiation.

mod parameters;
mod resources;
mod state;
pub mod variables;

use limbic::agent::{Agent, ControlLoop, DecisionMode, LoopError};
use limbic::nn::interchange::WeightFile;
use limbic::task::TaskConfig;
use limbic_fmi::{FmuError, FmuModel, Logger, SampleHold, Variable};
use parameters::build_agent;
pub use parameters::Parameters;
use std::path::Path;
use variables::*;

pub use resources::{INITIAL_STATE_FILE, TASK_FILE, WEIGHTS_FILE};

/// The exact text the FMU's `resources/task.json` holds (its GUID is a hash of it).
pub fn task_text(task: &TaskConfig) -> String {
    serde_json::to_string_pretty(task).expect("a task configuration serialises")
}

/// The GUID of a controller FMU for the task file `task_text`.
pub fn guid(task_text: &str) -> String {
    limbic_fmi::description::guid("limbic controller fmu layout 2", task_text)
}

/// What the last step produced.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Outputs {
    pub action: Vec<f64>,
    pub decision_time: f64,
    pub emotion: f64,
    pub spe: f64,
    pub rpe: f64,
    pub episode_return: f64,
    pub reward_last: f64,
    pub critic_loss: f64,
    pub ers: f64,
    pub spe_raw: f64,
    pub rpe_raw: f64,
    pub horizon_used: i32,
    pub iterations: i32,
    pub episodes: i32,
    pub steps: i32,
    pub kept_out: i32,
    pub out_of_range: i32,
}

pub struct ControllerFmu {
    task: TaskConfig,
    guid: String,
    variables: Vec<Variable>,
    params: Parameters,
    observation: Vec<f64>,
    reward_in: f64,
    episode_end: bool,
    out: Outputs,
    /// The agent and the parameters it was built with.
    agent: Option<(Agent, Parameters)>,
    /// The learning loop: the transition waiting for the next observation, and the last
    /// decision (nothing is allocated per step).
    control: ControlLoop,
    /// The state to return to on `fmi2Reset` (from `resources/initial_state.bin`, if any).
    initial_state: Option<Vec<u8>>,
    /// Networks every new agent starts from (`resources/weights.json`, if any: e.g. trained
    /// in PyTorch; see `limbic::nn::interchange`).
    weights: Option<WeightFile>,
    /// Where the master's communication steps lie in the control period.
    clock: SampleHold,
}

impl ControllerFmu {
    /// A model for `task` (whose file text is `task_text`), as `fmi2Instantiate` builds it.
    pub fn new(task: TaskConfig, task_text: &str) -> Self {
        let m = task.action_dim();
        ControllerFmu {
            guid: guid(task_text),
            variables: controller_variables(&task),
            params: Parameters::defaults(&task),
            observation: task
                .observation
                .iter()
                .map(|v| observation_start(v.min, v.max))
                .collect(),
            reward_in: 0.0,
            episode_end: false,
            out: Outputs {
                action: vec![0.0; m],
                ..Outputs::default()
            },
            agent: None,
            control: ControlLoop::new(),
            initial_state: None,
            weights: None,
            clock: SampleHold::new(task.control_dt),
            task,
        }
    }

    pub fn guid(&self) -> &str {
        &self.guid
    }

    fn apply(&mut self, d: state::Decoded) {
        self.params = d.params;
        self.observation = d.observation;
        self.reward_in = d.reward_in;
        self.episode_end = d.episode_end;
        self.out = d.out;
        self.agent = d.agent;
        self.control.set_pending(d.pending);
        self.clock = d.clock;
    }

    /// Build the agent if there is none or a structural parameter changed since.
    fn ensure_agent(&mut self, log: &Logger) -> Result<(), FmuError> {
        let key = self.params.structural();
        if self
            .agent
            .as_ref()
            .is_some_and(|(_, built)| built.structural() == key)
        {
            return Ok(());
        }
        if self.agent.is_some() {
            log.event("a fixed parameter changed: starting an untrained controller");
        }
        let mut agent = build_agent(&self.task, &self.params, self.weights.as_ref())?;
        if self.weights.is_some() {
            log.event(&format!(
                "the controller starts from resources/{WEIGHTS_FILE}"
            ));
        }
        agent.start_episode();
        self.agent = Some((agent, self.params));
        self.control.set_pending(None);
        Ok(())
    }

    fn step(&mut self, log: &Logger) -> Result<(), FmuError> {
        self.ensure_agent(log)?;
        let (params, reward_in) = (self.params, self.reward_in);
        let episode = self.out.episodes as u32;
        let (agent, _) = self.agent.as_mut().expect("ensured above");
        agent.set_exploration_std(params.exploration_std);
        agent.set_decision_budget(params.budget());
        agent.set_input_policy(params.input_policy());
        let mut native = agent.native_training();
        let fail = |e: LoopError| FmuError::new(e.to_string());
        let reward = params.external_reward.then_some(reward_in);
        let completed = self
            .control
            .complete(
                agent,
                &self.observation,
                episode,
                reward,
                params.learning,
                &mut native,
            )
            .map_err(fail)?;
        if let Some(c) = completed {
            self.out.reward_last = c.reward;
            if c.learned.is_some() {
                log.event(&format!(
                    "learning after {} steps of episode {}",
                    self.out.steps,
                    episode + 1
                ));
            }
            if c.kept_out {
                log.warning(&format!(
                    "episode {}, step {}: the transition into observation {:?} (reward {}) is \
                     far from every value seen and the model did not predict it: kept out of \
                     training",
                    episode + 1,
                    self.out.steps,
                    self.observation,
                    c.reward
                ));
            }
        }
        // Of the episode just ended in an episode_end step (the count restarts after it).
        self.out.kept_out = agent.gate.kept_out_episode as i32;
        self.out.out_of_range = agent.gate.out_of_range_episode as i32;
        self.out.episode_return = agent.episode_return();
        if self.episode_end {
            let ret = agent.episode_return();
            let learned = self
                .control
                .end_episode(agent, params.learning, &mut native)
                .map_err(fail)?;
            if let Some(l) = learned {
                self.out.ers = l.ers.unwrap_or(0.0);
                if let Some(last) = agent.last_learning() {
                    self.out.critic_loss = last.actor_critic.critic_loss;
                }
                let how = if l.background {
                    "learning in the background".to_string()
                } else {
                    format!("learned in {:.2} s", l.seconds)
                };
                log.event(&format!(
                    "episode {} ended: return {ret:.3}, {} steps; {how}",
                    episode + 1,
                    self.out.steps,
                ));
            } else {
                log.event(&format!(
                    "episode {} ended: return {ret:.3}, {} steps (learning off)",
                    episode + 1,
                    self.out.steps
                ));
            }
            self.out.episodes += 1;
            self.out.steps = 0;
            self.out.action.iter_mut().for_each(|a| *a = 0.0);
            self.out.horizon_used = 0;
            self.out.iterations = 0;
            self.out.decision_time = 0.0;
            return Ok(());
        }
        // With action_delay = 1 the plant applies this FMU's current output over the coming
        // period (a master stepping every FMU from the previous values): the decision is made
        // for the state after it, and the transition is recorded with it.
        let mode = DecisionMode {
            learning: params.learning,
            delayed: params.action_delay == 1,
        };
        let d = self
            .control
            .decide(agent, &self.out.action, mode)
            .map_err(fail)?;
        self.out.action.copy_from_slice(&d.action);
        // A background learning may have taken over at this decision.
        if let Some(last) = agent.last_learning() {
            self.out.critic_loss = last.actor_critic.critic_loss;
        }
        self.out.decision_time = d.seconds;
        self.out.horizon_used = d.horizon as i32;
        self.out.iterations = d.iterations as i32;
        if let Some(e) = &d.emotion {
            (self.out.emotion, self.out.spe, self.out.rpe) = (e.emotion, e.spe, e.rpe);
            (self.out.spe_raw, self.out.rpe_raw) = (e.spe_raw, e.rpe_raw);
        }
        self.out.steps += 1;
        Ok(())
    }
}

impl FmuModel for ControllerFmu {
    fn instantiate(resources: Option<&Path>, guid: &str, log: &Logger) -> Result<Self, FmuError> {
        let dir = resources.ok_or_else(|| {
            FmuError::new("no fmuResourceLocation: the task configuration is in resources/")
        })?;
        let path = dir.join(TASK_FILE);
        let text = std::fs::read_to_string(&path)
            .map_err(|e| FmuError::new(format!("cannot read {}: {e}", path.display())))?;
        let task = TaskConfig::from_json(&text, &path.display().to_string())
            .map_err(|e| FmuError::new(e.to_string()))?;
        let mut model = ControllerFmu::new(task, &text);
        if model.guid != guid {
            return Err(FmuError::new(format!(
                "fmuGUID {guid} does not match this FMU's {} (modelDescription.xml and \
                 resources/{TASK_FILE} are from different builds)",
                model.guid
            )));
        }
        let weights = dir.join(WEIGHTS_FILE);
        if weights.exists() {
            let text = std::fs::read_to_string(&weights)
                .map_err(|e| FmuError::new(format!("cannot read {}: {e}", weights.display())))?;
            let w = WeightFile::from_json(&text, &weights.display().to_string())
                .map_err(|e| FmuError::new(e.to_string()))?;
            // Check it against the controller now, not at the first step.
            build_agent(&model.task, &model.params, Some(&w))?;
            model.weights = Some(w);
        }
        let initial = dir.join(INITIAL_STATE_FILE);
        if initial.exists() {
            let bytes = std::fs::read(&initial)
                .map_err(|e| FmuError::new(format!("cannot read {}: {e}", initial.display())))?;
            model.restore_state(&bytes, log)?;
            log.event(&format!("started from {}", initial.display()));
            model.initial_state = Some(bytes);
        }
        Ok(model)
    }

    fn variables(&self) -> &[Variable] {
        &self.variables
    }

    fn exit_initialization(&mut self, log: &Logger) -> Result<(), FmuError> {
        self.ensure_agent(log)
    }

    fn get_real(&self, vr: u32) -> f64 {
        let layout = Layout::new(self.observation.len(), self.out.action.len());
        match vr {
            v if v < layout.reward() => self.observation[v as usize],
            v if v == layout.reward() => self.reward_in,
            v if v < layout.end() => self.out.action[(v - layout.action(0)) as usize],
            DECISION_TIME => self.out.decision_time,
            EMOTION => self.out.emotion,
            SPE => self.out.spe,
            RPE => self.out.rpe,
            EPISODE_RETURN => self.out.episode_return,
            REWARD_OUT => self.out.reward_last,
            CRITIC_LOSS => self.out.critic_loss,
            ERS => self.out.ers,
            SPE_RAW => self.out.spe_raw,
            RPE_RAW => self.out.rpe_raw,
            EXPLORATION_STD => self.params.exploration_std,
            EMOTION_GAIN => self.params.emotion_gain,
            DECISION_BUDGET => self.params.decision_budget,
            ERS_GAIN => self.params.ers_gain,
            _ => f64::NAN,
        }
    }

    fn get_integer(&self, vr: u32) -> i32 {
        match vr {
            METHOD => self.params.method,
            HORIZON => self.params.horizon,
            ILQR_HORIZON => self.params.ilqr_horizon,
            MAX_HORIZON => self.params.max_horizon,
            SEED => self.params.seed,
            MAX_ITERATIONS => self.params.max_iterations,
            EMOTION_VARIANT => self.params.emotion_variant,
            ACTION_DELAY => self.params.action_delay,
            INPUT_POLICY => self.params.input_policy,
            LEARNING_MODE => self.params.learning_mode,
            TAKEOVER_STEPS => self.params.takeover_steps,
            LEARN_EVERY_STEPS => self.params.learn_every_steps,
            HORIZON_USED => self.out.horizon_used,
            ITERATIONS => self.out.iterations,
            EPISODES => self.out.episodes,
            STEPS => self.out.steps,
            KEPT_OUT => self.out.kept_out,
            OUT_OF_RANGE => self.out.out_of_range,
            _ => 0,
        }
    }

    fn get_boolean(&self, vr: u32) -> bool {
        match vr {
            EPISODE_END => self.episode_end,
            LEARNING => self.params.learning,
            EXTERNAL_REWARD => self.params.external_reward,
            _ => false,
        }
    }

    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), FmuError> {
        let layout = Layout::new(self.observation.len(), self.out.action.len());
        match vr {
            v if v < layout.reward() => self.observation[v as usize] = value,
            v if v == layout.reward() => self.reward_in = value,
            EXPLORATION_STD => self.params.exploration_std = value,
            EMOTION_GAIN => self.params.emotion_gain = value,
            DECISION_BUDGET => self.params.decision_budget = value,
            ERS_GAIN => self.params.ers_gain = value,
            _ => return Err(FmuError::new(format!("Real {vr} cannot be set"))),
        }
        Ok(())
    }

    fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), FmuError> {
        match vr {
            METHOD => self.params.method = value,
            HORIZON => self.params.horizon = value,
            ILQR_HORIZON => self.params.ilqr_horizon = value,
            MAX_HORIZON => self.params.max_horizon = value,
            SEED => self.params.seed = value,
            MAX_ITERATIONS => self.params.max_iterations = value,
            EMOTION_VARIANT => self.params.emotion_variant = value,
            ACTION_DELAY => self.params.action_delay = value,
            INPUT_POLICY => self.params.input_policy = value,
            LEARNING_MODE => self.params.learning_mode = value,
            TAKEOVER_STEPS => self.params.takeover_steps = value,
            LEARN_EVERY_STEPS => self.params.learn_every_steps = value,
            _ => return Err(FmuError::new(format!("Integer {vr} cannot be set"))),
        }
        Ok(())
    }

    fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), FmuError> {
        match vr {
            EPISODE_END => self.episode_end = value,
            LEARNING => self.params.learning = value,
            EXTERNAL_REWARD => self.params.external_reward = value,
            _ => return Err(FmuError::new(format!("Boolean {vr} cannot be set"))),
        }
        Ok(())
    }

    /// Observations outside their range are the input policy's to judge (`warn`: a warning).
    fn warns_out_of_range(&self, vr: u32) -> bool {
        vr < Layout::new(self.observation.len(), self.out.action.len()).reward()
            && self.params.input_policy() == limbic::agent::InputPolicy::Warn
    }

    fn do_step(&mut self, _time: f64, step: f64, log: &Logger) -> Result<(), FmuError> {
        let tick = self.clock.check(step, "this controller")?;
        if tick.starts_period {
            self.step(log)?;
        }
        self.clock.commit(tick);
        Ok(())
    }

    fn reset(&mut self) -> Result<(), FmuError> {
        let initial = self.initial_state.take();
        let fresh = ControllerFmu {
            initial_state: None,
            weights: self.weights.take(),
            ..ControllerFmu::new(self.task.clone(), "")
        };
        let guid = std::mem::take(&mut self.guid);
        *self = ControllerFmu { guid, ..fresh };
        if let Some(bytes) = initial {
            self.apply(state::decode(self, &bytes)?);
            self.initial_state = Some(bytes);
        }
        Ok(())
    }

    fn save_state(&self) -> Vec<u8> {
        state::encode(self)
    }

    fn check_state(&self, bytes: &[u8]) -> Result<(), FmuError> {
        state::decode(self, bytes).map(|_| ())
    }

    fn restore_state(&mut self, bytes: &[u8], _log: &Logger) -> Result<(), FmuError> {
        let decoded = state::decode(self, bytes)?;
        self.apply(decoded);
        Ok(())
    }
}
