//! Footholds by the Raibert heuristic:
//!
//! ```text
//! p_foot = p_hip(t_td) + v_hip T_stance / 2 + k e + k_e (|e| − d)⁺ e/|e|,
//! |p_foot − p_hip|_xy ≤ reach
//! ```
//!
//! with `e = v − v_des` (horizontal), the error against the reference (which follows the
//! robot after a push, within `reference.max_velocity_lead` per axis, so `|e|` stays below
//! about 0.57 m/s): the capture-point term `k e`, and a second gain `k_e` on the part of the
//! error beyond a dead band `d` — a push's error, which the estimate's noise seldom reaches,
//! steps further without feeding that noise into every step.
//!
//! with the hip's position predicted at touchdown from the reference (CoM moving with
//! `v_des`, heading turning with `ω_z`), `v_hip = v + ω × r_hip` the hip's velocity, and the
//! foot placed on the ground (`z = ground + foot radius`, the foot site being the sphere's
//! centre).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::model::rotation::rot_z;

/// Foothold settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FootholdSettings {
    /// Velocity-error feedback gain `k` (s).
    pub feedback_gain: f64,
    /// Extra gain `k_e` on the velocity error beyond `error_deadband` (s).
    pub error_gain: f64,
    /// The dead band `d` of `error_gain` (m/s).
    pub error_deadband: f64,
    /// Largest horizontal distance of a foothold from its hip (m).
    pub max_reach: f64,
    /// Ground height (m).
    pub ground_height: f64,
    /// Foot sphere radius (m): the foot site sits this high above the ground in contact.
    pub foot_radius: f64,
}

impl Default for FootholdSettings {
    fn default() -> Self {
        Self {
            // √(h/g) at h ≈ 0.25 m: the capture-point gain.
            feedback_gain: 0.16,
            error_gain: 0.0,
            error_deadband: 0.3,
            max_reach: 0.4,
            ground_height: 0.0,
            foot_radius: 0.02,
        }
    }
}

/// What the heuristic needs to know about the body.
#[derive(Clone, Copy, Debug)]
pub struct BodyMotion {
    /// CoM position now (world).
    pub com: Vector3<f64>,
    /// CoM velocity now (world).
    pub velocity: Vector3<f64>,
    /// Desired CoM velocity (world).
    pub velocity_des: Vector3<f64>,
    /// Heading (yaw) now (rad).
    pub yaw: f64,
    /// Desired yaw rate (rad/s).
    pub yaw_rate_des: f64,
}

/// The foothold for a leg whose hip sits at `hip_offset` (body frame, from the CoM, only x
/// and y used), touching down `time_to_touchdown` from now and standing `stance_time`.
pub fn raibert(
    settings: &FootholdSettings,
    body: &BodyMotion,
    hip_offset: &Vector3<f64>,
    time_to_touchdown: f64,
    stance_time: f64,
) -> Vector3<f64> {
    let yaw_td = body.yaw + body.yaw_rate_des * time_to_touchdown;
    let offset = rot_z(yaw_td) * Vector3::new(hip_offset.x, hip_offset.y, 0.0);
    let hip = body.com + body.velocity_des * time_to_touchdown + offset;
    let omega = Vector3::new(0.0, 0.0, body.yaw_rate_des);
    let v_hip = body.velocity + omega.cross(&offset);
    let error = body.velocity - body.velocity_des;
    let mut step = v_hip * (stance_time / 2.0) + error * settings.feedback_gain;
    step.z = 0.0;
    if settings.error_gain > 0.0 {
        // Off by default: no norm on the hot path then.
        let error = Vector3::new(error.x, error.y, 0.0);
        let excess = error.norm() - settings.error_deadband;
        if excess > 0.0 {
            step += error * (settings.error_gain * excess / error.norm());
        }
    }
    if step.norm() > settings.max_reach {
        step *= settings.max_reach / step.norm();
    }
    Vector3::new(
        hip.x + step.x,
        hip.y + step.y,
        settings.ground_height + settings.foot_radius,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn body(v: Vector3<f64>, v_des: Vector3<f64>) -> BodyMotion {
        BodyMotion {
            com: Vector3::new(0.0, 0.0, 0.25),
            velocity: v,
            velocity_des: v_des,
            yaw: 0.0,
            yaw_rate_des: 0.0,
        }
    }

    #[test]
    fn standing_still_puts_the_foot_under_the_hip() {
        let s = FootholdSettings::default();
        let p = raibert(
            &s,
            &body(Vector3::zeros(), Vector3::zeros()),
            &Vector3::new(0.18, -0.13, 0.0),
            0.1,
            0.15,
        );
        assert!((p - Vector3::new(0.18, -0.13, 0.02)).norm() < 1e-12);
    }

    #[test]
    fn moving_forward_steps_ahead_and_feedback_adds_to_it() {
        let s = FootholdSettings::default();
        let v = Vector3::new(0.5, 0.0, 0.0);
        let p = raibert(&s, &body(v, v), &Vector3::new(0.18, -0.13, 0.0), 0.1, 0.15);
        // Hip moves 0.05 m before touchdown, then + v T/2 = 0.0375 m.
        assert!((p.x - (0.18 + 0.05 + 0.0375)).abs() < 1e-12);
        let slow = raibert(
            &s,
            &body(Vector3::new(0.3, 0.0, 0.0), v),
            &Vector3::new(0.18, -0.13, 0.0),
            0.1,
            0.15,
        );
        assert!(slow.x < p.x, "a lagging body steps shorter");
    }

    #[test]
    fn the_error_gain_acts_beyond_its_dead_band_only() {
        let off = FootholdSettings::default();
        let on = FootholdSettings {
            error_gain: 0.3,
            error_deadband: 0.3,
            ..off.clone()
        };
        let hip = Vector3::new(0.18, -0.13, 0.0);
        let v_des = Vector3::new(0.5, 0.0, 0.0);
        // 0.2 m/s of error, inside the dead band: the same foothold to the bit.
        let small = body(Vector3::new(0.7, 0.0, 0.0), v_des);
        assert_eq!(
            raibert(&on, &small, &hip, 0.1, 0.15),
            raibert(&off, &small, &hip, 0.1, 0.15)
        );
        // 0.5 m/s: 0.3 s × (0.5 − 0.3) m/s = 6 cm further along the error.
        let large = body(Vector3::new(1.0, 0.0, 0.0), v_des);
        let dx = raibert(&on, &large, &hip, 0.1, 0.15).x - raibert(&off, &large, &hip, 0.1, 0.15).x;
        assert!((dx - 0.06).abs() < 1e-12, "{dx}");
    }

    #[test]
    fn the_reach_is_clamped() {
        let s = FootholdSettings::default();
        let p = raibert(
            &s,
            &body(Vector3::new(10.0, 0.0, 0.0), Vector3::zeros()),
            &Vector3::new(0.18, 0.13, 0.0),
            0.0,
            0.15,
        );
        assert!(((p - Vector3::new(0.18, 0.13, 0.02)).norm() - s.max_reach).abs() < 1e-12);
    }
}
