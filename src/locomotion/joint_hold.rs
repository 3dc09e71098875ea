//! A joint-space PD hold: `τ = K_p (q* − q) − K_d q̇`, clamped to the motor limit. It keeps
//! the robot at a nominal pose without any dynamics model (used to check the plant and to settle).

use crate::model::scale::{Ratios, RobotScale, Rule};
use crate::plant::{JointTorques, RobotState, NJOINTS};

/// The A1's nominal standing joint angles per leg (hip, thigh, calf), rad.
pub const STAND_POSE: [f64; 3] = [0.0, 0.9, -1.8];

/// Joint-space PD hold gains and target.
#[derive(Clone, Debug, PartialEq)]
pub struct JointHold {
    /// Target joint positions, leg-major (rad).
    pub target: [f64; NJOINTS],
    /// Proportional gain (N·m/rad).
    pub kp: f64,
    /// Derivative gain (N·m·s/rad).
    pub kd: f64,
    /// Torque limits `[min, max]` per joint, leg-major (N·m): the model's motor ranges.
    pub torque_limits: [[f64; 2]; NJOINTS],
}

impl JointHold {
    /// The stand-pose hold (K_p = 80 N·m/rad, K_d = 3 N·m·s/rad) within `torque_limits`.
    pub fn stand(torque_limits: [[f64; 2]; NJOINTS]) -> Self {
        Self {
            target: std::array::from_fn(|j| STAND_POSE[j % 3]),
            kp: 80.0,
            kd: 3.0,
            torque_limits,
        }
    }

    /// The hold about a robot's start pose `start` (leg-major joint angles), with the A1's
    /// gains scaled to it ([`crate::model::scale`]: stiffness × M·L, damping × M·L·√L).
    pub fn about(
        start: [f64; NJOINTS],
        ratios: &Ratios,
        scale: &RobotScale,
        torque_limits: [[f64; 2]; NJOINTS],
    ) -> Self {
        let a1 = Self::stand(torque_limits);
        Self {
            target: start,
            kp: Rule::JointStiffness.apply(a1.kp, ratios, scale),
            kd: Rule::JointDamping.apply(a1.kd, ratios, scale),
            torque_limits,
        }
    }

    /// Torques for `state`.
    pub fn torques(&self, state: &RobotState) -> JointTorques {
        std::array::from_fn(|j| {
            let tau = self.kp * (self.target[j] - state.joint_positions[j])
                - self.kd * state.joint_velocities[j];
            tau.clamp(self.torque_limits[j][0], self.torque_limits[j][1])
        })
    }
}
