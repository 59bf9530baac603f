//! The error of a configuration file that cannot be used.

use thiserror::Error;

/// A configuration or model file that cannot be used. Every variant names the file and the
/// field (as a dotted path such as `dynamics.hidden[1]`) so that the user knows what to fix.
#[derive(Debug, Error)]
pub enum ConfigError {
    #[error("{file}: cannot read: {source}")]
    Io {
        file: String,
        #[source]
        source: std::io::Error,
    },
    #[error("{file}: field `{field}`: {message}")]
    Parse {
        file: String,
        field: String,
        message: String,
    },
    #[error("{file}: field `{field}`: {message}")]
    Invalid {
        file: String,
        field: String,
        message: String,
    },
}
