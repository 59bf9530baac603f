//! Guide actor-critic: the KL- and entropy-constrained guide policy around the actor
//! (eqs 14–16, 37, 48–61) and the terminal value it gives the planner (eqs 17–19).

pub mod guide;
pub mod terminal;

pub use guide::{guide_entropy, make_negative_definite, GacConfig, Guide, GuideProblem};
pub use terminal::{CriticTerminal, GuideWorkspace};
