//! How far the controller's belief is from the truth: trunk velocity and height errors
//! (RMS over the run's physics steps) and the horizontal position drift at its end.

use serde::{Deserialize, Serialize};

use crate::plant::RobotState;

/// Running estimator errors.
#[derive(Clone, Debug, Default)]
pub struct Accuracy {
    velocity_sq: f64,
    height_sq: f64,
    steps: usize,
    drift: f64,
}

/// The summary's estimator errors.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct AccuracySummary {
    /// RMS of the trunk velocity error (m/s).
    pub velocity_rms_mps: f64,
    /// Horizontal trunk position error at the end (m).
    pub position_drift_m: f64,
    /// RMS of the trunk height error (m).
    pub height_rms_m: f64,
}

impl Accuracy {
    /// Adds one step: what the controller saw against the truth.
    pub fn record(&mut self, seen: &RobotState, truth: &RobotState) {
        let dp = seen.trunk_position - truth.trunk_position;
        self.velocity_sq += (seen.trunk_velocity - truth.trunk_velocity).norm_squared();
        self.height_sq += dp.z * dp.z;
        self.drift = dp.xy().norm();
        self.steps += 1;
    }

    /// The errors so far.
    pub fn summary(&self) -> AccuracySummary {
        let n = self.steps.max(1) as f64;
        AccuracySummary {
            velocity_rms_mps: (self.velocity_sq / n).sqrt(),
            position_drift_m: self.drift,
            height_rms_m: (self.height_sq / n).sqrt(),
        }
    }
}
