//! The learning loop every front drives — the controller FMU and the in-process runner — so
//! that both make the same calls in the same order and a run gives the same bits either way.
//!
//! Per control instant: the observation completes the transition from the previous decision
//! (its reward the task's r(x, u) of eq (12) or one given by the master), learning runs if
//! `learn_every_steps` is due, then the controller decides — `act` while learning (exploring),
//! `decide` without, or with `action_delay = 1` (a Jacobi master: the plant applies the
//! previous output over the coming period) `act_after` for the state after the pending action,
//! and the transition is then recorded with the action really applied. At an episode's end the
//! last transition is completed, learning runs, and the next episode starts.
//!
//! Each observation is checked once (length, finiteness, declared range: `Agent::admit`), when
//! it completes the transition; the decision at that instant and the transition it starts use
//! that check.

use super::{Agent, AgentError, Decision, EpisodeLearning, TrainingBackend};
use thiserror::Error;

#[derive(Debug, Error)]
pub enum LoopError {
    #[error(transparent)]
    Agent(#[from] AgentError),
    /// Learning (at an episode's end or every `learn_every_steps`) failed.
    #[error("learning failed: {0}")]
    Learning(AgentError),
    /// `decide` with no observation: `complete` gives each instant's observation first.
    #[error("a decision needs this instant's observation: complete the transition first")]
    NoObservation,
}

/// How the controller decides at this instant.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DecisionMode {
    /// Store transitions, learn and explore.
    pub learning: bool,
    /// `action_delay = 1`: the plant applies the previous output over the coming period.
    pub delayed: bool,
}

/// A transition the loop completed.
#[derive(Debug, Clone, Default)]
pub struct Completed {
    pub reward: f64,
    /// The outlier gate kept it out of training.
    pub kept_out: bool,
    /// `learn_every_steps` learning that ran after it.
    pub learned: Option<EpisodeLearning>,
}

/// The transition waiting for its next observation, and scratch that keeps the loop free of
/// allocation per step.
#[derive(Debug, Clone, Default)]
pub struct ControlLoop {
    /// The last decision's observation and the action applied after it.
    pending: Option<(Vec<f64>, Vec<f64>)>,
    /// Whether the pending observation lay inside its ranges (None: restored, checked again).
    pending_inside: Option<bool>,
    /// This instant's observation, checked by `complete`, and whether it lies inside its
    /// ranges (None: no observation since the last decision).
    current: Vec<f64>,
    current_inside: Option<bool>,
    /// A completed transition's buffers, for the next pending one.
    spare: Option<(Vec<f64>, Vec<f64>)>,
    /// The action the plant applies over the coming period (a copy of the previous output).
    applied: Vec<f64>,
    /// The last decision (its action's allocation is reused).
    decision: Decision,
}

impl ControlLoop {
    pub fn new() -> Self {
        Self::default()
    }

    /// The transition waiting for its next observation (what an FMU state saves).
    pub fn pending(&self) -> Option<&(Vec<f64>, Vec<f64>)> {
        self.pending.as_ref()
    }

    /// Restore [`ControlLoop::pending`] (an FMU state), or forget it (a new agent).
    pub fn set_pending(&mut self, pending: Option<(Vec<f64>, Vec<f64>)>) {
        self.pending = pending;
        self.pending_inside = None;
        self.current_inside = None;
    }

    /// The action the plant applies over the coming period with `action_delay = 1` (the last
    /// [`ControlLoop::decide`]'s `last_output`).
    pub fn applied(&self) -> &[f64] {
        &self.applied
    }

    /// This instant's observation `next`: checked, kept for [`ControlLoop::decide`], and the
    /// completion of the pending transition (if any); its reward is `reward` if given (an
    /// FMU's reward input), else the task's r(x, u). With `learning` it is stored and
    /// `learn_every_steps` learning runs if due (through `trainer`); without, it only feeds the
    /// emotion's errors and the episode's return.
    pub fn complete(
        &mut self,
        agent: &mut Agent,
        next: &[f64],
        episode: u32,
        reward: Option<f64>,
        learning: bool,
        trainer: &mut dyn TrainingBackend,
    ) -> Result<Option<Completed>, LoopError> {
        self.current_inside = None;
        let next_inside = agent.admit(next).map_err(AgentError::from)?;
        self.current.clear();
        self.current.extend_from_slice(next);
        self.current_inside = Some(next_inside);
        let Some((x, u)) = self.pending.take() else {
            return Ok(None);
        };
        let x_inside = match self.pending_inside.take() {
            Some(inside) => inside,
            None => agent.admit(&x).map_err(AgentError::from)?,
        };
        let r = reward.unwrap_or_else(|| agent.task.reward.reward(&x, &u));
        let before = agent.gate.kept_out_total;
        let admitted = (x_inside, next_inside);
        let stored = agent.observe_with_admission(&x, &u, r, next, admitted, episode, learning);
        self.spare = Some((x, u));
        stored.map_err(AgentError::from)?;
        let learned = if learning {
            agent.learn_if_due(trainer).map_err(LoopError::Learning)?
        } else {
            None
        };
        Ok(Some(Completed {
            reward: r,
            kept_out: agent.gate.kept_out_total > before,
            learned,
        }))
    }

    /// Decide at the observation [`ControlLoop::complete`] was given at this instant;
    /// `last_output` is the action output at the previous instant (zeros at an episode's
    /// start), which a delayed plant applies next. The decision's observation and applied
    /// action become the pending transition.
    pub fn decide(
        &mut self,
        agent: &mut Agent,
        last_output: &[f64],
        mode: DecisionMode,
    ) -> Result<&Decision, LoopError> {
        let inside = self.current_inside.take().ok_or(LoopError::NoObservation)?;
        self.applied.clear();
        self.applied.extend_from_slice(last_output);
        let (obs, d) = (&self.current[..], &mut self.decision);
        if mode.delayed {
            agent.act_after_checked(obs, Some(inside), &self.applied, mode.learning, d)
        } else if mode.learning {
            agent.act_checked(obs, inside, true, d)
        } else {
            agent.decide_checked(obs, inside, d)
        }?;
        // The previous transition's buffers hold this one now: no allocation per step.
        let (mut x, mut u) = self.spare.take().unwrap_or_default();
        x.clear();
        x.extend_from_slice(obs);
        u.clear();
        u.extend_from_slice(if mode.delayed {
            &self.applied
        } else {
            &d.action
        });
        self.pending = Some((x, u));
        self.pending_inside = Some(inside);
        Ok(&self.decision)
    }

    /// End the episode (after [`ControlLoop::complete`] with its last observation): learn if
    /// `learning` (through `trainer`), then start the next episode.
    pub fn end_episode(
        &mut self,
        agent: &mut Agent,
        learning: bool,
        trainer: &mut dyn TrainingBackend,
    ) -> Result<Option<EpisodeLearning>, LoopError> {
        let learned = if learning {
            Some(
                agent
                    .end_episode_with(trainer)
                    .map_err(LoopError::Learning)?,
            )
        } else {
            None
        };
        agent.start_episode();
        self.pending = None;
        self.pending_inside = None;
        self.current_inside = None;
        Ok(learned)
    }
}
