//! What the learning loop drives: the agent in this process, or the same agent behind its FMU
//! ([`crate::master::cosim::FmuController`]). Both see the same calls in the same order, so a
//! run gives the same numbers either way.

use super::JobError;
pub use crate::loop_controller::{
    peak_resident_bytes, resident_bytes, EpisodeEnd, FmuSummary, LoopController, StepDecision,
};
use limbic::agent::{
    Agent, ControlLoop, DecisionMode, LoopError, Method, NativeTraining, TrainingBackend,
};
use limbic::task::TaskConfig;

/// The agent called directly (`limbic run --in-process`), its networks trained natively or
/// by a second backend (`--backend torch`).
pub struct InProcess {
    agent: Agent,
    control: ControlLoop,
    /// `controller.action_delay = 1`: the runner applies the previous output over each period
    /// (a Jacobi master), as the FMU front assumes.
    delayed: bool,
    /// The last action output (zeros at an episode's start).
    output: Vec<f64>,
    total: f64,
    trainer: Box<dyn TrainingBackend>,
    /// Write the learned networks to `weights.json` after the run.
    export_weights: bool,
    /// A continuing run: the agent's return and the gate's (kept out, out of range) counts
    /// when the window started (differences, as the FMU front takes them, so that both give the
    /// same bits), and the seconds `learn_every_steps` learning took in it.
    window_start: (f64, u64, u64),
    window_learning: f64,
}

impl InProcess {
    pub fn new(task: &TaskConfig, method: Method, seed: u64) -> Result<Self, JobError> {
        Self::with_trainer(
            task,
            method,
            seed,
            Box::new(NativeTraining {
                precision: task.controller.training_precision,
            }),
            false,
        )
    }

    pub fn with_trainer(
        task: &TaskConfig,
        method: Method,
        seed: u64,
        trainer: Box<dyn TrainingBackend>,
        export_weights: bool,
    ) -> Result<Self, JobError> {
        let mut agent = Agent::new(task, method, seed)?;
        agent.start_episode();
        Ok(InProcess {
            agent,
            control: ControlLoop::new(),
            delayed: task.controller.action_delay == 1,
            output: vec![0.0; task.action_dim()],
            total: 0.0,
            trainer,
            export_weights,
            window_start: (0.0, 0, 0),
            window_learning: 0.0,
        })
    }

    fn record(&mut self, obs: &[f64], episode: u32) -> Result<(), JobError> {
        let trainer = self.trainer.as_mut();
        if let Some(c) =
            self.control
                .complete(&mut self.agent, obs, episode, None, true, trainer)?
        {
            self.total += c.reward;
            // As the FMU does after each transition (`controller.learn_every_steps`).
            if let Some(l) = c.learned {
                self.window_learning += l.seconds;
            }
        }
        Ok(())
    }
}

impl From<LoopError> for JobError {
    fn from(e: LoopError) -> Self {
        match e {
            LoopError::Agent(e) | LoopError::Learning(e) => JobError::Agent(e),
            e @ LoopError::NoObservation => JobError::Usage(e.to_string()),
        }
    }
}

impl LoopController for InProcess {
    fn step(&mut self, obs: &[f64], episode: u32) -> Result<StepDecision, JobError> {
        self.record(obs, episode)?;
        let mode = DecisionMode {
            learning: true,
            delayed: self.delayed,
        };
        let d = self.control.decide(&mut self.agent, &self.output, mode)?;
        self.output.copy_from_slice(&d.action);
        Ok(StepDecision {
            seconds: d.seconds,
            horizon: d.horizon,
            iterations: d.iterations,
            emotion: d.emotion.as_ref().map(|e| (e.emotion, e.spe, e.rpe)),
            // What the plant applies over the coming period.
            action: if self.delayed {
                self.control.applied().to_vec()
            } else {
                d.action.clone()
            },
        })
    }

    fn end_episode(&mut self, obs: &[f64], episode: u32) -> Result<EpisodeEnd, JobError> {
        self.record(obs, episode)?;
        self.window_start = (0.0, 0, 0);
        self.window_learning = 0.0;
        let kept_out = self.agent.gate.kept_out_episode as usize;
        let out_of_range = self.agent.gate.out_of_range_episode as usize;
        let learning = self
            .control
            .end_episode(&mut self.agent, true, self.trainer.as_mut())?
            .unwrap_or_default();
        self.output.iter_mut().for_each(|u| *u = 0.0);
        Ok(EpisodeEnd {
            total_reward: std::mem::take(&mut self.total),
            learning_seconds: learning.seconds,
            // Background: of the last learning to have taken over.
            critic_loss: self
                .agent
                .last_learning()
                .map_or(0.0, |l| l.actor_critic.critic_loss),
            ers: learning.ers,
            kept_out,
            out_of_range,
        })
    }

    fn end_window(&mut self) -> Result<EpisodeEnd, JobError> {
        let gate = &self.agent.gate;
        let now = (
            self.agent.episode_return(),
            gate.kept_out_episode,
            gate.out_of_range_episode,
        );
        let (ret, kept, out) = std::mem::replace(&mut self.window_start, now);
        Ok(EpisodeEnd {
            total_reward: now.0 - ret,
            learning_seconds: std::mem::take(&mut self.window_learning),
            critic_loss: self
                .agent
                .last_learning()
                .map_or(0.0, |l| l.actor_critic.critic_loss),
            ers: None,
            kept_out: (now.1 - kept) as usize,
            out_of_range: (now.2 - out) as usize,
        })
    }

    fn finish(&mut self, out: &std::path::Path) -> Result<Option<FmuSummary>, JobError> {
        if self.export_weights {
            // The last episode's learning is part of what the run learned.
            self.agent.finish_learning()?;
            let path = out.join("weights.json");
            limbic::persist::write_atomic(&path, self.agent.export_weights().to_json().as_bytes())?;
        }
        Ok(None)
    }
}
