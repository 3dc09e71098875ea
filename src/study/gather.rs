//! Gathering a study's finished cases into tables: `results.csv` and `results.json` (one row
//! per case), `aggregate.csv` (one row per grid cell: `n`, `completed_fraction`, and the
//! mean, standard deviation and 95 % interval half-width over seeds of every metric), which
//! the report and plot scripts (`scripts/`) read.

use std::collections::BTreeMap;
use std::path::Path;

use super::metrics::{self, Value};
use super::stats::spread;
use super::{Case, Study, StudyError};
use crate::scenario::parse_literal;
use crate::sim::metrics::Summary;
use crate::sim::record::RunRecord;

/// A finished case and its summary.
pub(super) type Row<'a> = (&'a Case, Summary);

fn write_err(path: &Path, e: impl std::fmt::Display) -> StudyError {
    StudyError::Write {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

fn csv_writer(path: &Path) -> Result<csv::Writer<std::fs::File>, StudyError> {
    csv::Writer::from_path(path).map_err(|e| write_err(path, e))
}

/// Writes the tables from every finished case of `cases`; returns how many.
pub fn gather(study: &Study, cases: &[Case]) -> Result<usize, StudyError> {
    let mut rows: Vec<Row> = Vec::new();
    for case in cases {
        let file = study.out.join("cases").join(&case.id).join("summary.json");
        if file.is_file() {
            rows.push((case, RunRecord::read(&file)?.summary));
        }
    }
    std::fs::create_dir_all(&study.out).map_err(|e| write_err(&study.out, e))?;
    let keys: Vec<String> = cases
        .first()
        .map(|c| c.values.iter().map(|(k, _)| k.clone()).collect())
        .unwrap_or_default();
    write_results(study, &keys, &rows)?;
    write_aggregate(study, &keys, &rows)?;
    Ok(rows.len())
}

fn write_results(study: &Study, keys: &[String], rows: &[Row]) -> Result<(), StudyError> {
    let path = study.out.join("results.csv");
    let mut csv = csv_writer(&path)?;
    let header = std::iter::once("case".to_string())
        .chain(keys.iter().cloned())
        .chain(metrics::NAMES.iter().map(|s| s.to_string()));
    csv.write_record(header).map_err(|e| write_err(&path, e))?;
    let mut json_rows = Vec::new();
    for (case, summary) in rows {
        let values = metrics::all(summary);
        let record = std::iter::once(case.id.clone())
            .chain(
                case.values
                    .iter()
                    .map(|(_, v)| v.trim_matches('"').to_string()),
            )
            .chain(values.iter().map(|(_, v)| v.cell()));
        csv.write_record(record).map_err(|e| write_err(&path, e))?;
        let mut row = serde_json::Map::new();
        row.insert("case".into(), case.id.clone().into());
        for (k, v) in &case.values {
            row.insert(
                k.clone(),
                serde_json::to_value(parse_literal(v)).unwrap_or_default(),
            );
        }
        for (name, v) in values {
            row.insert(name.into(), v.json());
        }
        json_rows.push(serde_json::Value::Object(row));
    }
    csv.flush().map_err(|e| write_err(&path, e))?;
    let json_path = study.out.join("results.json");
    let json = serde_json::json!({ "study": study.name, "cases": json_rows });
    let text = serde_json::to_string_pretty(&json).map_err(|e| write_err(&json_path, e))?;
    std::fs::write(&json_path, text + "\n").map_err(|e| write_err(&json_path, e))
}

/// A grid cell: `(key, value)` of every axis but the seed.
type Cell = Vec<(String, String)>;

/// The finished rows grouped by grid cell, in case order.
pub(super) fn by_cell<'a>(rows: &'a [Row<'a>]) -> Vec<(Cell, Vec<&'a Row<'a>>)> {
    let mut order: Vec<Cell> = Vec::new();
    let mut groups: BTreeMap<Cell, Vec<&Row>> = BTreeMap::new();
    for row in rows {
        let cell = row.0.cell();
        if !groups.contains_key(&cell) {
            order.push(cell.clone());
        }
        groups.entry(cell).or_default().push(row);
    }
    order
        .into_iter()
        .map(|c| {
            let g = groups.remove(&c).unwrap_or_default();
            (c, g)
        })
        .collect()
}

fn write_aggregate(study: &Study, keys: &[String], rows: &[Row]) -> Result<(), StudyError> {
    let path = study.out.join("aggregate.csv");
    let mut csv = csv_writer(&path)?;
    let cell_keys: Vec<&String> = keys.iter().filter(|k| *k != "seed").collect();
    let numeric: Vec<&str> = metrics::NAMES
        .iter()
        .copied()
        .filter(|n| *n != "status")
        .collect();
    let mut header: Vec<String> = cell_keys.iter().map(|k| k.to_string()).collect();
    header.extend(["n".to_string(), "completed_fraction".to_string()]);
    for m in &numeric {
        header.extend([format!("{m}_mean"), format!("{m}_std"), format!("{m}_ci95")]);
    }
    csv.write_record(&header).map_err(|e| write_err(&path, e))?;
    for (cell, group) in by_cell(rows) {
        let mut record: Vec<String> = cell
            .iter()
            .map(|(_, v)| v.trim_matches('"').to_string())
            .collect();
        let completed = group
            .iter()
            .filter(|(_, s)| s.status == crate::sim::metrics::Status::Completed)
            .count();
        record.push(group.len().to_string());
        record.push(Value::Real(completed as f64 / group.len().max(1) as f64).cell());
        for m in &numeric {
            let get = metrics::by_name(m).expect("metric names come from the table");
            let values: Vec<f64> = group.iter().map(|(_, s)| get(s).number()).collect();
            let s = spread(&values);
            for v in [s.mean, s.std, s.ci95] {
                record.push(if v.is_finite() {
                    Value::Real(v).cell()
                } else {
                    String::new()
                });
            }
        }
        csv.write_record(&record).map_err(|e| write_err(&path, e))?;
    }
    csv.flush().map_err(|e| write_err(&path, e))
}
