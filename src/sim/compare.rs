//! MPC vs RQL on one scenario across horizons: the paper's comparison, measured.

use super::metrics::Summary;
use super::parallel::map_parallel;
use super::runner::{self, RunError};
use crate::scenario::{ControllerKind, Scenario};

/// One row of the comparison.
#[derive(Clone, Debug)]
pub struct CompareRow {
    /// Horizon N.
    pub horizon: usize,
    /// The MPC run.
    pub mpc: Summary,
    /// The RQL run.
    pub rql: Summary,
}

/// Runs `base` with MPC and with RQL at every horizon, `jobs` runs at a time.
pub fn compare(
    base: &Scenario,
    horizons: &[usize],
    jobs: usize,
) -> Result<Vec<CompareRow>, RunError> {
    let cases: Vec<(usize, ControllerKind)> = horizons
        .iter()
        .flat_map(|&n| [(n, ControllerKind::Mpc), (n, ControllerKind::Rql)])
        .collect();
    let mut results = map_parallel(cases.len(), jobs, |i| {
        let (horizon, kind) = cases[i];
        let mut s = base.clone();
        s.controller.mpc.horizon = horizon;
        s.controller.kind = kind;
        runner::run(&s, None, &mut ())
    });
    // The first error, if any (cases after it may not have run).
    if let Some(e) = results.iter_mut().find_map(|r| match r.take() {
        Some(Err(e)) => Some(e),
        other => {
            *r = other;
            None
        }
    }) {
        return Err(e);
    }
    let mut summaries = results.into_iter().map(|r| match r {
        Some(Ok(s)) => s,
        _ => unreachable!("every case ran when none failed"),
    });
    let mut rows = Vec::new();
    for &n in horizons {
        let (mpc, rql) = (
            summaries.next().expect("two runs per horizon"),
            summaries.next().expect("two runs per horizon"),
        );
        rows.push(CompareRow {
            horizon: n,
            mpc,
            rql,
        });
    }
    Ok(rows)
}

/// The comparison as a Markdown table.
pub fn markdown(rows: &[CompareRow]) -> String {
    let mut out = String::from(
        "| N | controller | status | accumulated cost | mean cost | RMS roll (°) | RMS pitch (°) | mean speed (m/s) | MPC ms |\n|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        for (name, s) in [("MPC", &r.mpc), ("RQL", &r.rql)] {
            let status = match &s.reason {
                None => "completed".to_string(),
                Some(_) => format!("{:?} at {:.1} s", s.status, s.sim_time_s).to_lowercase(),
            };
            out += &format!(
                "| {} | {name} | {status} | {:.1} | {:.3} | {:.2} | {:.2} | {:.3} | {:.2} |\n",
                r.horizon,
                s.accumulated_running_cost,
                s.mean_running_cost,
                s.rms_roll_deg,
                s.rms_pitch_deg,
                s.mean_forward_speed_mps,
                s.mpc_solve_ms_mean
            );
        }
    }
    out
}
