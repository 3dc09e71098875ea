//! The controller's model of the robot's body: given what the robot knows of its base (an
//! estimate, or the truth) and its joints, the whole plain [`RobotState`] the controller
//! works with — CoM, feet, foot Jacobians, the legs' bias forces, damping and friction —
//! from the *nominal* model, never from the simulated robot a mismatch may have changed.

use nalgebra::Vector3;

use super::{RobotState, NJOINTS};

/// The base and joints of the robot as the controller knows them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BaseState {
    /// Time (s).
    pub time: f64,
    /// Trunk frame origin, world frame (m).
    pub position: Vector3<f64>,
    /// Trunk orientation `[w, x, y, z]`, body to world (normalised by the model).
    pub quaternion: [f64; 4],
    /// Velocity of the trunk origin, world frame (m/s).
    pub velocity: Vector3<f64>,
    /// Trunk angular velocity, body frame (rad/s).
    pub omega_body: Vector3<f64>,
    /// Joint positions, leg-major (rad).
    pub joint_positions: [f64; NJOINTS],
    /// Joint velocities, leg-major (rad/s).
    pub joint_velocities: [f64; NJOINTS],
}

impl BaseState {
    /// The base and joints of `state`.
    pub fn of(state: &RobotState) -> Self {
        Self {
            time: state.time,
            position: state.trunk_position,
            quaternion: state.trunk_quaternion,
            velocity: state.trunk_velocity,
            omega_body: state.omega_body,
            joint_positions: state.joint_positions,
            joint_velocities: state.joint_velocities,
        }
    }
}

/// A robot model the controller evaluates at the states it believes.
pub trait RobotModel {
    /// The state of the model at `base`: everything but the feet's contact and force (left
    /// false and zero). The same `base` gives bit-identical results.
    fn evaluate(&mut self, base: &BaseState) -> &RobotState;
    /// Each foot's radius: how far its centre stands above the ground (m).
    fn foot_radii(&self) -> [f64; 4];
    /// Whether this model is the plant's own robot, parameter for parameter (no mismatch):
    /// then its state at the true base and joints is the plant's state, bit for bit, and
    /// need not be evaluated.
    fn matches_plant(&self) -> bool {
        false
    }
}
