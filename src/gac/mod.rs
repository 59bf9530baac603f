//! Guide actor-critic: the KL- and entropy-constrained guide policy around the actor
//! (eqs 14–16, 37, 48–61) and the terminal value it gives the planner (eqs 17–19).

pub mod guide;
pub mod terminal;

pub use crate::actor_critic::{guide_entropy, GacConfig};
pub use guide::{make_negative_definite, Guide, GuideProblem};
pub use terminal::{CriticTerminal, GuideWorkspace};
