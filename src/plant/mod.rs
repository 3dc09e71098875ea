//! Plants: what the controllers act on. [`mujoco::MujocoPlant`] simulates the full-leg robot;
//! [`rigid_body::RigidBodyPlant`] integrates the controllers' own SRB model.
//!
//! Both hand out the same plain [`RobotState`], so nothing downstream knows which one runs.

use nalgebra::{Matrix3, Vector3};

use crate::model::params::SrbParams;
use crate::model::srb::{self, Forces, State};

pub mod decimate;
mod error;
pub mod latency;
pub mod mismatch;
pub mod mujoco;
pub mod rigid_body;
pub mod robot_model;
pub mod sensors;
mod start;
pub mod terrain;
pub mod visual;

pub use error::PlantError;
pub use robot_model::{BaseState, RobotModel};
pub use sensors::Sensors;
pub use start::StartPose;

/// Leg names in quadlab's order (Unitree convention).
pub const LEG_NAMES: [&str; 4] = ["FR", "FL", "RR", "RL"];
/// Joint suffixes per leg, in order (hip abduction, thigh, calf).
pub const JOINT_SUFFIXES: [&str; 3] = ["hip_joint", "thigh_joint", "calf_joint"];
/// Number of actuated joints.
pub const NJOINTS: usize = 12;

/// Joint torques, leg-major: `[FR hip, FR thigh, FR calf, FL hip, …]` (N·m).
pub type JointTorques = [f64; NJOINTS];

/// One foot's state.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FootState {
    /// Foot centre (the `{leg}_foot` site) in the world frame (m).
    pub position: Vector3<f64>,
    /// Foot velocity in the world frame (m/s).
    pub velocity: Vector3<f64>,
    /// Velocity of the foot's lowest point, world frame (m/s): zero for a planted foot
    /// that rolls without slipping, while [`FootState::velocity`], the centre's, is not.
    pub ground_velocity: Vector3<f64>,
    /// `∂position/∂q_leg`: the 3×3 Jacobian with respect to this leg's (hip, thigh, calf)
    /// joints, world frame.
    pub jacobian: Matrix3<f64>,
    /// The foot's contact sensor: the MuJoCo plant's foot is in contact while the vertical
    /// ground force on it exceeds `plant.contact_threshold`; the rigid-body plant's while it
    /// stands or is on its ground.
    pub contact: bool,
    /// Ground reaction force on the foot, world frame (N); zero off the ground.
    pub force: Vector3<f64>,
}

/// Everything a controller may see of the robot, in plain data.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RobotState {
    /// Simulation time (s).
    pub time: f64,
    /// Whole-robot centre of mass, world frame (m).
    pub com_position: Vector3<f64>,
    /// Whole-robot CoM velocity, world frame (m/s).
    pub com_velocity: Vector3<f64>,
    /// Trunk frame origin, world frame (m).
    pub trunk_position: Vector3<f64>,
    /// Velocity of the trunk frame origin, world frame (m/s).
    pub trunk_velocity: Vector3<f64>,
    /// Trunk orientation as a unit quaternion `[w, x, y, z]`, body to world.
    pub trunk_quaternion: [f64; 4],
    /// Trunk orientation as ZYX Euler angles `[roll φ, pitch θ, yaw ψ]` (rad).
    pub euler: Vector3<f64>,
    /// Trunk orientation, body to world.
    pub rotation: Matrix3<f64>,
    /// Trunk angular velocity in the body frame `ω_B` (rad/s).
    pub omega_body: Vector3<f64>,
    /// Joint positions, leg-major (rad).
    pub joint_positions: [f64; NJOINTS],
    /// Joint velocities, leg-major (rad/s).
    pub joint_velocities: [f64; NJOINTS],
    /// Bias forces `C(q, q̇)` (gravity, Coriolis) at the joints, leg-major (N·m).
    pub joint_bias: [f64; NJOINTS],
    /// Viscous damping of each joint, leg-major (N·m·s/rad).
    pub joint_damping: [f64; NJOINTS],
    /// Dry friction (friction loss) of each joint, leg-major (N·m).
    pub joint_frictionloss: [f64; NJOINTS],
    /// Feet in [`LEG_NAMES`] order.
    pub feet: [FootState; 4],
}

impl RobotState {
    /// The SRB state `x = [p, Θ, v, ω_B]` with `p` the CoM.
    pub fn srb_state(&self) -> State {
        srb::state(
            self.com_position,
            self.euler,
            self.com_velocity,
            self.omega_body,
        )
    }
}

/// What the leg stack sends to a plant every physics step. The MuJoCo plant applies the
/// joint torques; the rigid-body plant, which has no legs, applies the planned forces at
/// the stance feet and moves the swing feet to their targets.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LegCommand {
    /// Joint torques, leg-major (N·m).
    pub torques: JointTorques,
    /// Planned ground reaction forces on the feet, world frame (N).
    pub forces: Forces,
    /// Which feet are scheduled in stance.
    pub stance: [bool; 4],
    /// Where the swing feet should be at the end of the step, world frame (m).
    pub swing_targets: [Vector3<f64>; 4],
}

/// A simulated robot the runner can drive.
pub trait Plant {
    /// The current state.
    fn state(&self) -> &RobotState;
    /// Physics timestep (s).
    fn timestep(&self) -> f64;
    /// The SRB parameters of the nominal model (mass, composite inertia): what a controller
    /// that does not know of any mismatch plans with.
    fn srb_params(&self) -> &SrbParams;
    /// The robot's sensors now (IMU, encoders, foot force), noise-free; an error names what
    /// is missing (the rigid-body plant has none).
    fn sensors(&self) -> Result<Sensors, PlantError> {
        Err(PlantError::InvalidInput {
            what: "plant",
            detail: "this plant has no sensors".into(),
        })
    }
    /// The controller's own model of this robot, evaluated at estimated states (`None`:
    /// the plant's state is already the nominal model's, as on the rigid-body plant).
    fn nominal_model(&self) -> Result<Option<Box<dyn RobotModel>>, PlantError> {
        Ok(None)
    }
    /// Advances one physics step under `command`.
    fn step(&mut self, command: &LegCommand) -> Result<(), PlantError>;
    /// Sets an external force on the trunk (world frame, N) at `point` (trunk frame, m);
    /// it stays until changed.
    fn set_external_force(&mut self, force: Vector3<f64>, point: Vector3<f64>);
    /// The plant's static geometry, for drawing.
    fn visual(&self) -> visual::Visual;
    /// The world pose of every body of [`Plant::visual`], now.
    fn body_poses(&self) -> Vec<visual::BodyPose>;
}

impl<P: Plant + ?Sized> Plant for Box<P> {
    fn state(&self) -> &RobotState {
        (**self).state()
    }
    fn timestep(&self) -> f64 {
        (**self).timestep()
    }
    fn srb_params(&self) -> &SrbParams {
        (**self).srb_params()
    }
    fn sensors(&self) -> Result<Sensors, PlantError> {
        (**self).sensors()
    }
    fn nominal_model(&self) -> Result<Option<Box<dyn RobotModel>>, PlantError> {
        (**self).nominal_model()
    }
    fn step(&mut self, command: &LegCommand) -> Result<(), PlantError> {
        (**self).step(command)
    }
    fn set_external_force(&mut self, force: Vector3<f64>, point: Vector3<f64>) {
        (**self).set_external_force(force, point)
    }
    fn visual(&self) -> visual::Visual {
        (**self).visual()
    }
    fn body_poses(&self) -> Vec<visual::BodyPose> {
        (**self).body_poses()
    }
}
