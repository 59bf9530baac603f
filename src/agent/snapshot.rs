//! The agent's part of the FMU state and of checkpoints.

use super::Agent;
use crate::error::PersistError;
use crate::persist::{Reader, Snapshot, Writer};

/// Everything an agent has learned or will draw next — weights, optimiser moments, the replay
/// buffer, the generators, the emotion network, the warm starts and counters, and a background
/// learning not yet taken over (waited for) — so that a
/// restored agent continues bit for bit. It restores into an agent built from the same task
/// and method; a different method or size is refused.
impl Snapshot for Agent {
    fn save(&self, w: &mut Writer) {
        w.str(self.method.name());
        w.u64(self.task.state_dim() as u64);
        w.u64(self.task.action_dim() as u64);
        self.rng.save(w);
        self.ensemble.save(w);
        self.actor_critic.save(w);
        Snapshot::save(&self.replay, w);
        w.bool(self.emotion.is_some());
        if let Some(em) = &self.emotion {
            em.save(w);
        }
        self.planner.horizon_value.guide.save(w);
        self.planner.ilqr.save(w);
        w.f64(self.episode_return);
        w.f64s(&self.planner.plan);
        w.u64(self.planner.plan_len as u64);
        self.planner.held.save(w);
        w.u64(self.episodes_learned as u64);
        self.gate.save(w);
        w.u64(self.steps_since_learning as u64);
        w.u64(self.episode_transitions as u64);
        w.bool(self.lead_learning);
        super::background::save(&self.pending, w);
    }

    fn restore(&mut self, r: &mut Reader<'_>) -> Result<(), PersistError> {
        let method = r.str()?;
        if method != self.method.name() {
            return Err(PersistError::Corrupt(format!(
                "the state is of a {method:?} controller, this one is {:?}",
                self.method.name()
            )));
        }
        if (r.usize()?, r.usize()?) != (self.task.state_dim(), self.task.action_dim()) {
            return Err(PersistError::Corrupt("state or action dimension".into()));
        }
        self.rng.restore(r)?;
        self.ensemble.restore(r)?;
        self.actor_critic.restore(r)?;
        Snapshot::restore(&mut self.replay, r)?;
        match (r.bool()?, self.emotion.as_mut()) {
            (true, Some(em)) => em.restore(r)?,
            (false, None) => {}
            _ => return Err(PersistError::Corrupt("emotion network presence".into())),
        }
        self.planner.horizon_value.guide.restore(r)?;
        self.planner.ilqr.restore(r)?;
        self.episode_return = r.f64()?;
        r.f64s_into("plan", &mut self.planner.plan)?;
        self.planner.plan_len = r.usize()?;
        self.planner.held.restore(r)?;
        if self.planner.plan_len > self.config.max_horizon {
            return Err(PersistError::Corrupt("warm-start length".into()));
        }
        self.episodes_learned = r.usize()?;
        self.gate.restore(r)?;
        self.steps_since_learning = r.usize()?;
        self.episode_transitions = r.usize()?;
        self.lead_learning = r.bool()?;
        // A learning under way is waited for (dropped) before its successor is installed.
        self.pending = None;
        self.pending = super::background::restore(r, &self.ensemble, &self.actor_critic)?;
        // A lead learning that failed was saved as none: the episode's end learns anew.
        self.lead_learning &= self.pending.is_some();
        Ok(())
    }
}
