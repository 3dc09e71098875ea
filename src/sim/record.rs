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
    /// Digest of quadlab's sources and robot files (`src/`, `mjcf/`, `Cargo.lock`) this
    /// build was made from; empty in records older than it.
    #[serde(default)]
    pub source: String,
}

impl Versions {
    /// The versions of this build.
    pub fn current() -> Self {
        Self {
            quadlab: env!("CARGO_PKG_VERSION").into(),
            mujoco: crate::plant::mujoco::mujoco_version(),
            rerun: crate::telemetry::rerun::RERUN_VERSION.into(),
            source: env!("QUADLAB_SOURCE_DIGEST").into(),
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
    /// Digests of the files the run read besides its scenario (the critic it loaded), by
    /// the key naming them: a resumed run whose file changed runs again.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub inputs: BTreeMap<String, String>,
}

/// How a stored record compares with a scenario about to run ([`RunRecord::freshness`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Freshness {
    /// The keys (and input files) that differ; empty when the record is current.
    pub changed: Vec<String>,
    /// Whether a build made from other sources wrote it.
    pub other_build: bool,
}

impl Freshness {
    /// A record that cannot be compared, for `reason`.
    fn stale(reason: String) -> Self {
        Self {
            changed: vec![reason],
            other_build: true,
        }
    }

    /// Whether the record was written for the same scenario and inputs.
    pub fn current(&self) -> bool {
        self.changed.is_empty()
    }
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
            inputs: input_digests(scenario),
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

    /// How the record at `path` compares with `scenario` about to run: `None` when there is
    /// no record. `changed` lists the dotted keys whose values differ between the scenario
    /// it stores (as written, not as this build would read it, so a setting added since
    /// counts as changed) and `scenario`, and the files it read whose contents changed
    /// since (the critic it loaded); it is empty when the record is current. The scenario's
    /// source path is not compared; an unreadable record is reported as such, so it is
    /// rerun rather than trusted. `other_build` says whether a build made from other
    /// sources wrote it ([`Versions::source`]; a record without the digest is older than
    /// it, so it counts).
    pub fn freshness(path: &Path, scenario: &Scenario) -> Option<Freshness> {
        let text = std::fs::read_to_string(path).ok()?;
        let mut record: serde_json::Value = match serde_json::from_str(&text) {
            Ok(v) => v,
            Err(e) => return Some(Freshness::stale(format!("(unreadable record: {e})"))),
        };
        let Some(mut stored) = record.get_mut("scenario").map(serde_json::Value::take) else {
            return Some(Freshness::stale("(no scenario in the record)".into()));
        };
        let mut current = serde_json::to_value(scenario).unwrap_or_default();
        for v in [&mut stored, &mut current] {
            if let Some(map) = v.as_object_mut() {
                map.remove("source");
            }
        }
        let mut changed = Vec::new();
        differing_keys("", &stored, &current, &mut changed);
        let stored_inputs = record
            .get_mut("inputs")
            .map(serde_json::Value::take)
            .unwrap_or_else(|| serde_json::json!({}));
        let current_inputs = serde_json::to_value(input_digests(scenario)).unwrap_or_default();
        let mut inputs = Vec::new();
        differing_keys("", &stored_inputs, &current_inputs, &mut inputs);
        changed.extend(
            inputs
                .into_iter()
                .map(|k| format!("{k} (the file's contents)")),
        );
        let source = record["versions"]["source"].as_str().unwrap_or_default();
        Some(Freshness {
            changed,
            other_build: source != env!("QUADLAB_SOURCE_DIGEST"),
        })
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

/// Appends to `keys` the dotted paths below `prefix` where `a` and `b` differ (a key that
/// one of them lacks counts; arrays and other values compare whole).
fn differing_keys(
    prefix: &str,
    a: &serde_json::Value,
    b: &serde_json::Value,
    keys: &mut Vec<String>,
) {
    match (a.as_object(), b.as_object()) {
        (Some(x), Some(y)) => {
            let names: std::collections::BTreeSet<&String> = x.keys().chain(y.keys()).collect();
            for name in names {
                let path = if prefix.is_empty() {
                    name.clone()
                } else {
                    format!("{prefix}.{name}")
                };
                match (x.get(name), y.get(name)) {
                    (Some(u), Some(v)) => differing_keys(&path, u, v, keys),
                    _ => keys.push(path),
                }
            }
        }
        _ if a != b => keys.push(if prefix.is_empty() {
            "(scenario)".into()
        } else {
            prefix.into()
        }),
        _ => {}
    }
}

/// `key → digest` of the files `scenario` makes a run read besides the scenario itself.
fn input_digests(scenario: &Scenario) -> BTreeMap<String, String> {
    let mut inputs = BTreeMap::new();
    if let Some(path) = &scenario.controller.critic.load {
        inputs.insert("controller.critic.load".to_string(), digest(path));
    }
    inputs
}

/// The digest of the file at `path` (see [`crate::fnv`]), or `unreadable` when it cannot
/// be read.
fn digest(path: &Path) -> String {
    match std::fs::read(path) {
        Ok(bytes) => crate::fnv::text(crate::fnv::extend(crate::fnv::START, &bytes)),
        Err(_) => "unreadable".into(),
    }
}
