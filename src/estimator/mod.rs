//! State estimation: what the controller believes about the robot, from what a robot
//! measures. `[estimator] kind` chooses the source of the base state — the simulator's
//! truth (`ground_truth`, the default) or a Kalman filter on noisy sensors (`kf`, see
//! [`kf`]) — and the controller's nominal model ([`RobotModel`]) completes it into the plain
//! [`RobotState`] the planner and the leg stack work with. The simulated robot's own masses,
//! damping, friction and bias forces never reach the controller.

pub mod accuracy;
pub mod kf;
pub mod noise;
mod perception;

use serde::{Deserialize, Serialize};

pub use accuracy::Accuracy;
pub use kf::KfSettings;
pub use noise::SensorNoise;
pub use perception::Perception;

use crate::plant::{RobotModel, RobotState};
use crate::range::RangeError;

/// Where the controller's base state comes from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EstimatorKind {
    /// The simulated trunk's pose and velocity and the true joint states.
    #[default]
    GroundTruth,
    /// A linear Kalman filter on the IMU, encoders and foot force sensors.
    Kf,
}

/// `[estimator]` settings.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EstimatorSettings {
    /// The base state's source.
    pub kind: EstimatorKind,
    /// `[estimator.noise]`: the sensors' noise and bias (`kf` only).
    pub noise: SensorNoise,
    /// `[estimator.kf]`: the filter's tuning.
    pub kf: KfSettings,
}

impl EstimatorSettings {
    /// Checks ranges: the first bad value, its field relative to `[estimator]`.
    pub fn check(&self) -> Result<(), RangeError> {
        self.noise.check().map_err(|e| e.under("noise"))?;
        self.kf.check().map_err(|e| e.under("kf"))
    }
}

/// The nominal model's state at `base`, with the feet's `contact` and `force` readings.
fn complete(
    model: &mut dyn RobotModel,
    base: &crate::plant::BaseState,
    contact: &[bool; 4],
    force: &[nalgebra::Vector3<f64>; 4],
    out: &mut RobotState,
) {
    out.clone_from(model.evaluate(base));
    for (leg, foot) in out.feet.iter_mut().enumerate() {
        foot.contact = contact[leg];
        foot.force = force[leg];
    }
}

/// The nominal model's state at the true base and joints, with the true feet's contacts.
fn of_truth(model: &mut dyn RobotModel, truth: &RobotState, out: &mut RobotState) {
    let contact = truth.feet.each_ref().map(|f| f.contact);
    let force = truth.feet.each_ref().map(|f| f.force);
    complete(
        model,
        &crate::plant::BaseState::of(truth),
        &contact,
        &force,
        out,
    );
}
