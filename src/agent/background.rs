//! Learning off the caller's path (`controller.learning = "background"`).
//!
//! At an episode's end (or every `learn_every_steps` decisions) a worker thread trains copies
//! of the ensemble and the actor-critic on a snapshot of the replay buffer, with a generator
//! forked from the agent's, while the agent keeps deciding with the networks it has. The new
//! networks take over at a decision that depends only on the count of decisions — the
//! `takeover_steps`-th after the learning started, or the next learning's start if that comes
//! first — and the agent waits there only if the worker is not finished. Runs are therefore
//! reproducible on any machine at any speed; only the waiting is not.
//!
//! Saving the agent while the worker runs waits for its result and saves it with the count of
//! decisions left (a restored agent takes over at the same decision); dropping the agent waits
//! for the worker, so that no thread outlives the library that runs it.

use super::outcomes::EpisodeLearning;
use crate::actor_critic::ActorCritic;
use crate::dynamics::{Ensemble, ReplayBuffer};
use crate::error::{DataError, PersistError};
use crate::nn::Precision;
use crate::persist::{Reader, Snapshot, Writer};
use crate::rng::Rng;
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::Instant;

pub use crate::controller::LearningMode;

/// What one learning trains: copies of the networks and a snapshot of the data.
pub(super) struct Job {
    pub ensemble: Ensemble,
    pub actor_critic: ActorCritic,
    pub replay: ReplayBuffer,
    pub rng: Rng,
    pub epochs: usize,
    pub train_actor_critic: bool,
    pub precision: Precision,
    pub planning_copy: bool,
}

/// What a learning hands back.
#[derive(Debug, Clone)]
pub(super) struct Learned {
    pub ensemble: Ensemble,
    pub actor_critic: ActorCritic,
    pub stats: EpisodeLearning,
    /// The data snapshot, handed back so that the next learning can copy into it.
    pub replay: ReplayBuffer,
}

impl Job {
    /// The arithmetic of `Agent::end_episode`'s learning, on the copies.
    pub fn run(mut self) -> Result<Learned, DataError> {
        let t = Instant::now();
        let mut stats = EpisodeLearning::default();
        self.ensemble.set_epochs(self.epochs);
        let summary =
            self.ensemble
                .train_in(self.precision, &self.replay, &mut self.rng, &mut |_| {})?;
        stats.model_epochs = summary.epochs;
        if self.planning_copy {
            self.ensemble.planning_model();
        }
        if self.train_actor_critic {
            stats.actor_critic =
                self.actor_critic
                    .train_in(self.precision, &self.replay, &mut self.rng);
        }
        stats.seconds = t.elapsed().as_secs_f64();
        Ok(Learned {
            ensemble: self.ensemble,
            actor_critic: self.actor_critic,
            stats,
            replay: self.replay,
        })
    }
}

type Slot = (Mutex<Option<Result<Learned, DataError>>>, Condvar);

/// A learning under way or finished, and the decisions left before it takes over.
pub(super) struct Pending {
    slot: Arc<Slot>,
    worker: Option<JoinHandle<()>>,
    pub countdown: usize,
}

impl Pending {
    pub fn spawn(job: Job, countdown: usize) -> Result<Self, DataError> {
        let slot: Arc<Slot> = Arc::new((Mutex::new(None), Condvar::new()));
        let theirs = Arc::clone(&slot);
        let worker = std::thread::Builder::new()
            .name("limbic-learning".into())
            .spawn(move || {
                let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| job.run()))
                    .unwrap_or_else(|_| {
                        Err(DataError::Background("the learning thread panicked".into()))
                    });
                let (lock, ready) = &*theirs;
                *lock.lock().unwrap_or_else(|p| p.into_inner()) = Some(result);
                ready.notify_all();
            })
            .map_err(|e| DataError::Background(format!("cannot start a learning thread: {e}")))?;
        Ok(Pending {
            slot,
            worker: Some(worker),
            countdown,
        })
    }

    /// A finished learning (restored from a saved state).
    fn ready(learned: Learned, countdown: usize) -> Self {
        Pending {
            slot: Arc::new((Mutex::new(Some(Ok(learned))), Condvar::new())),
            worker: None,
            countdown,
        }
    }

    /// Block until the worker has put its result in the slot.
    fn wait(&self) -> MutexGuard<'_, Option<Result<Learned, DataError>>> {
        let (lock, ready) = &*self.slot;
        let mut guard = lock.lock().unwrap_or_else(|p| p.into_inner());
        while guard.is_none() {
            guard = ready.wait(guard).unwrap_or_else(|p| p.into_inner());
        }
        guard
    }

    /// Wait for the result and take it.
    pub fn finish(mut self) -> Result<Learned, DataError> {
        let result = self.wait().take().expect("wait returns a filled slot");
        if let Some(w) = self.worker.take() {
            let _ = w.join();
        }
        result
    }
}

impl Drop for Pending {
    fn drop(&mut self) {
        if let Some(w) = self.worker.take() {
            let _ = w.join();
        }
    }
}

/// A pending learning in a saved state: its result (waiting for it) and the decisions left.
pub(super) fn save(pending: &Option<Pending>, w: &mut Writer) {
    let Some(p) = pending else {
        w.bool(false);
        return;
    };
    let guard = p.wait();
    match guard.as_ref().expect("wait returns a filled slot") {
        Ok(learned) => {
            w.bool(true);
            w.u64(p.countdown as u64);
            learned.ensemble.save(w);
            learned.actor_critic.save(w);
            let s = &learned.stats;
            w.f64(s.actor_critic.critic_loss);
            w.f64(s.actor_critic.actor_q);
            w.u64(s.actor_critic.updates as u64);
            w.f64(s.seconds);
        }
        // A failed learning changes nothing: the state is the one without it.
        Err(_) => w.bool(false),
    }
}

/// The counterpart of [`save`]: `ensemble` and `actor_critic` give the shapes the saved
/// networks restore into.
pub(super) fn restore(
    r: &mut Reader<'_>,
    ensemble: &Ensemble,
    actor_critic: &ActorCritic,
) -> Result<Option<Pending>, PersistError> {
    if !r.bool()? {
        return Ok(None);
    }
    let countdown = r.usize()?;
    let mut learned = Learned {
        ensemble: ensemble.training_copy(),
        actor_critic: actor_critic.training_copy(),
        stats: EpisodeLearning::default(),
        replay: ReplayBuffer::new(1, 1, 1),
    };
    learned.ensemble.restore(r)?;
    learned.actor_critic.restore(r)?;
    learned.stats.actor_critic.critic_loss = r.f64()?;
    learned.stats.actor_critic.actor_q = r.f64()?;
    learned.stats.actor_critic.updates = r.usize()?;
    learned.stats.seconds = r.f64()?;
    Ok(Some(Pending::ready(learned, countdown)))
}
