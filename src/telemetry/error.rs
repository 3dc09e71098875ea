//! Telemetry errors: every sink reports with this type, whatever it writes to.

use std::path::PathBuf;

use thiserror::Error;

/// Telemetry errors.
#[derive(Debug, Error)]
pub enum TelemetryError {
    /// An output file cannot be written.
    #[error("cannot write {path}: {message}")]
    Write {
        /// The file.
        path: PathBuf,
        /// The reason.
        message: String,
    },
    /// A recording cannot be written.
    #[error("cannot write recording {path}: {message}")]
    Recording {
        /// The file.
        path: PathBuf,
        /// The reason.
        message: String,
    },
    /// A viewer connection or the recording library refused data.
    #[error("recording stream: {0}")]
    Stream(String),
    /// A recording cannot be read back.
    #[error("cannot read recording {path}: {message}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The reason.
        message: String,
    },
}
