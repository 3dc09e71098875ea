//! Studies: a grid of scenario overrides (× seeds) over a base scenario, run in parallel,
//! resumable and shardable, with the results gathered into tables.
//!
//! ```toml
//! name = "horizon"
//! base = "../scenarios/trot.toml"      # relative to the study file
//! seeds = [0]
//! [grid]                               # any scenario keys; cases in sorted key order
//! "controller.kind" = ["mpc", "rql"]
//! "controller.horizon" = [2, 3, 4, 5]
//! ```
//!
//! Case `k` of the expansion runs into `OUT/cases/<id>/summary.json`; a case whose summary
//! exists is skipped, so an interrupted study resumes where it stopped, and `--shard i/n`
//! runs the cases with `k mod n = i − 1`. `results.csv` and `results.json` gather every
//! finished case (of all shards) in case order.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use serde::Deserialize;
use thiserror::Error;

pub mod plot;

use crate::scenario::{Scenario, ScenarioError};
use crate::sim::parallel::map_parallel;
use crate::sim::runner::{self, RunError};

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
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StudyFile {
    name: Option<String>,
    base: PathBuf,
    #[serde(default)]
    seeds: Vec<u64>,
    grid: toml::Table,
    out: Option<PathBuf>,
    #[serde(default)]
    plot: PlotSpec,
}

/// `[plot]` of a study: one PNG per metric in `y`, against the grid key `x`, one line per
/// combination of the other keys (seeds averaged).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlotSpec {
    /// The grid key on the x axis (default: the first key with several numeric values).
    pub x: Option<String>,
    /// Summary metrics to plot.
    pub y: Vec<String>,
}

impl Default for PlotSpec {
    fn default() -> Self {
        Self {
            x: None,
            y: vec!["accumulated_running_cost".into()],
        }
    }
}

/// A loaded study.
#[derive(Clone, Debug)]
pub struct Study {
    /// Name (defaults to the file stem).
    pub name: String,
    /// The base scenario file.
    pub base: PathBuf,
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
    /// `(key, value)` of every axis, then `("seed", s)`.
    pub values: Vec<(String, String)>,
}

impl Case {
    /// The `--set` overrides of this case.
    pub fn overrides(&self) -> Vec<String> {
        self.values
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect()
    }
}

impl Study {
    /// Reads `path`.
    pub fn load(path: &Path) -> Result<Self, StudyError> {
        let err = |message: String| StudyError::File {
            path: path.to_path_buf(),
            message,
        };
        let text = std::fs::read_to_string(path).map_err(|e| err(e.to_string()))?;
        let file: StudyFile =
            toml::from_str(&text).map_err(|e| err(e.to_string().replace('\n', " ")))?;
        let dir = path.parent().unwrap_or(Path::new("."));
        let name = file.name.unwrap_or_else(|| {
            path.file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default()
        });
        let mut axes = Vec::new();
        for (key, values) in file.grid {
            let toml::Value::Array(values) = values else {
                return Err(err(format!("grid key `{key}` must be an array of values")));
            };
            if values.is_empty() {
                return Err(err(format!("grid key `{key}` has no values")));
            }
            if key == "seed" {
                return Err(err("use `seeds = [...]` for seeds, not a grid key".into()));
            }
            axes.push((key, values.iter().map(toml_literal).collect()));
        }
        Ok(Self {
            out: file
                .out
                .unwrap_or_else(|| PathBuf::from("runs/studies").join(&name)),
            name,
            base: dir.join(file.base),
            axes,
            seeds: if file.seeds.is_empty() {
                vec![0]
            } else {
                file.seeds
            },
            plot: file.plot,
        })
    }

    /// The cases: the Cartesian product of the axes (first axis outermost), seeds innermost.
    pub fn cases(&self) -> Vec<Case> {
        let mut combos: Vec<Vec<(String, String)>> = vec![Vec::new()];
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
                cases.push(Case {
                    index: cases.len(),
                    id,
                    values,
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

/// Parses `i/n`.
pub fn parse_shard(text: &str) -> Result<(usize, usize), StudyError> {
    let bad = || StudyError::Shard(text.to_string());
    let (i, n) = text.split_once('/').ok_or_else(bad)?;
    let (i, n): (usize, usize) = (
        i.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if i == 0 || n == 0 || i > n {
        return Err(bad());
    }
    Ok((i, n))
}

/// The cases of shard `i` of `n` (1-based): those with `index mod n = i − 1`.
pub fn shard(cases: &[Case], i: usize, n: usize) -> Vec<Case> {
    cases
        .iter()
        .filter(|c| c.index % n == i - 1)
        .cloned()
        .collect()
}

/// What a study run did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StudyReport {
    /// Cases run now.
    pub ran: usize,
    /// Cases skipped because their summary existed.
    pub skipped: usize,
    /// Finished cases gathered into the results (all shards).
    pub gathered: usize,
}

/// The metrics copied into `results.csv`, in column order.
const METRICS: [&str; 12] = [
    "status",
    "sim_time_s",
    "distance_m",
    "mean_forward_speed_mps",
    "rms_roll_deg",
    "rms_pitch_deg",
    "rms_height_error_m",
    "accumulated_running_cost",
    "mean_running_cost",
    "mpc_solve_ms_mean",
    "solver_fallbacks",
    "wall_time_s",
];

/// Runs the study's cases (of one shard, if given), `jobs` at a time, reporting each
/// finished case to `progress`, then writes `results.csv` and `results.json`.
pub fn run(
    study: &Study,
    jobs: usize,
    shard_of: Option<(usize, usize)>,
    progress: &(dyn Fn(&str) + Sync),
) -> Result<StudyReport, StudyError> {
    let all = study.cases();
    let todo = match shard_of {
        Some((i, n)) => shard(&all, i, n),
        None => all.clone(),
    };
    // Parse every case up front: a bad key fails before anything runs.
    let mut scenarios = Vec::new();
    for case in &todo {
        let s = Scenario::load(&study.base, &case.overrides()).map_err(|source| {
            StudyError::Scenario {
                case: case.id.clone(),
                source,
            }
        })?;
        scenarios.push(s);
    }
    let done = Mutex::new(0usize);
    let report = Mutex::new(StudyReport::default());
    let total = todo.len();
    let results = map_parallel(total, jobs, |i| {
        let case = &todo[i];
        let dir = study.out.join("cases").join(&case.id);
        let file = dir.join("summary.json");
        let line = if file.is_file() {
            report.lock().expect("report").skipped += 1;
            "skipped (done)".to_string()
        } else {
            let status = run_case(&scenarios[i], &dir, &file, case)?;
            report.lock().expect("report").ran += 1;
            status
        };
        let k = {
            let mut d = done.lock().expect("done");
            *d += 1;
            *d
        };
        let filled = k * 20 / total.max(1);
        let bar = format!("{}{}", "#".repeat(filled), "-".repeat(20 - filled));
        progress(&format!("[{bar}] {k}/{total} {}: {line}", case.id));
        Ok(())
    });
    if let Some(e) = results.into_iter().find_map(|r| r.and_then(Result::err)) {
        return Err(e);
    }
    let mut report = report.into_inner().expect("report");
    report.gathered = gather(study, &all)?;
    Ok(report)
}

fn run_case(
    scenario: &Scenario,
    dir: &Path,
    file: &Path,
    case: &Case,
) -> Result<String, StudyError> {
    let write_err = |p: &Path, e: std::io::Error| StudyError::Write {
        path: p.to_path_buf(),
        message: e.to_string(),
    };
    std::fs::create_dir_all(dir).map_err(|e| write_err(dir, e))?;
    let summary = runner::run(scenario, None, &mut ()).map_err(|source| StudyError::Run {
        case: case.id.clone(),
        source,
    })?;
    let mut json = serde_json::to_value(&summary).expect("summaries serialise");
    json["case"] = serde_json::json!(case
        .values
        .iter()
        .map(|(k, v)| (k.clone(), v.clone()))
        .collect::<std::collections::BTreeMap<_, _>>());
    json["scenario"] = serde_json::to_value(scenario).expect("scenarios serialise");
    // Write to a temporary name first, so a killed run never leaves a half summary that
    // would be skipped on resume.
    let tmp = dir.join("summary.json.part");
    std::fs::write(
        &tmp,
        serde_json::to_string_pretty(&json).expect("json") + "\n",
    )
    .map_err(|e| write_err(&tmp, e))?;
    std::fs::rename(&tmp, file).map_err(|e| write_err(file, e))?;
    Ok(format!(
        "{:?}, accumulated cost {:.3}",
        summary.status, summary.accumulated_running_cost
    )
    .to_lowercase())
}

/// Writes `results.csv` and `results.json` from every finished case; returns how many.
fn gather(study: &Study, cases: &[Case]) -> Result<usize, StudyError> {
    let write_err = |p: &Path, e: std::io::Error| StudyError::Write {
        path: p.to_path_buf(),
        message: e.to_string(),
    };
    let mut rows = Vec::new();
    for case in cases {
        let file = study.out.join("cases").join(&case.id).join("summary.json");
        let Ok(text) = std::fs::read_to_string(&file) else {
            continue;
        };
        let summary: serde_json::Value =
            serde_json::from_str(&text).map_err(|e| StudyError::File {
                path: file.clone(),
                message: e.to_string(),
            })?;
        rows.push((case, summary));
    }
    std::fs::create_dir_all(&study.out).map_err(|e| write_err(&study.out, e))?;
    let mut csv = String::from("case");
    let keys: Vec<&String> = cases
        .first()
        .map(|c| c.values.iter().map(|(k, _)| k).collect())
        .unwrap_or_default();
    for k in &keys {
        csv += &format!(",{k}");
    }
    for m in METRICS {
        csv += &format!(",{m}");
    }
    csv += "\n";
    let mut json_rows = Vec::new();
    for (case, summary) in &rows {
        csv += &case.id;
        for (_, v) in &case.values {
            csv += &format!(",{}", v.trim_matches('"'));
        }
        for m in METRICS {
            let v = &summary[m];
            csv += &format!(
                ",{}",
                v.as_str()
                    .map(str::to_string)
                    .unwrap_or_else(|| v.to_string())
            );
        }
        csv += "\n";
        let mut row = serde_json::Map::new();
        row.insert("case".into(), case.id.clone().into());
        for (k, v) in &case.values {
            row.insert(
                k.clone(),
                toml::from_str::<toml::Table>(&format!("v = {v}"))
                    .ok()
                    .and_then(|mut t| t.remove("v"))
                    .map(|t| serde_json::to_value(t).unwrap_or_default())
                    .unwrap_or_default(),
            );
        }
        for m in METRICS {
            row.insert(m.into(), summary[m].clone());
        }
        json_rows.push(serde_json::Value::Object(row));
    }
    let csv_path = study.out.join("results.csv");
    std::fs::write(&csv_path, csv).map_err(|e| write_err(&csv_path, e))?;
    write_plots(study, &rows)?;
    let json_path = study.out.join("results.json");
    let json = serde_json::json!({ "study": study.name, "cases": json_rows });
    std::fs::write(
        &json_path,
        serde_json::to_string_pretty(&json).expect("json") + "\n",
    )
    .map_err(|e| write_err(&json_path, e))?;
    Ok(rows.len())
}

/// One PNG per plotted metric: `OUT/<metric>.png`.
fn write_plots(study: &Study, rows: &[(&Case, serde_json::Value)]) -> Result<(), StudyError> {
    let numeric = |v: &str| v.parse::<f64>().ok();
    let x_key = study.plot.x.clone().or_else(|| {
        study
            .axes
            .iter()
            .find(|(_, vals)| vals.len() > 1 && vals.iter().all(|v| numeric(v).is_some()))
            .map(|(k, _)| k.clone())
    });
    let Some(x_key) = x_key else { return Ok(()) };
    for metric in &study.plot.y {
        // series label -> x -> values over seeds
        let mut series: std::collections::BTreeMap<
            String,
            std::collections::BTreeMap<i64, (f64, Vec<f64>)>,
        > = std::collections::BTreeMap::new();
        for (case, summary) in rows {
            let Some(x) = case
                .values
                .iter()
                .find(|(k, _)| k == &x_key)
                .and_then(|(_, v)| numeric(v))
            else {
                continue;
            };
            let Some(y) = summary[metric.as_str()].as_f64() else {
                continue;
            };
            let label = case
                .values
                .iter()
                .filter(|(k, _)| k != &x_key && k != "seed")
                .map(|(_, v)| v.trim_matches('"').to_string())
                .collect::<Vec<_>>()
                .join(" ");
            let e = series
                .entry(label)
                .or_default()
                .entry((x * 1e6).round() as i64)
                .or_insert((x, Vec::new()));
            e.1.push(y);
        }
        let lines = series
            .into_iter()
            .map(|(label, pts)| plot::Line {
                label,
                points: pts
                    .into_values()
                    .map(|(x, ys)| (x, ys.iter().sum::<f64>() / ys.len() as f64))
                    .collect(),
            })
            .collect();
        let chart = plot::Chart {
            title: format!("{}: {metric}", study.name),
            x_label: x_key.clone(),
            y_label: metric.clone(),
            lines,
        };
        let path = study.out.join(format!("{metric}.png"));
        if let Err(message) = plot::write_png(&chart, &path) {
            if message != "nothing to plot" {
                return Err(StudyError::Write { path, message });
            }
        }
    }
    Ok(())
}
