//! What a legged robot measures of itself: an IMU on the trunk, joint encoders and a force
//! sensor in each foot. The plant reports them noise-free; the estimator's side adds the
//! configured noise and bias (see `estimator::noise`).

use nalgebra::Vector3;

use super::NJOINTS;

/// One reading of every sensor.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Sensors {
    /// Time of the reading (s).
    pub time: f64,
    /// The IMU's orientation `[w, x, y, z]`, body to world (an IMU's attitude output).
    pub orientation: [f64; 4],
    /// Gyroscope: angular velocity, IMU (trunk) frame (rad/s).
    pub gyro: Vector3<f64>,
    /// Accelerometer: specific force (acceleration minus gravity), IMU frame (m/s²); over
    /// the last physics step.
    pub accelerometer: Vector3<f64>,
    /// Joint encoders, leg-major (rad).
    pub joint_positions: [f64; NJOINTS],
    /// Joint velocity readings, leg-major (rad/s).
    pub joint_velocities: [f64; NJOINTS],
    /// Normal force on each foot over the last physics step (N).
    pub foot_forces: [f64; 4],
}
