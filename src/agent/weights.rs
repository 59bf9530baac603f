//! The agent's learned functions in and out of the shared weight format
//! ([`crate::nn::interchange`]): actor, critic (the target critic starts equal to it), state
//! normaliser, and the ensemble. A network trained in PyTorch enters the controller here.

use super::Agent;
use crate::dynamics::Normalizer;
use crate::error::ConfigError;
use crate::nn::interchange::{NetworkWeights, NormalizerWeights, WeightFile};
use crate::nn::Network;

impl Agent {
    /// Take whatever `w` holds; everything is checked before anything changes, so a refused
    /// file leaves the agent as it was. Imported networks replace learned ones, the planner's
    /// warm start is dropped (it came from the old networks), and an agent given networks
    /// skips the random warm-up episodes (it is not starting from nothing).
    pub fn import_weights(&mut self, w: &WeightFile, file: &str) -> Result<(), ConfigError> {
        let ac = &self.actor_critic;
        let actor = match w.networks.get("actor") {
            Some(n) => Some(n.to_params(ac.actor.spec(), file, "actor")?),
            None => None,
        };
        let critic = match w.networks.get("critic") {
            Some(n) => Some(n.to_params(ac.critic.spec(), file, "critic")?),
            None => None,
        };
        let state = match w.normalizers.get("state") {
            Some(n) if n.mean.len() == ac.state_norm.dim() => Some(Normalizer {
                mean: n.mean.clone(),
                std: n.std.clone(),
            }),
            Some(n) => {
                return Err(ConfigError::Invalid {
                    file: file.into(),
                    field: "normalizers.state".into(),
                    message: format!(
                        "{} values, the state has {}",
                        n.mean.len(),
                        ac.state_norm.dim()
                    ),
                })
            }
            None => None,
        };
        // The ensemble checks its part completely before changing anything.
        self.ensemble.import_weights(w, file)?;
        let ac = &mut self.actor_critic;
        ac.touch();
        if let Some(p) = actor {
            ac.actor.set_parameters(&p);
        }
        if let Some(p) = critic {
            ac.critic.set_parameters(&p);
            ac.target.params_mut().copy_from_slice(&p);
        }
        if let Some(s) = state {
            ac.state_norm = s;
        }
        self.planner.forget_plan();
        if !w.networks.is_empty() {
            self.episodes_learned = self.episodes_learned.max(self.config.warmup_episodes);
        }
        Ok(())
    }

    /// Everything the agent has learned, in the shared format.
    pub fn export_weights(&self) -> WeightFile {
        let mut w = WeightFile::default();
        let ac = &self.actor_critic;
        w.networks.insert(
            "actor".into(),
            NetworkWeights::from_params(ac.actor.spec(), ac.actor.parameters()),
        );
        w.networks.insert(
            "critic".into(),
            NetworkWeights::from_params(ac.critic.spec(), ac.critic.parameters()),
        );
        w.normalizers.insert(
            "state".into(),
            NormalizerWeights {
                mean: ac.state_norm.mean.clone(),
                std: ac.state_norm.std.clone(),
            },
        );
        self.ensemble.export_weights(&mut w);
        w
    }
}
