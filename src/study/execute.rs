//! Running a study's cases: in parallel, resumable (a case whose record was written for the
//! same resolved scenario is skipped; one written for another — a default, a base file or
//! a variant changed since — is run again), one shard at a time if asked, and stoppable (an
//! interrupted case writes no record, so it runs again on resume).

use std::path::Path;
use std::sync::Mutex;

use super::{gather, shard, Case, Study, StudyError};
use crate::scenario::Scenario;
use crate::sim::metrics::Status;
use crate::sim::parallel::map_parallel;
use crate::sim::record::{Freshness, RunRecord};
use crate::sim::{SimOptions, StopToken};

/// What a study run did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StudyReport {
    /// Cases run now.
    pub ran: usize,
    /// Cases skipped because their record existed and was written for the same scenario.
    pub skipped: usize,
    /// Of the cases run now, those whose record was written for another scenario.
    pub stale: usize,
    /// Of the skipped cases, those an earlier build made from other sources ran: their
    /// results are kept, but a code change may have changed them.
    pub other_build: usize,
    /// Cases stopped (or never started) because a stop was requested; they have no record.
    pub interrupted: usize,
    /// Finished cases gathered into the results (all shards).
    pub gathered: usize,
}

/// Runs the study's cases (of one shard, if given), `jobs` at a time, reporting each
/// finished case to `progress`, then gathers the results (see [`gather`]).
pub fn run(
    study: &Study,
    jobs: usize,
    shard_of: Option<(usize, usize)>,
    stop: &StopToken,
    progress: &(dyn Fn(&str) + Sync),
) -> Result<StudyReport, StudyError> {
    let all = study.cases();
    let todo = match shard_of {
        Some((i, n)) => shard(&all, i, n),
        None => all.clone(),
    };
    // Parse every case up front: a bad key fails before anything runs.
    let scenarios = parse_cases(study, &todo)?;
    let done = Mutex::new(0usize);
    let report = Mutex::new(StudyReport::default());
    let total = todo.len();
    // Longest cases first, so no core idles at the end waiting for one long case.
    let mut order: Vec<usize> = (0..total).collect();
    order.sort_by(|&a, &b| work(&scenarios[b]).total_cmp(&work(&scenarios[a])));
    let results = map_parallel(total, jobs, |k| {
        let i = order[k];
        let case = &todo[i];
        let dir = study.out.join("cases").join(&case.id);
        let file = dir.join("summary.json");
        let fresh = RunRecord::freshness(&file, &scenarios[i]);
        let line = if let Some(f) = fresh.as_ref().filter(|f| f.current()) {
            let mut r = report.lock().expect("report");
            r.skipped += 1;
            r.other_build += usize::from(f.other_build);
            if f.other_build {
                "skipped (done, by a build from other sources)".to_string()
            } else {
                "skipped (done)".to_string()
            }
        } else if stop.requested() {
            report.lock().expect("report").interrupted += 1;
            return Ok(());
        } else {
            let ran = run_case(&scenarios[i], &dir, &file, case, stop)?;
            count_run(&mut report.lock().expect("report"), ran, fresh)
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

/// Each case's scenario: the study's base under the case's overrides.
fn parse_cases(study: &Study, cases: &[Case]) -> Result<Vec<Scenario>, StudyError> {
    cases
        .iter()
        .map(|case| {
            Scenario::locate(&study.base, &case.overrides()).map_err(|source| {
                StudyError::Scenario {
                    case: case.id.clone(),
                    source,
                }
            })
        })
        .collect()
}

/// Counts a case that was run (`ran`: its progress line, `None` if it was interrupted)
/// into `r`, with `fresh` the old record's freshness if there was one; the progress line.
fn count_run(r: &mut StudyReport, ran: Option<String>, fresh: Option<Freshness>) -> String {
    let Some(line) = ran else {
        r.interrupted += 1;
        return "interrupted (no record written)".to_string();
    };
    r.ran += 1;
    match fresh {
        Some(f) => {
            r.stale += 1;
            format!(
                "{line} (rerun: its old record differs in {})",
                list(&f.changed)
            )
        }
        None => line,
    }
}

/// The first few of `keys`, for a progress line.
fn list(keys: &[String]) -> String {
    const SHOWN: usize = 3;
    let head = keys[..keys.len().min(SHOWN)].join(", ");
    match keys.len() {
        n if n > SHOWN => format!("{head} and {} more", n - SHOWN),
        _ => head,
    }
}

/// A case's expected cost, for scheduling: simulated time × (horizon + 2), the rigid-body
/// plant at a third of MuJoCo's step cost.
fn work(s: &Scenario) -> f64 {
    let plant = match s.plant.kind {
        crate::scenario::PlantKind::Mujoco => 1.0,
        crate::scenario::PlantKind::RigidBody => 0.33,
    };
    s.duration * (s.controller.mpc.horizon as f64 + 2.0) * plant
}

/// Runs one case and writes its record; `None` when it was interrupted.
fn run_case(
    scenario: &Scenario,
    dir: &Path,
    file: &Path,
    case: &Case,
    stop: &StopToken,
) -> Result<Option<String>, StudyError> {
    std::fs::create_dir_all(dir).map_err(|e| StudyError::Write {
        path: dir.to_path_buf(),
        message: e.to_string(),
    })?;
    let options = SimOptions {
        stop: stop.clone(),
        ..SimOptions::default()
    };
    let summary =
        crate::sim::run(scenario, &options, &mut ()).map_err(|source| StudyError::Run {
            case: case.id.clone(),
            source,
        })?;
    if summary.status == Status::Interrupted {
        return Ok(None);
    }
    let line = format!(
        "{:?}, accumulated cost {:.3}",
        summary.status, summary.accumulated_running_cost
    )
    .to_lowercase();
    let mut record = RunRecord::new(summary, scenario);
    record.case = Some(case.values.iter().cloned().collect());
    record.write(file)?;
    Ok(Some(line))
}
