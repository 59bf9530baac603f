//! [`TorchTraining`]: the controller's learning done by libtorch. At each episode's end the
//! ensemble members, the critic and the actor are copied into [`TorchMlp`]s (parameters and
//! Adam state) on the chosen device, trained there by the same loops and losses as the native
//! code (`Ensemble::train_on`, `ActorCritic::train_on`), and handed back — so deciding, saved
//! states and the FMU stay native.

use crate::TorchMlp;
use limbic::actor_critic::{ActorCritic, TrainStats};
use limbic::agent::TrainingBackend;
use limbic::dynamics::{Ensemble, ReplayBuffer, TrainingSummary};
use limbic::nn::{NativeNetwork, Network};
use limbic::{DataError, Rng};
use tch::Device;

pub struct TorchTraining {
    pub device: Device,
}

fn take_back(native: &mut NativeNetwork, trained: &TorchMlp) {
    native.set_parameters(trained.parameters());
    native.adam = trained.adam_state();
}

impl TrainingBackend for TorchTraining {
    fn train_ensemble(
        &mut self,
        ensemble: &mut Ensemble,
        data: &ReplayBuffer,
        rng: &mut Rng,
    ) -> Result<TrainingSummary, DataError> {
        let mut nets: Vec<TorchMlp> = (0..ensemble.n_members())
            .map(|n| TorchMlp::from_native(ensemble.member(n), self.device))
            .collect();
        let mut refs: Vec<&mut dyn Network> =
            nets.iter_mut().map(|n| n as &mut dyn Network).collect();
        let summary = ensemble.train_on(&mut refs, data, rng, &mut |_| {})?;
        for (n, trained) in nets.iter().enumerate() {
            take_back(ensemble.member_mut(n), trained);
        }
        Ok(summary)
    }

    fn train_actor_critic(
        &mut self,
        actor_critic: &mut ActorCritic,
        data: &ReplayBuffer,
        rng: &mut Rng,
    ) -> TrainStats {
        let (critic, actor) = actor_critic.networks_mut();
        let mut c = TorchMlp::from_native(critic, self.device);
        let mut a = TorchMlp::from_native(actor, self.device);
        let stats = actor_critic.train_on(&mut c, &mut a, data, rng);
        let (critic, actor) = actor_critic.networks_mut();
        take_back(critic, &c);
        take_back(actor, &a);
        stats
    }
}
