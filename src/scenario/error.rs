//! Scenario errors.

use std::path::PathBuf;

use thiserror::Error;

/// Scenario errors.
#[derive(Debug, Error)]
pub enum ScenarioError {
    /// The file cannot be read.
    #[error("cannot read scenario {path}: {message}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The OS's message.
        message: String,
    },
    /// TOML syntax, an unknown key or a wrong type.
    #[error("scenario {path}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// The parser's message, with line and key.
        message: String,
    },
    /// A `--set` override is malformed.
    #[error("override `{text}`: {message}")]
    Override {
        /// The override as given.
        text: String,
        /// What is wrong.
        message: String,
    },
    /// A section is invalid as a whole.
    #[error("scenario {path}: `{field}`: {message}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// Dotted field name.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// A value is out of range.
    #[error("scenario {path}: {error}")]
    Range {
        /// The file.
        path: PathBuf,
        /// The field, its allowed range and the value.
        error: crate::range::RangeError,
    },
}
