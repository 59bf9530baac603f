//! Learning: at an episode's end or every `learn_every_steps` transitions, in the calling
//! thread or in the background (`background`), and the takeover of a background learning's
//! networks at a decision fixed by counting.

use super::background::{Job, Pending};
use super::{
    Agent, AgentError, EpisodeLearning, LearningMode, Method, NativeTraining, Precision,
    TrainingBackend,
};
use std::time::Instant;

impl Agent {
    /// Epochs of the next fit: about `model_steps_per_episode` gradient steps on the buffer as
    /// it is, at most `model_max_epochs`.
    pub fn model_epochs(&self) -> usize {
        let cfg = &self.task.dynamics.training;
        let n_train = (self.replay.len() as f64 * (1.0 - cfg.holdout_fraction)).max(1.0);
        let batches_per_epoch = (n_train / cfg.batch_size as f64).ceil().max(1.0);
        ((self.config.model_steps_per_episode as f64 / batches_per_epoch).ceil() as usize)
            .clamp(1, self.config.model_max_epochs)
    }

    /// Learning at the end of an episode: the ensemble (about `model_steps_per_episode`
    /// gradient steps), then critic and actor (`actor_critic.updates_per_episode`).
    pub fn end_episode(&mut self) -> Result<EpisodeLearning, AgentError> {
        self.end_episode_with(&mut self.native_training())
    }

    /// [`Agent::end_episode`] with the networks trained by `backend`. In the background mode a
    /// native backend's training runs in a worker thread and this returns at once (a second
    /// backend, which may not leave this thread, always blocks).
    pub fn end_episode_with(
        &mut self,
        backend: &mut dyn TrainingBackend,
    ) -> Result<EpisodeLearning, AgentError> {
        let t = Instant::now();
        self.planner.forget_plan();
        let ers = match self.emotion.as_mut() {
            Some(em) => Some(em.end_episode(self.episode_return, self.task.control_dt)),
            None => None,
        };
        self.episode_return = 0.0;
        let mut out = if self.lead_learning {
            // Started `learning_lead_steps` before this end: it takes over now.
            self.take_over()?;
            self.episodes_learned += 1;
            EpisodeLearning {
                background: true,
                ..EpisodeLearning::default()
            }
        } else {
            self.learn_with(backend, self.config.takeover_steps)?
        };
        out.ers = ers;
        out.seconds = t.elapsed().as_secs_f64();
        Ok(out)
    }

    /// Learning without an episode's end (`learn_every_steps`): when that many transitions
    /// have been stored since the last learning started, learn as at an episode's end (the
    /// emotion's episodic signal excepted: it belongs to episodes). Returns whether it did.
    pub fn learn_if_due(
        &mut self,
        backend: &mut dyn TrainingBackend,
    ) -> Result<Option<EpisodeLearning>, AgentError> {
        if self.lead_is_due(backend) {
            // The episode-end learning, started early: the networks take over at the end.
            let learned = self.episodes_learned;
            let out = self.learn_with(backend, None)?;
            self.episodes_learned = learned;
            self.lead_learning = self.pending.is_some();
            return Ok(Some(out));
        }
        match self.config.learn_every_steps {
            Some(n) if self.steps_since_learning >= n => {
                self.planner.forget_plan();
                Ok(Some(self.learn_with(backend, self.config.takeover_steps)?))
            }
            _ => Ok(None),
        }
    }

    /// Whether this transition is `learning_lead_steps` before the episode's declared end
    /// and a background learning should start now.
    fn lead_is_due(&self, backend: &dyn TrainingBackend) -> bool {
        let Some(lead) = self.config.learning_lead_steps else {
            return false;
        };
        self.config.learning == LearningMode::Background
            && backend.native_precision().is_some()
            && !self.lead_learning
            && lead < self.task.episode_steps
            && self.episode_transitions == self.task.episode_steps - lead
    }

    /// The native training this agent's configuration asks for (its precision).
    pub fn native_training(&self) -> NativeTraining {
        NativeTraining {
            precision: self.config.training_precision,
        }
    }

    /// [`Agent::learn_if_due`] with the native networks.
    pub fn learn_if_due_natively(&mut self) -> Result<Option<EpisodeLearning>, AgentError> {
        self.learn_if_due(&mut self.native_training())
    }

    /// The ensemble's fit and the actor-critic's updates, here or in the background; a pending
    /// background learning takes over first, so every learning starts from the last one.
    /// A background learning's networks take over `takeover` decisions after it starts
    /// (`None`: at the next learning's start or an episode's end).
    fn learn_with(
        &mut self,
        backend: &mut dyn TrainingBackend,
        takeover: Option<usize>,
    ) -> Result<EpisodeLearning, AgentError> {
        self.take_over()?;
        self.episodes_learned += 1;
        self.steps_since_learning = 0;
        let mut out = EpisodeLearning::default();
        if self.replay.len() < 2 {
            return Ok(out);
        }
        let epochs = self.model_epochs();
        let train_actor_critic = !matches!(self.method, Method::Ilqr { .. });
        let planning_copy = self.config.planning_precision == Precision::F32;
        if let (LearningMode::Background, Some(precision)) =
            (self.config.learning, backend.native_precision())
        {
            let (ensemble, actor_critic, replay) = match self.spare.take() {
                Some(spare) => {
                    let (mut ens, mut ac, mut data) = *spare;
                    ens.copy_training_state_from(&self.ensemble);
                    ac.copy_training_state_from(&self.actor_critic);
                    data.copy_from(&self.replay);
                    (ens, ac, data)
                }
                None => (
                    self.ensemble.training_copy(),
                    self.actor_critic.training_copy(),
                    self.replay.clone(),
                ),
            };
            let job = Job {
                ensemble,
                actor_critic,
                replay,
                rng: self.rng.fork(),
                epochs,
                train_actor_critic,
                precision,
                planning_copy,
            };
            let countdown = takeover.unwrap_or(usize::MAX);
            self.pending = Some(Pending::spawn(job, countdown)?);
            out.background = true;
            return Ok(out);
        }
        let t = Instant::now();
        self.ensemble.set_epochs(epochs);
        let summary = backend.train_ensemble(&mut self.ensemble, &self.replay, &mut self.rng)?;
        out.model_epochs = summary.epochs;
        // Build the planner's copy now rather than in the next episode's first decision.
        if planning_copy {
            self.ensemble.planning_model();
        }
        if train_actor_critic {
            out.actor_critic =
                backend.train_actor_critic(&mut self.actor_critic, &self.replay, &mut self.rng);
        }
        out.seconds = t.elapsed().as_secs_f64();
        self.last_learning = Some(out.clone());
        Ok(out)
    }

    /// At every decision: a background learning whose count of decisions has run out takes
    /// over now (waiting for the worker if it is not finished).
    pub(super) fn tick_learning(&mut self) -> Result<(), AgentError> {
        match self.pending.as_mut() {
            Some(p) if p.countdown == 0 => self.take_over(),
            Some(p) => {
                p.countdown -= 1;
                Ok(())
            }
            None => Ok(()),
        }
    }

    /// Install a pending background learning's networks (waiting for it if need be).
    fn take_over(&mut self) -> Result<(), AgentError> {
        let Some(p) = self.pending.take() else {
            return Ok(());
        };
        self.lead_learning = false;
        let learned = p.finish()?;
        let old_ensemble = std::mem::replace(&mut self.ensemble, learned.ensemble);
        let old_actor_critic = std::mem::replace(&mut self.actor_critic, learned.actor_critic);
        self.spare = Some(Box::new((old_ensemble, old_actor_critic, learned.replay)));
        self.planner.forget_plan();
        self.last_learning = Some(learned.stats);
        Ok(())
    }

    /// Wait for a background learning and install it now, whatever its count of decisions
    /// (e.g. before evaluating what was learned).
    pub fn finish_learning(&mut self) -> Result<(), AgentError> {
        self.take_over()
    }

    /// Whether a background learning has started and not yet taken over.
    pub fn learning_pending(&self) -> bool {
        self.pending.is_some()
    }

    /// What the last learning that took over did (its statistics; `None` before the first).
    pub fn last_learning(&self) -> Option<&EpisodeLearning> {
        self.last_learning.as_ref()
    }
}
