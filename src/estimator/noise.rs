//! Sensor noise and bias: white Gaussian noise of the given standard deviation on every
//! reading plus a constant bias, drawn from the run's seed (its own stream), so a scenario
//! and seed give the same readings every run.

use nalgebra::{UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::plant::Sensors;
use crate::range::RangeError;

/// `[estimator.noise]`: standard deviations per reading and constant biases.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensorNoise {
    /// Gyroscope (rad/s).
    pub gyro: f64,
    /// Gyroscope bias, IMU frame (rad/s).
    pub gyro_bias: [f64; 3],
    /// Accelerometer (m/s²).
    pub accelerometer: f64,
    /// Accelerometer bias, IMU frame (m/s²).
    pub accelerometer_bias: [f64; 3],
    /// The IMU's orientation output, per axis of a small body-frame rotation (rad).
    pub orientation: f64,
    /// Joint encoders (rad).
    pub encoder: f64,
    /// Joint velocity readings (rad/s).
    pub encoder_velocity: f64,
    /// Foot force sensors (N).
    pub foot_force: f64,
}

impl Default for SensorNoise {
    /// A MEMS IMU sampled at 500 Hz (gyro ≈ 0.005 °/s/√Hz, accelerometer ≈ 100 µg/√Hz,
    /// a 0.05° attitude output), 16-bit joint encoders, velocity from encoder differences
    /// and a 2 N foot force sensor; no bias.
    fn default() -> Self {
        Self {
            gyro: 0.002,
            gyro_bias: [0.0; 3],
            accelerometer: 0.02,
            accelerometer_bias: [0.0; 3],
            orientation: 0.001,
            encoder: 1e-4,
            encoder_velocity: 0.02,
            foot_force: 2.0,
        }
    }
}

impl SensorNoise {
    /// Checks ranges: the first value out of its range, as a [`RangeError`].
    pub fn check(&self) -> Result<(), RangeError> {
        for (field, v, max, range) in [
            ("gyro", self.gyro, 10.0, "[0, 10] rad/s"),
            ("accelerometer", self.accelerometer, 100.0, "[0, 100] m/s²"),
            ("orientation", self.orientation, 1.0, "[0, 1] rad"),
            ("encoder", self.encoder, 1.0, "[0, 1] rad"),
            (
                "encoder_velocity",
                self.encoder_velocity,
                100.0,
                "[0, 100] rad/s",
            ),
            ("foot_force", self.foot_force, 1000.0, "[0, 1000] N"),
        ] {
            if !(v.is_finite() && (0.0..=max).contains(&v)) {
                return Err(RangeError::new(field, range, v.to_string()));
            }
        }
        for (field, b, max, range) in [
            ("gyro_bias", self.gyro_bias, 10.0, "each within ±10 rad/s"),
            (
                "accelerometer_bias",
                self.accelerometer_bias,
                100.0,
                "each within ±100 m/s²",
            ),
        ] {
            if !b.iter().all(|v| v.is_finite() && v.abs() <= max) {
                return Err(RangeError::new(field, range, format!("{b:?}")));
            }
        }
        Ok(())
    }

    /// `s` as the sensors read it: noise from `normal` (a standard normal source) and bias.
    pub fn corrupt(&self, s: &mut Sensors, normal: &mut dyn FnMut() -> f64) {
        let mut vec3 = |std: f64| Vector3::new(std * normal(), std * normal(), std * normal());
        s.gyro += Vector3::from(self.gyro_bias) + vec3(self.gyro);
        s.accelerometer += Vector3::from(self.accelerometer_bias) + vec3(self.accelerometer);
        let tilt = vec3(self.orientation);
        let [w, x, y, z] = s.orientation;
        let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z))
            * UnitQuaternion::from_scaled_axis(tilt);
        s.orientation = [q.w, q.i, q.j, q.k];
        for v in s.joint_positions.iter_mut() {
            *v += self.encoder * normal();
        }
        for v in s.joint_velocities.iter_mut() {
            *v += self.encoder_velocity * normal();
        }
        for f in s.foot_forces.iter_mut() {
            *f += self.foot_force * normal();
        }
    }
}
