//! The run record: what `quadlab run --out` and every study case write as `summary.json`,
//! and what study gathering reads back — one serde type, so a renamed field is a compile
//! error, not a silently empty column.

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::metrics::Summary;
use crate::scenario::Scenario;

/// Versions of what produced a record.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Versions {
    /// quadlab.
    pub quadlab: String,
    /// MuJoCo.
    pub mujoco: String,
    /// The Rerun SDK recordings are written with.
    pub rerun: String,
}

impl Versions {
    /// The versions of this build.
    pub fn current() -> Self {
        Self {
            quadlab: env!("CARGO_PKG_VERSION").into(),
            mujoco: crate::plant::mujoco::mujoco_version(),
            rerun: crate::telemetry::rerun::RERUN_VERSION.into(),
        }
    }
}

/// One run: its summary (flattened to the top level), the resolved scenario, the versions
/// and, for a study case, the case's grid values (TOML literals by key).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// The run's numbers.
    #[serde(flatten)]
    pub summary: Summary,
    /// The scenario as run (defaults filled in, overrides applied).
    pub scenario: Scenario,
    /// Versions.
    pub versions: Versions,
    /// The study case's `key → value`, absent for a plain run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub case: Option<BTreeMap<String, String>>,
}

/// Errors reading or writing a record.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// The file cannot be written.
    #[error("cannot write {path}: {message}")]
    Write {
        /// The file.
        path: std::path::PathBuf,
        /// The reason.
        message: String,
    },
    /// The file cannot be read or is not a run record.
    #[error("cannot read run record {path}: {message}")]
    Read {
        /// The file.
        path: std::path::PathBuf,
        /// The reason.
        message: String,
    },
}

impl RunRecord {
    /// The record of `summary` for `scenario`, with this build's versions.
    pub fn new(summary: Summary, scenario: &Scenario) -> Self {
        Self {
            summary,
            scenario: scenario.clone(),
            versions: Versions::current(),
            case: None,
        }
    }

    /// Writes the record as pretty JSON, via a temporary file and a rename, so a killed
    /// process never leaves a half-written record behind.
    pub fn write(&self, path: &Path) -> Result<(), RecordError> {
        let err = |p: &Path, message: String| RecordError::Write {
            path: p.to_path_buf(),
            message,
        };
        let json = serde_json::to_string_pretty(self).map_err(|e| err(path, e.to_string()))?;
        let mut tmp = path.as_os_str().to_owned();
        tmp.push(".part");
        let tmp = std::path::PathBuf::from(tmp);
        std::fs::write(&tmp, json + "\n").map_err(|e| err(&tmp, e.to_string()))?;
        std::fs::rename(&tmp, path).map_err(|e| err(path, e.to_string()))
    }

    /// Reads a record written by [`RunRecord::write`].
    pub fn read(path: &Path) -> Result<Self, RecordError> {
        let err = |message: String| RecordError::Read {
            path: path.to_path_buf(),
            message,
        };
        let text = std::fs::read_to_string(path).map_err(|e| err(e.to_string()))?;
        serde_json::from_str(&text).map_err(|e| err(e.to_string()))
    }
}
