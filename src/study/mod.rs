//! Studies: a grid of scenario overrides (× seeds) over a base scenario, run in parallel,
//! resumable and shardable, with the results gathered into tables.
//!
//! ```toml
//! name = "horizon"
//! base = "../scenarios/trot.toml"      # relative to the study file
//! seeds = [0]
//! [set]                                # overrides of every case (optional)
//! "randomize.command.vx" = 0.05
//! [[variants]]                         # named override sets, an outer axis (optional)
//! name = "fixed10"
//! set = { "controller.kind" = "rql", "controller.critic.learn" = false }
//! [grid]                               # any scenario keys; cases in sorted key order
//! "controller.kind" = ["mpc", "rql"]
//! "controller.horizon" = [2, 3, 4, 5]
//! ```
//!
//! Case `k` of the expansion runs into `OUT/cases/<id>/summary.json` (a
//! [`RunRecord`](crate::sim::record::RunRecord)); a case whose summary exists is skipped, so
//! an interrupted study resumes where it stopped, and `--shard i/n` runs the cases with
//! `k mod n = i − 1`. `results.csv` and `results.json` gather every finished case (of all
//! shards) in case order; `aggregate.csv` gives one row per grid cell with the mean, spread
//! and 95 % interval over seeds of every metric.

use std::path::{Path, PathBuf};

use serde::Deserialize;
use thiserror::Error;

mod execute;
mod gather;
pub mod metrics;
mod shard;
pub mod stats;

pub use execute::{run, StudyReport};
pub use gather::gather;
pub use shard::{from_env, parse_shard, shard, EnvShard};

use crate::scenario::ScenarioError;
use crate::sim::record::RecordError;
use crate::sim::RunError;

/// Study errors.
#[derive(Debug, Error)]
pub enum StudyError {
    /// The study file is unreadable or malformed.
    #[error("study {path}: {message}")]
    File {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// A case's scenario is invalid.
    #[error("study case `{case}`: {source}")]
    Scenario {
        /// The case id.
        case: String,
        /// The scenario error.
        source: ScenarioError,
    },
    /// A case failed to run.
    #[error("study case `{case}`: {source}")]
    Run {
        /// The case id.
        case: String,
        /// The run error.
        source: RunError,
    },
    /// Writing results failed.
    #[error("cannot write {path}: {message}")]
    Write {
        /// The file.
        path: PathBuf,
        /// The reason.
        message: String,
    },
    /// A bad `--shard`.
    #[error("--shard {0}: expected i/n with 1 <= i <= n")]
    Shard(String),
    /// A case's record cannot be written or read.
    #[error(transparent)]
    Record(#[from] RecordError),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StudyFile {
    name: Option<String>,
    base: PathBuf,
    #[serde(default)]
    seeds: Vec<u64>,
    #[serde(default)]
    grid: toml::Table,
    #[serde(default)]
    set: toml::Table,
    #[serde(default)]
    variants: Vec<VariantFile>,
    out: Option<PathBuf>,
    #[serde(default)]
    plot: PlotSpec,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct VariantFile {
    name: String,
    set: toml::Table,
}

/// A named set of overrides: one value of the study's `variant` axis.
#[derive(Clone, Debug, PartialEq)]
pub struct Variant {
    /// Name (the `variant` column of the tables).
    pub name: String,
    /// `key=value` overrides.
    pub set: Vec<String>,
}

/// `key=value` overrides from a TOML table of dotted keys.
fn overrides_of(table: &toml::Table) -> Vec<String> {
    table
        .iter()
        .map(|(k, v)| format!("{k}={}", toml_literal(v)))
        .collect()
}

/// `[plot]` of a study: one figure per metric in `y`, against the grid key `x`, one line per
/// combination of the other keys (seeds averaged). The study checks it; the figures are
/// drawn by `scripts/plot_study.py` (matplotlib) from `aggregate.csv`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlotSpec {
    /// The grid key on the x axis (default: the first key with several numeric values).
    pub x: Option<String>,
    /// Summary metrics to plot.
    pub y: Vec<String>,
    /// A grid key whose values get separate charts (`<metric>_<value>.png`).
    pub split: Option<String>,
    /// Only these variants are drawn (a study with many draws a readable slice).
    pub variants: Option<Vec<String>>,
}

impl Default for PlotSpec {
    fn default() -> Self {
        Self {
            x: None,
            y: vec!["accumulated_running_cost".into()],
            split: None,
            variants: None,
        }
    }
}

/// The most cases one study may expand to.
pub const MAX_CASES: usize = 100_000;

/// A loaded study.
#[derive(Clone, Debug)]
pub struct Study {
    /// Name (defaults to the file stem).
    pub name: String,
    /// The base scenario file.
    pub base: PathBuf,
    /// Overrides applied to every case (`[set]`).
    pub set: Vec<String>,
    /// Named override sets, the outermost axis (`[[variants]]`; empty: no variant axis).
    pub variants: Vec<Variant>,
    /// Grid axes: scenario key and its values (TOML literals), in sorted key order.
    pub axes: Vec<(String, Vec<String>)>,
    /// Seeds (innermost axis); `[0]` when none are given.
    pub seeds: Vec<u64>,
    /// Output folder (default `runs/studies/<name>`).
    pub out: PathBuf,
    /// Plots.
    pub plot: PlotSpec,
}

/// One case of a study.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// Position in the expansion.
    pub index: usize,
    /// Folder-safe id, unique in the study.
    pub id: String,
    /// `(key, value)` of every axis (the variant first, as `("variant", "\"name\"")`), then
    /// `("seed", s)`.
    pub values: Vec<(String, String)>,
    /// The `--set` overrides: the study's `[set]`, the variant's, the grid's, the seed.
    pub overrides: Vec<String>,
}

impl Case {
    /// The `--set` overrides of this case.
    pub fn overrides(&self) -> Vec<String> {
        self.overrides.clone()
    }
}

impl Study {
    /// Reads `path`.
    pub fn load(path: &Path) -> Result<Self, StudyError> {
        let text = std::fs::read_to_string(path).map_err(|e| StudyError::File {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        Self::parse(&text, path)
    }

    /// Parses study `text` read from `path` (its base scenario resolves against the file's
    /// folder; the base is read only when cases run).
    pub fn parse(text: &str, path: &Path) -> Result<Self, StudyError> {
        let err = |message: String| StudyError::File {
            path: path.to_path_buf(),
            message,
        };
        let file: StudyFile =
            toml::from_str(text).map_err(|e| err(e.to_string().replace('\n', " ")))?;
        let dir = path.parent().unwrap_or(Path::new("."));
        let name = file.name.unwrap_or_else(|| {
            path.file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default()
        });
        let axes = grid_axes(file.grid).map_err(err)?;
        let variants: Vec<Variant> = file
            .variants
            .iter()
            .map(|v| Variant {
                name: v.name.clone(),
                set: overrides_of(&v.set),
            })
            .collect();
        unique_names(&variants).map_err(err)?;
        if axes.is_empty() && variants.is_empty() {
            return Err(err("a study needs a [grid] or [[variants]]".into()));
        }
        let count = axes
            .iter()
            .map(|(_, v)| v.len())
            .chain([variants.len().max(1), file.seeds.len().max(1)])
            .try_fold(1usize, |n, k| n.checked_mul(k))
            .filter(|n| *n <= MAX_CASES);
        if count.is_none() {
            return Err(err(format!(
                "the grid expands to more than {MAX_CASES} cases; split the study"
            )));
        }
        check_plot(&file.plot, &variants, &axes).map_err(err)?;
        Ok(Self {
            out: file
                .out
                .unwrap_or_else(|| PathBuf::from("runs/studies").join(&name)),
            name,
            // A bare name that is no file next to the study names a shipped scenario.
            base: if file.base.components().count() == 1 && !dir.join(&file.base).is_file() {
                file.base
            } else {
                dir.join(file.base)
            },
            set: overrides_of(&file.set),
            variants,
            axes,
            seeds: if file.seeds.is_empty() {
                vec![0]
            } else {
                file.seeds
            },
            plot: file.plot,
        })
    }

    /// The cases: the variants (outermost), then the Cartesian product of the axes (first
    /// axis outer), seeds innermost.
    pub fn cases(&self) -> Vec<Case> {
        let mut combos: Vec<Vec<(String, String)>> = if self.variants.is_empty() {
            vec![Vec::new()]
        } else {
            self.variants
                .iter()
                .map(|v| vec![("variant".to_string(), format!("\"{}\"", v.name))])
                .collect()
        };
        for (key, values) in &self.axes {
            combos = combos
                .into_iter()
                .flat_map(|c| {
                    values.iter().map(move |v| {
                        let mut c = c.clone();
                        c.push((key.clone(), v.clone()));
                        c
                    })
                })
                .collect();
        }
        let mut cases = Vec::new();
        for combo in combos {
            for seed in &self.seeds {
                let mut values = combo.clone();
                values.push(("seed".into(), seed.to_string()));
                let id = format!(
                    "{:04}_{}",
                    cases.len(),
                    values
                        .iter()
                        .map(|(k, v)| format!(
                            "{}={}",
                            k.rsplit('.').next().unwrap_or(k),
                            v.trim_matches('"')
                        ))
                        .collect::<Vec<_>>()
                        .join("_")
                        .chars()
                        .map(|c| if c.is_ascii_alphanumeric() || "=._-".contains(c) {
                            c
                        } else {
                            '-'
                        })
                        .collect::<String>()
                );
                let mut overrides = self.set.clone();
                for (k, v) in &values {
                    if k == "variant" {
                        let name = v.trim_matches('"');
                        let variant = self.variants.iter().find(|w| w.name == name);
                        overrides.extend(variant.into_iter().flat_map(|w| w.set.clone()));
                    } else {
                        overrides.push(format!("{k}={v}"));
                    }
                }
                cases.push(Case {
                    index: cases.len(),
                    id,
                    values,
                    overrides,
                });
            }
        }
        cases
    }
}

/// A TOML value as the literal `--set` takes.
fn toml_literal(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => format!("\"{s}\""),
        other => other.to_string(),
    }
}

impl Case {
    /// The value of grid key `key` in this case, as written in the tables (a string without
    /// its quotes).
    pub fn value(&self, key: &str) -> Option<&str> {
        self.values
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.trim_matches('"'))
    }

    /// The grid cell: every value but the seed.
    pub fn cell(&self) -> Vec<(String, String)> {
        self.values
            .iter()
            .filter(|(k, _)| k != "seed")
            .cloned()
            .collect()
    }
}

/// The grid's axes: each key with its values as TOML literals (every key an array of at
/// least one value; seeds are not a grid key).
fn grid_axes(grid: toml::Table) -> Result<Vec<(String, Vec<String>)>, String> {
    let mut axes = Vec::new();
    for (key, values) in grid {
        let toml::Value::Array(values) = values else {
            return Err(format!("grid key `{key}` must be an array of values"));
        };
        if values.is_empty() {
            return Err(format!("grid key `{key}` has no values"));
        }
        if key == "seed" {
            return Err("use `seeds = [...]` for seeds, not a grid key".into());
        }
        axes.push((
            key,
            values.iter().map(toml_literal).collect::<Vec<String>>(),
        ));
    }
    Ok(axes)
}

/// Variant names are unique and non-empty.
fn unique_names(variants: &[Variant]) -> Result<(), String> {
    for (i, v) in variants.iter().enumerate() {
        if v.name.is_empty() || variants[..i].iter().any(|w| w.name == v.name) {
            return Err(format!(
                "variant names must be unique and non-empty (`{}`)",
                v.name
            ));
        }
    }
    Ok(())
}

/// The `[plot]` section names known metrics, variants and grid keys.
fn check_plot(
    plot: &PlotSpec,
    variants: &[Variant],
    axes: &[(String, Vec<String>)],
) -> Result<(), String> {
    for y in &plot.y {
        if metrics::by_name(y).is_none() {
            return Err(format!(
                "[plot] y: unknown metric `{y}` (known: {})",
                metrics::NAMES.join(", ")
            ));
        }
    }
    for v in plot.variants.iter().flatten() {
        if !variants.iter().any(|known| &known.name == v) {
            return Err(format!("[plot] variants: no variant `{v}`"));
        }
    }
    for (what, key) in [("x", &plot.x), ("split", &plot.split)] {
        if let Some(k) = key {
            let is_variant = k == "variant" && !variants.is_empty();
            if !is_variant && !axes.iter().any(|(a, _)| a == k) {
                return Err(format!("[plot] {what}: `{k}` is not a grid key"));
            }
        }
    }
    Ok(())
}
