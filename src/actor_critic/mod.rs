//! The model-free learner (paper §III-B, eqs 4–10): a critic Q_φ(x, u) trained on the squared
//! Bellman error against a Polyak-averaged target critic (eq 10), and a deterministic actor
//! μ_θ(x) trained by the deterministic policy gradient (eq 9).
//!
//! The guiding policy that eqs 14–16 and 51 need is πθ(u|x) = N(μθ(x), Σθ) with μθ the DPG
//! actor and Σθ = diag(σ²) a configured constant (READING-NOTES §4: "a deterministic mean
//! trained by eq 9 plus a scheduled diagonal Σθ"). σ must give πθ at least the entropy bound κ
//! (checked by the configuration), or no guide policy satisfies both GAC constraints.
//!
//! Both networks see inputs normalised with statistics of the replay buffer (refitted at each
//! `train` call); the actor's output is squashed into the action box, u = c + h ⊙ tanh(y).

pub(crate) mod config;
pub mod imitation;
mod inference;
mod networks;

pub use config::{guide_entropy, ActorCriticConfig, GacConfig};
pub use networks::{ActorCritic, TrainStats};
