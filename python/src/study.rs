//! `quadlab.study`: a study file run as `quadlab study` runs it.

use std::path::PathBuf;

use pyo3::prelude::*;
use quadlab::sim::StopToken;

use crate::value_error;

/// Runs the study at `path` (resuming: finished cases are kept), `jobs` at a time (default:
/// the cores), into `out` (default: the study's own); returns the output folder and the
/// counts ran / skipped / stale / other_build / interrupted / gathered as JSON. Ctrl-C
/// stops the running cases (they write no record, so a rerun resumes them) and raises
/// `KeyboardInterrupt`.
#[pyfunction]
#[pyo3(signature = (path, jobs=None, out=None))]
pub fn study(
    py: Python<'_>,
    path: PathBuf,
    jobs: Option<usize>,
    out: Option<PathBuf>,
) -> PyResult<String> {
    let mut study = quadlab::study::Study::load(&path).map_err(value_error)?;
    if let Some(out) = out {
        study.out = out;
    }
    let jobs = jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if !(1..=1024).contains(&jobs) {
        return Err(value_error(format!("jobs must be in 1..=1024, got {jobs}")));
    }
    let stop = StopToken::new();
    let report = crate::interrupt::interruptible(py, &stop, || {
        quadlab::study::run(&study, jobs, None, &stop, &|_| {}).map_err(value_error)
    })?;
    let json = serde_json::json!({
        "name": study.name,
        "out": study.out,
        "cases": study.cases().len(),
        "ran": report.ran,
        "skipped": report.skipped,
        "stale": report.stale,
        "other_build": report.other_build,
        "interrupted": report.interrupted,
        "gathered": report.gathered,
    });
    Ok(json.to_string())
}
