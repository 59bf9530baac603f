//! # limbic-conventions — what the controller and its plants agree on
//!
//! The controller core (`limbic`) and the plants (`limbic-plants`, and through them the plant
//! FMU) read the same task files and draw from the same generator. What they share lives here,
//! so that neither depends on the other: a plant's library carries no controller.
//!
//! * [`declarations`] — the observations and actions a task file declares, with their ranges.
//! * [`plant_task`] — a plant's reading of a task file.
//! * [`config`] — strict loading of JSON configuration, with the file and field path in every error.
//! * [`rng`] — the one seeded random generator.

pub mod config;
pub mod declarations;
mod error;
pub mod plant_task;
pub mod rng;

pub use error::ConfigError;
pub use plant_task::PlantTask;
pub use rng::Rng;
