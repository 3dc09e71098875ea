//! A sink that writes one CSV row per MPC tick: time, state, desired state, planned forces,
//! running and accumulated cost, planner iterations.

use std::io::Write as _;
use std::path::PathBuf;

use super::rerun::TelemetryError;
use super::{Sink, TickRecord};
use crate::model::srb::NX;

const STATE: [&str; NX] = [
    "x", "y", "z", "roll", "pitch", "yaw", "vx", "vy", "vz", "wx", "wy", "wz",
];

/// Collects rows and writes `path` at the end of the run.
pub struct TimeseriesSink {
    path: PathBuf,
    rows: Vec<String>,
}

impl TimeseriesSink {
    /// A sink writing to `path`.
    pub fn new(path: PathBuf) -> Self {
        Self {
            path,
            rows: Vec::new(),
        }
    }

    fn header() -> String {
        let mut h = vec!["t".to_string()];
        h.extend(STATE.iter().map(|s| s.to_string()));
        h.extend(STATE.iter().map(|s| format!("{s}_des")));
        for leg in crate::plant::LEG_NAMES {
            h.extend(["fx", "fy", "fz"].iter().map(|c| format!("{leg}_{c}")));
        }
        h.extend(["running_cost", "accumulated_cost", "qp_iterations"].map(String::from));
        h.join(",")
    }
}

impl Sink for TimeseriesSink {
    fn tick(&mut self, r: &TickRecord) {
        let x = r.state.srb_state();
        let u = r.plan.forces.first().copied().unwrap_or_default();
        let mut row = vec![format!("{}", r.time)];
        row.extend(x.iter().map(|v| format!("{v}")));
        row.extend(r.x_des.iter().map(|v| format!("{v}")));
        row.extend(u.iter().map(|v| format!("{v}")));
        row.push(format!("{}", r.running_cost));
        row.push(format!("{}", r.accumulated_cost));
        row.push(format!("{}", r.plan.qp_iterations));
        self.rows.push(row.join(","));
    }

    fn finish(&mut self) -> Result<(), TelemetryError> {
        let err = |e: std::io::Error| TelemetryError::Write {
            path: self.path.clone(),
            message: e.to_string(),
        };
        let mut f = std::io::BufWriter::new(std::fs::File::create(&self.path).map_err(err)?);
        writeln!(f, "{}", Self::header()).map_err(err)?;
        for row in &self.rows {
            writeln!(f, "{row}").map_err(err)?;
        }
        f.flush().map_err(err)
    }
}

/// Two sinks as one: every call goes to both, in order.
pub struct Tee<'a>(pub &'a mut dyn Sink, pub &'a mut dyn Sink);

impl Sink for Tee<'_> {
    fn start(&mut self, info: &super::RunInfo) {
        self.0.start(info);
        self.1.start(info);
    }

    fn frame_period(&self) -> Option<f64> {
        match (self.0.frame_period(), self.1.frame_period()) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }

    fn frame(&mut self, frame: &super::FrameRecord) {
        self.0.frame(frame);
        self.1.frame(frame);
    }

    fn tick(&mut self, record: &TickRecord) {
        self.0.tick(record);
        self.1.tick(record);
    }

    fn event(&mut self, time: f64, text: &str) {
        self.0.event(time, text);
        self.1.event(time, text);
    }

    fn finish(&mut self) -> Result<(), TelemetryError> {
        let a = self.0.finish();
        let b = self.1.finish();
        a.and(b)
    }
}
