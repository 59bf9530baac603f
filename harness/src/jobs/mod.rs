//! The harness's jobs, one module each; the command line only parses arguments and calls them.

pub mod controller;
pub mod experiment;
pub mod fit;
pub mod histogram;
pub mod launch;
pub mod package;
pub mod run;
pub mod soak;
/// Kept at its old path (it lives at the crate's top, where the FMI master can use it).
pub use crate::solved;

pub(crate) use crate::error::io_error;
pub use crate::error::JobError;
pub(crate) use crate::tasks::experiment_settings;
