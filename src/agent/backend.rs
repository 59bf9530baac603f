//! Who does the learning arithmetic at an episode's end: the native networks, or a second
//! backend (limbic-torch's libtorch trainer) that trains copies and hands the parameters and
//! optimiser state back, so that deciding — and the FMU — stays native.

use crate::actor_critic::{ActorCritic, TrainStats};
use crate::dynamics::{Ensemble, ReplayBuffer, TrainingSummary};
use crate::error::DataError;
use crate::nn::Precision;
use crate::rng::Rng;

pub trait TrainingBackend {
    /// Train the ensemble on `data` (eq 1), as [`Ensemble::train`] does.
    fn train_ensemble(
        &mut self,
        ensemble: &mut Ensemble,
        data: &ReplayBuffer,
        rng: &mut Rng,
    ) -> Result<TrainingSummary, DataError>;

    /// Train critic and actor on `data` (eqs 9–10), as [`ActorCritic::train`] does.
    fn train_actor_critic(
        &mut self,
        actor_critic: &mut ActorCritic,
        data: &ReplayBuffer,
        rng: &mut Rng,
    ) -> TrainStats;

    /// The precision of the native networks when this backend is them (so that their training
    /// can move to a worker thread, `controller.learning = "background"`); `None` for a second
    /// backend, whose training stays in the calling thread.
    fn native_precision(&self) -> Option<Precision> {
        None
    }
}

/// The native networks themselves, in `precision`.
#[derive(Debug, Clone, Copy, Default)]
pub struct NativeTraining {
    pub precision: Precision,
}

impl TrainingBackend for NativeTraining {
    fn train_ensemble(
        &mut self,
        ensemble: &mut Ensemble,
        data: &ReplayBuffer,
        rng: &mut Rng,
    ) -> Result<TrainingSummary, DataError> {
        ensemble.train_in(self.precision, data, rng, &mut |_| {})
    }

    fn train_actor_critic(
        &mut self,
        actor_critic: &mut ActorCritic,
        data: &ReplayBuffer,
        rng: &mut Rng,
    ) -> TrainStats {
        actor_critic.train_in(self.precision, data, rng)
    }

    fn native_precision(&self) -> Option<Precision> {
        Some(self.precision)
    }
}
