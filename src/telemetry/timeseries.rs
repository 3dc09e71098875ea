//! A sink that writes one CSV row per MPC tick (streamed, so memory stays flat): time,
//! state, desired state, planned forces, running and accumulated cost, planner iterations,
//! and the critic's sample (`z_k` as `sample_<state>`, `sample_fx`/`_fy`/`_fz`, and `sample_cost`
//! = `r(x_k, x_des,k, u_{k−1})`; empty at the first tick): what an offline fit of a
//! terminal cost needs.

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use super::{Sink, TelemetryError, TickRecord};
use crate::model::srb::STATE_NAMES;

/// Streams rows to a CSV file.
pub struct TimeseriesSink {
    path: PathBuf,
    writer: csv::Writer<BufWriter<File>>,
    error: Option<String>,
}

impl TimeseriesSink {
    /// Creates `path` and writes the header.
    pub fn create(path: &Path) -> Result<Self, TelemetryError> {
        let err = |e: &dyn std::fmt::Display| TelemetryError::Write {
            path: path.to_path_buf(),
            message: e.to_string(),
        };
        let file = File::create(path).map_err(|e| err(&e))?;
        let mut writer = csv::Writer::from_writer(BufWriter::new(file));
        writer.write_record(Self::header()).map_err(|e| err(&e))?;
        Ok(Self {
            path: path.to_path_buf(),
            writer,
            error: None,
        })
    }

    /// The column names.
    pub fn header() -> Vec<String> {
        let mut h = vec!["t".to_string()];
        h.extend(STATE_NAMES.iter().map(|s| s.to_string()));
        h.extend(STATE_NAMES.iter().map(|s| format!("{s}_des")));
        for leg in crate::plant::LEG_NAMES {
            h.extend(["fx", "fy", "fz"].iter().map(|c| format!("{leg}_{c}")));
        }
        h.extend(["running_cost", "accumulated_cost", "qp_iterations"].map(String::from));
        h.extend(STATE_NAMES.iter().map(|s| format!("sample_{s}")));
        h.extend(["sample_fx", "sample_fy", "sample_fz", "sample_cost"].map(String::from));
        h
    }
}

/// Columns of the sample: `z` and its cost.
const SAMPLE_COLUMNS: usize = crate::control::critic::NZ + 1;

impl Sink for TimeseriesSink {
    fn tick(&mut self, r: &TickRecord) {
        let x = r.state.srb_state();
        let u = r.plan.forces.first().copied().unwrap_or_default();
        let mut row = vec![r.time.to_string()];
        row.extend(x.iter().map(f64::to_string));
        row.extend(r.x_des.iter().map(f64::to_string));
        row.extend(u.iter().map(f64::to_string));
        row.push(r.running_cost.to_string());
        row.push(r.accumulated_cost.to_string());
        row.push(r.plan.qp_iterations.to_string());
        match r.sample {
            Some(s) => {
                row.extend(s.z.iter().map(f64::to_string));
                row.push(s.cost.to_string());
            }
            None => row.extend(std::iter::repeat_n(String::new(), SAMPLE_COLUMNS)),
        }
        if let Err(e) = self.writer.write_record(&row) {
            self.error.get_or_insert(e.to_string());
        }
    }

    fn finish(&mut self) -> Result<(), TelemetryError> {
        let flushed = self.writer.flush().map_err(|e| e.to_string());
        match self.error.take().map(Err).unwrap_or(flushed) {
            Ok(()) => Ok(()),
            Err(message) => Err(TelemetryError::Write {
                path: self.path.clone(),
                message,
            }),
        }
    }
}
