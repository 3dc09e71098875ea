//! Gathering a study's finished cases into tables: `results.csv` and `results.json` (one row
//! per case), `aggregate.csv` (one row per grid cell: `n`, `completed_fraction`, and the
//! mean, standard deviation and 95 % interval half-width over seeds of every metric), which
//! the report and plot scripts (`scripts/`) read.

use std::io::Write;
use std::path::Path;

use super::metrics::{self, Value};
use super::stats::spread;
use super::{Case, Study, StudyError};
use crate::scenario::parse_literal;
use crate::sim::metrics::Summary;
use crate::sim::record::RunRecord;

fn write_err(path: &Path, e: impl std::fmt::Display) -> StudyError {
    StudyError::Write {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

fn csv_writer(path: &Path) -> Result<csv::Writer<std::fs::File>, StudyError> {
    csv::Writer::from_path(path).map_err(|e| write_err(path, e))
}

/// Writes the tables from every finished case of `cases`; returns how many. Streams: one
/// case's summary is read, written to `results.csv` and `results.json` and added to its
/// grid cell, then dropped; a cell's aggregate row is written when the next cell begins
/// (cases are expanded with seeds innermost, so a cell's cases are consecutive). Memory
/// grows with the seeds of one cell, not with the number of cases.
pub fn gather(study: &Study, cases: &[Case]) -> Result<usize, StudyError> {
    std::fs::create_dir_all(&study.out).map_err(|e| write_err(&study.out, e))?;
    let keys: Vec<String> = cases
        .first()
        .map(|c| c.values.iter().map(|(k, _)| k.clone()).collect())
        .unwrap_or_default();
    let mut results = Results::create(study, &keys)?;
    let mut aggregate = Aggregate::create(study, &keys)?;
    let mut gathered = 0;
    for case in cases {
        let file = study.out.join("cases").join(&case.id).join("summary.json");
        if !file.is_file() {
            continue;
        }
        let summary = RunRecord::read(&file)?.summary;
        results.add(case, &summary)?;
        aggregate.add(case, &summary)?;
        gathered += 1;
    }
    results.finish()?;
    aggregate.finish()?;
    Ok(gathered)
}

/// `results.csv` and `results.json`, written a row at a time.
struct Results {
    csv: csv::Writer<std::fs::File>,
    csv_path: std::path::PathBuf,
    json: std::io::BufWriter<std::fs::File>,
    json_path: std::path::PathBuf,
    name: String,
    rows: usize,
}

impl Results {
    fn create(study: &Study, keys: &[String]) -> Result<Self, StudyError> {
        let csv_path = study.out.join("results.csv");
        let mut csv = csv_writer(&csv_path)?;
        let header = std::iter::once("case".to_string())
            .chain(keys.iter().cloned())
            .chain(metrics::NAMES.iter().map(|s| s.to_string()));
        csv.write_record(header)
            .map_err(|e| write_err(&csv_path, e))?;
        let json_path = study.out.join("results.json");
        let file = std::fs::File::create(&json_path).map_err(|e| write_err(&json_path, e))?;
        let mut json = std::io::BufWriter::new(file);
        // `{"cases": [...], "study": NAME}`, the keys in serde_json's (sorted) order.
        json.write_all(b"{\n  \"cases\": [")
            .map_err(|e| write_err(&json_path, e))?;
        Ok(Self {
            csv,
            csv_path,
            json,
            json_path,
            name: study.name.clone(),
            rows: 0,
        })
    }

    fn add(&mut self, case: &Case, summary: &Summary) -> Result<(), StudyError> {
        let values = metrics::all(summary);
        let record = std::iter::once(case.id.clone())
            .chain(
                case.values
                    .iter()
                    .map(|(_, v)| v.trim_matches('"').to_string()),
            )
            .chain(values.iter().map(|(_, v)| v.cell()));
        self.csv
            .write_record(record)
            .map_err(|e| write_err(&self.csv_path, e))?;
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
        // Pretty, indented as one element of `cases` two levels deep.
        let text = serde_json::to_string_pretty(&serde_json::Value::Object(row))
            .map_err(|e| write_err(&self.json_path, e))?;
        let sep = if self.rows == 0 { "" } else { "," };
        write!(self.json, "{sep}\n    {}", text.replace('\n', "\n    "))
            .map_err(|e| write_err(&self.json_path, e))?;
        self.rows += 1;
        Ok(())
    }

    fn finish(mut self) -> Result<(), StudyError> {
        self.csv.flush().map_err(|e| write_err(&self.csv_path, e))?;
        let name = serde_json::to_string(&self.name).map_err(|e| write_err(&self.json_path, e))?;
        let close = if self.rows == 0 { "]" } else { "\n  ]" };
        let end = format!("{close},\n  \"study\": {name}\n}}\n");
        self.json
            .write_all(end.as_bytes())
            .and_then(|_| self.json.flush())
            .map_err(|e| write_err(&self.json_path, e))
    }
}

/// A grid cell: `(key, value)` of every axis but the seed.
type Cell = Vec<(String, String)>;

/// `aggregate.csv`, a row per grid cell, written when the cell's cases are all read.
struct Aggregate {
    csv: csv::Writer<std::fs::File>,
    path: std::path::PathBuf,
    numeric: Vec<&'static str>,
    /// The cell being read: its key, completed count, and its cases' metric values.
    cell: Option<(Cell, usize, Vec<Vec<f64>>)>,
    /// Cells written (to check that a cell's cases were consecutive).
    done: std::collections::HashSet<Cell>,
}

impl Aggregate {
    fn create(study: &Study, keys: &[String]) -> Result<Self, StudyError> {
        let path = study.out.join("aggregate.csv");
        let mut csv = csv_writer(&path)?;
        let numeric: Vec<&'static str> = metrics::NAMES
            .iter()
            .copied()
            .filter(|n| *n != "status")
            .collect();
        let mut header: Vec<String> = keys
            .iter()
            .filter(|k| *k != "seed")
            .map(|k| k.to_string())
            .collect();
        header.extend(["n".to_string(), "completed_fraction".to_string()]);
        for m in &numeric {
            header.extend([format!("{m}_mean"), format!("{m}_std"), format!("{m}_ci95")]);
        }
        csv.write_record(&header).map_err(|e| write_err(&path, e))?;
        Ok(Self {
            csv,
            path,
            numeric,
            cell: None,
            done: Default::default(),
        })
    }

    fn add(&mut self, case: &Case, summary: &Summary) -> Result<(), StudyError> {
        let cell = case.cell();
        if self.cell.as_ref().is_some_and(|(c, _, _)| *c != cell) {
            self.write_cell()?;
        }
        if self.done.contains(&cell) {
            return Err(write_err(
                &self.path,
                format!("the cases of cell {cell:?} are not consecutive"),
            ));
        }
        let numeric = &self.numeric;
        let (_, completed, values) = self
            .cell
            .get_or_insert_with(|| (cell, 0, vec![Vec::new(); numeric.len()]));
        *completed += (summary.status == crate::sim::metrics::Status::Completed) as usize;
        for (k, m) in numeric.iter().enumerate() {
            let get = metrics::by_name(m).expect("metric names come from the table");
            values[k].push(get(summary).number());
        }
        Ok(())
    }

    fn write_cell(&mut self) -> Result<(), StudyError> {
        let Some((cell, completed, values)) = self.cell.take() else {
            return Ok(());
        };
        let n = values.first().map_or(0, Vec::len);
        let mut record: Vec<String> = cell
            .iter()
            .map(|(_, v)| v.trim_matches('"').to_string())
            .collect();
        record.push(n.to_string());
        record.push(Value::Real(completed as f64 / n.max(1) as f64).cell());
        for v in &values {
            let s = spread(v);
            for x in [s.mean, s.std, s.ci95] {
                record.push(if x.is_finite() {
                    Value::Real(x).cell()
                } else {
                    String::new()
                });
            }
        }
        self.csv
            .write_record(&record)
            .map_err(|e| write_err(&self.path, e))?;
        self.done.insert(cell);
        Ok(())
    }

    fn finish(mut self) -> Result<(), StudyError> {
        self.write_cell()?;
        self.csv.flush().map_err(|e| write_err(&self.path, e))
    }
}
