//! Typed errors of the controller core, one enum per concern.

use thiserror::Error;

pub use limbic_conventions::ConfigError;

/// Data that must not be learned from or that does not fit the model.
#[derive(Debug, Error, PartialEq)]
pub enum DataError {
    #[error("{what}: non-finite value {value} at index {index}")]
    NonFinite {
        what: &'static str,
        index: usize,
        value: f64,
    },
    #[error("{what}: expected length {expected}, got {got}")]
    Dimension {
        what: &'static str,
        expected: usize,
        got: usize,
    },
    #[error("{what}: value {value} at index {index} is outside its range [{min}, {max}]")]
    OutOfRange {
        what: &'static str,
        index: usize,
        value: f64,
        min: f64,
        max: f64,
    },
    #[error("{0}")]
    Insufficient(String),
    /// A background learning could not run (no thread, or its training panicked): nothing it
    /// would have learned is installed.
    #[error("background learning: {0}")]
    Background(String),
}

/// Saved bytes (checkpoints, replay buffers) that cannot be restored.
#[derive(Debug, Error)]
pub enum PersistError {
    #[error("I/O error on {path}: {source}")]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },
    #[error("not a limbic {expected} file (bad magic)")]
    BadMagic { expected: &'static str },
    #[error("unsupported format version {found} (this build reads {supported})")]
    Version { found: u32, supported: u32 },
    #[error("truncated data")]
    Truncated,
    #[error("checksum mismatch: the data is corrupted")]
    Checksum,
    #[error("inconsistent data: {0}")]
    Corrupt(String),
}

/// Reject NaN and ±Inf with the position of the first offender.
pub fn check_finite(what: &'static str, values: &[f64]) -> Result<(), DataError> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(index) => Err(DataError::NonFinite {
            what,
            index,
            value: values[index],
        }),
    }
}

/// Reject a value outside its declared range [min_i, max_i] (NaN included).
pub fn check_range(
    what: &'static str,
    values: &[f64],
    (min, max): (&[f64], &[f64]),
) -> Result<(), DataError> {
    let outside = |i: usize| !(values[i] >= min[i] && values[i] <= max[i]);
    match (0..values.len()).find(|&i| outside(i)) {
        None => Ok(()),
        Some(index) => Err(DataError::OutOfRange {
            what,
            index,
            value: values[index],
            min: min[index],
            max: max[index],
        }),
    }
}

/// Reject a slice of the wrong length.
pub fn check_len(what: &'static str, values: &[f64], expected: usize) -> Result<(), DataError> {
    if values.len() == expected {
        Ok(())
    } else {
        Err(DataError::Dimension {
            what,
            expected,
            got: values.len(),
        })
    }
}
