//! The planner's f32 copies of the actor and critic (the issue of decision time: a 128-wide
//! f64 forward pass through the general product costs 4 µs at batch 1, the f32 kernel well
//! under one). Rebuilt lazily whenever the f64 networks changed (training, a restore, imported
//! weights); never saved, since they are a function of what is.

use super::ActorCritic;
use crate::nn::{Mlp32, Precision};

#[derive(Debug, Clone, Default)]
pub(super) struct Inference {
    pub(super) precision: Precision,
    built_from: Option<u64>,
    pub(super) actor: Mlp32,
    pub(super) critic: Mlp32,
}

impl Inference {
    /// Forget what the copies were built from (their buffers stay).
    pub(super) fn invalidate(&mut self) {
        self.built_from = None;
    }

    pub(super) fn with_precision(precision: Precision) -> Self {
        Inference {
            precision,
            ..Inference::default()
        }
    }
}

impl ActorCritic {
    /// The arithmetic of the planning evaluations: [`ActorCritic::policy`], `q_only`,
    /// `q_action_derivatives`, `q_derivatives`. Training is f64 either way. The default of a
    /// new `ActorCritic` is f64; the agent sets its controller's `planning_precision`.
    pub fn set_inference_precision(&mut self, precision: Precision) {
        self.inference.precision = precision;
    }

    pub fn inference_precision(&self) -> Precision {
        self.inference.precision
    }

    /// Mark the networks changed (their f32 copies are rebuilt before the next use).
    pub(crate) fn touch(&mut self) {
        self.version += 1;
    }

    /// The f32 copies when planning in f32, rebuilt first if stale.
    pub(super) fn fast(&mut self) -> Option<&mut Inference> {
        if self.inference.precision != Precision::F32 {
            return None;
        }
        if self.inference.built_from != Some(self.version) {
            self.inference.actor.refresh(&self.actor.mlp);
            self.inference.critic.refresh(&self.critic.mlp);
            self.inference.built_from = Some(self.version);
        }
        Some(&mut self.inference)
    }
}
