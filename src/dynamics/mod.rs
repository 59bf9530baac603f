//! The probabilistic ensemble dynamics model (paper §III-A): eq (1) training, eq (2)
//! moment-matched propagation, and the replay buffer the model learns from.

mod config;
mod ensemble;
pub mod moment_matching;
mod normalizer;
pub mod planning;
mod replay;
mod rollout;
mod training;
mod weights;

pub use config::{EnsembleConfig, Sampling, TrainingConfig};
pub use ensemble::Ensemble;
pub use normalizer::Normalizer;
pub use planning::PlanningEnsemble;
pub use replay::{ReplayBuffer, Transition};
pub use training::{EpochStats, TrainingSummary};
