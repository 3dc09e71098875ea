//! The state estimate beside the truth, for runs with an estimator: the trunk's position and
//! velocity errors as plots, and the last [`TRAIL`] planner ticks of both trunk
//! trajectories in the 3D view.

use super::{f32x3, RerunSink};
use crate::telemetry::TickRecord;

/// Planner ticks of trunk trajectory drawn behind the robot (true and estimated).
pub(super) const TRAIL: usize = 120;

impl RerunSink {
    /// The estimate beside the truth: trunk position and velocity errors, and the last
    /// [`TRAIL`] ticks of both trunk trajectories.
    pub(super) fn estimator_tick(&mut self, r: &TickRecord) {
        let t = r.time;
        let dv = r.estimate.trunk_velocity - r.state.trunk_velocity;
        let dp = r.estimate.trunk_position - r.state.trunk_position;
        for (k, axis) in ["x", "y", "z"].iter().enumerate() {
            self.scalar(format!("plots/estimator/velocity_error/{axis}"), t, dv[k]);
            self.scalar(format!("plots/estimator/position_error/{axis}"), t, dp[k]);
        }
        for (trail, p) in self
            .trails
            .iter_mut()
            .zip([&r.state.trunk_position, &r.estimate.trunk_position])
        {
            if trail.len() == TRAIL {
                trail.pop_front();
            }
            trail.push_back(f32x3(p));
        }
        let [truth, estimate] = &self.trails;
        self.overlays
            .trail_true
            .push(truth.iter().copied().collect());
        self.overlays
            .trail_estimate
            .push(estimate.iter().copied().collect());
    }
}
