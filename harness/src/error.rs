//! The harness's error type: what a job, the FMI master or a plant can fail with, for the
//! command line to print. Its own module so that the jobs and the FMI master both use it
//! without either depending on the other.

use crate::plant::PlantError;
use thiserror::Error;

#[derive(Debug, Error)]
pub enum JobError {
    #[error(transparent)]
    Config(#[from] limbic::ConfigError),
    #[error(transparent)]
    Plant(#[from] PlantError),
    #[error(transparent)]
    Data(#[from] limbic::DataError),
    #[error(transparent)]
    Persist(#[from] limbic::PersistError),
    #[error(transparent)]
    Agent(limbic::agent::AgentError),
    #[error("{path}: {source}")]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },
    #[error("{0}")]
    Usage(String),
    #[error("FMU: {0}")]
    Fmu(String),
    /// A document's tables disagree with the data they were computed from.
    #[error("{0}")]
    Mismatch(String),
}

pub(crate) fn io_error(path: &std::path::Path) -> impl FnOnce(std::io::Error) -> JobError + '_ {
    move |source| JobError::Io {
        path: path.display().to_string(),
        source,
    }
}
