//! The harness's jobs, one module each; the command line only parses arguments and calls them.

pub mod controller;
pub mod experiment;
pub mod fit;
pub mod histogram;
pub mod launch;
pub mod package;
pub mod run;
pub mod soak;
pub mod solved;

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
}

pub(crate) fn io_error(path: &std::path::Path) -> impl FnOnce(std::io::Error) -> JobError + '_ {
    move |source| JobError::Io {
        path: path.display().to_string(),
        source,
    }
}

/// The task file's `experiments.<name>` section, parsed strictly (errors name the file and the
/// field; a missing section reads as null).
pub(crate) fn experiment_settings<T: serde::de::DeserializeOwned>(
    task: &limbic::task::TaskConfig,
    name: &str,
) -> Result<T, limbic::ConfigError> {
    let value = task
        .experiments
        .get(name)
        .cloned()
        .unwrap_or(serde_json::Value::Null);
    limbic::config::parse_value(&value, &task.source, &format!("experiments.{name}"))
}
