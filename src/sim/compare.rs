//! MPC vs RQL on one scenario across horizons: the paper's comparison, measured.

use std::sync::Mutex;

use super::metrics::Summary;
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
    let results: Mutex<Vec<Option<Result<Summary, RunError>>>> =
        Mutex::new((0..cases.len()).map(|_| None).collect());
    let next = Mutex::new(0usize);
    std::thread::scope(|scope| {
        for _ in 0..jobs.max(1) {
            scope.spawn(|| loop {
                let i = {
                    let mut n = next.lock().expect("queue lock");
                    let i = *n;
                    *n += 1;
                    i
                };
                let Some(&(horizon, kind)) = cases.get(i) else {
                    break;
                };
                let mut s = base.clone();
                s.controller.mpc.horizon = horizon;
                s.controller.kind = kind;
                let r = runner::run(&s, None, &mut ());
                results.lock().expect("results lock")[i] = Some(r);
            });
        }
    });
    let mut results = results.into_inner().expect("results lock");
    let mut rows = Vec::new();
    for (k, &n) in horizons.iter().enumerate() {
        let mpc = results[2 * k].take().expect("every case ran")?;
        let rql = results[2 * k + 1].take().expect("every case ran")?;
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
