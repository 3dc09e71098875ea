//! Telemetry: what the runner reports while it runs. A [`Sink`] receives every MPC tick and
//! every event; `()` is the sink that keeps nothing, [`memory::MemorySink`] keeps everything
//! (for tests and metrics).

pub mod memory;

use crate::control::mpc::MpcOutput;
use crate::model::srb::State;
use crate::plant::{JointTorques, RobotState};

/// One MPC tick as the runner saw it.
#[derive(Clone, Debug)]
pub struct TickRecord<'a> {
    /// Simulation time (s).
    pub time: f64,
    /// The robot's state (yaw unwrapped).
    pub state: &'a RobotState,
    /// The desired state now.
    pub x_des: &'a State,
    /// The desired states over the horizon.
    pub x_des_horizon: &'a [State],
    /// The planner's result.
    pub plan: &'a MpcOutput,
    /// Scheduled stance of each foot now.
    pub stance: [bool; 4],
    /// Touchdown targets of the feet (world).
    pub footholds: &'a [nalgebra::Vector3<f64>; 4],
    /// Running cost `r(x_k, x_des,k, u_k)` of this tick.
    pub running_cost: f64,
    /// Running cost accumulated so far.
    pub accumulated_cost: f64,
    /// Joint torques commanded at this tick's first physics step.
    pub torques: &'a JointTorques,
}

/// Receives a run's traces.
pub trait Sink {
    /// One MPC tick.
    fn tick(&mut self, record: &TickRecord) {
        let _ = record;
    }
    /// A text event (start, end, fall, fallback, push, command change).
    fn event(&mut self, time: f64, text: &str) {
        let _ = (time, text);
    }
    /// The run ended (normally or early); a sink flushes and closes here.
    fn finish(&mut self) {}
}

impl Sink for () {}
