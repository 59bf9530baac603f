//! Strict loading of JSON configuration and model files.
//!
//! Unknown fields are rejected (`#[serde(deny_unknown_fields)]` on every config struct),
//! missing fields are rejected, and after parsing each struct checks its ranges through a
//! [`Check`]er that knows the file name and the dotted path of the field being checked.

use crate::ConfigError;
use serde::de::DeserializeOwned;
use std::path::Path;

/// Parse `text` (the content of `file`) into `T`, reporting the failing field's path.
pub fn parse_json<T: DeserializeOwned>(text: &str, file: &str) -> Result<T, ConfigError> {
    let de = &mut serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let field = e.path().to_string();
        ConfigError::Parse {
            file: file.to_string(),
            field: if field == "." {
                "(top level)".to_string()
            } else {
                field
            },
            message: e.into_inner().to_string(),
        }
    })
}

/// Parse a JSON value that was kept opaque by an outer config (e.g. the `plant` section, which
/// the controller core does not interpret), with `prefix` prepended to field paths.
pub fn parse_value<T: DeserializeOwned>(
    value: &serde_json::Value,
    file: &str,
    prefix: &str,
) -> Result<T, ConfigError> {
    serde_path_to_error::deserialize(value).map_err(|e| {
        let inner = e.path().to_string();
        ConfigError::Parse {
            file: file.to_string(),
            field: if inner == "." {
                prefix.to_string()
            } else {
                format!("{prefix}.{inner}")
            },
            message: e.into_inner().to_string(),
        }
    })
}

/// Read and parse a file from disk.
pub fn load_json_file<T: DeserializeOwned>(path: &Path) -> Result<T, ConfigError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Io {
        file: file.clone(),
        source,
    })?;
    parse_json(&text, &file)
}

/// Range checks that produce errors naming the file and the field.
pub struct Check<'a> {
    file: &'a str,
    prefix: String,
}

impl<'a> Check<'a> {
    pub fn new(file: &'a str) -> Self {
        Check {
            file,
            prefix: String::new(),
        }
    }

    /// Checks for a nested section: field paths become `section.field`.
    pub fn section(&self, name: &str) -> Check<'a> {
        Check {
            file: self.file,
            prefix: self.path(name),
        }
    }

    pub fn file(&self) -> &str {
        self.file
    }

    pub fn path(&self, field: &str) -> String {
        if self.prefix.is_empty() {
            field.to_string()
        } else {
            format!("{}.{}", self.prefix, field)
        }
    }

    pub fn fail(&self, field: &str, message: impl Into<String>) -> ConfigError {
        ConfigError::Invalid {
            file: self.file.to_string(),
            field: self.path(field),
            message: message.into(),
        }
    }

    /// `lo <= value <= hi`, finite.
    pub fn in_range(&self, field: &str, value: f64, lo: f64, hi: f64) -> Result<(), ConfigError> {
        if value.is_finite() && value >= lo && value <= hi {
            Ok(())
        } else {
            Err(self.fail(field, format!("{value} is out of range [{lo}, {hi}]")))
        }
    }

    /// `value > 0`, finite.
    pub fn positive(&self, field: &str, value: f64) -> Result<(), ConfigError> {
        if value.is_finite() && value > 0.0 {
            Ok(())
        } else {
            Err(self.fail(field, format!("{value} must be positive and finite")))
        }
    }

    /// `value >= 0`, finite.
    pub fn non_negative(&self, field: &str, value: f64) -> Result<(), ConfigError> {
        if value.is_finite() && value >= 0.0 {
            Ok(())
        } else {
            Err(self.fail(field, format!("{value} must be non-negative and finite")))
        }
    }

    pub fn count(
        &self,
        field: &str,
        value: usize,
        lo: usize,
        hi: usize,
    ) -> Result<(), ConfigError> {
        if (lo..=hi).contains(&value) {
            Ok(())
        } else {
            Err(self.fail(field, format!("{value} is out of range [{lo}, {hi}]")))
        }
    }

    pub fn len(&self, field: &str, got: usize, expected: usize) -> Result<(), ConfigError> {
        if got == expected {
            Ok(())
        } else {
            Err(self.fail(field, format!("has {got} entries, expected {expected}")))
        }
    }

    /// Every entry finite.
    pub fn all_finite(&self, field: &str, values: &[f64]) -> Result<(), ConfigError> {
        match values.iter().position(|v| !v.is_finite()) {
            None => Ok(()),
            Some(i) => Err(self.fail(&format!("{field}[{i}]"), "must be finite")),
        }
    }
}
