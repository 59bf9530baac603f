//! The planner's f32 copies of the actor and critic (the issue of decision time: a 128-wide
//! f64 forward pass through the general product costs 4 µs at batch 1, the f32 kernel well
//! under one). Rebuilt lazily whenever the f64 networks changed (training, a restore, imported
//! weights); never saved, since they are a function of what is.

use crate::nn::{Mlp, Mlp32, Precision};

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

    /// The f32 copies when planning in f32, rebuilt first from `actor` and `critic` if they
    /// changed since (`version` counts their changes).
    pub(super) fn current(&mut self, version: u64, actor: &Mlp, critic: &Mlp) -> Option<&mut Self> {
        if self.precision != Precision::F32 {
            return None;
        }
        if self.built_from != Some(version) {
            self.actor.refresh(actor);
            self.critic.refresh(critic);
            self.built_from = Some(version);
        }
        Some(self)
    }
}
