//! Telemetry: what a simulation reports while it runs. A [`Sink`] receives every MPC tick and
//! every [`Event`]; `()` is the sink that keeps nothing, [`memory::MemorySink`] keeps
//! everything (for tests and metrics), [`tee::Tee`] feeds two sinks.

mod error;
pub mod event;
pub mod memory;
pub mod rerun;
pub mod tee;
pub mod timeseries;

pub use error::TelemetryError;
pub use event::{Event, Status};

use nalgebra::Vector3;

use crate::control::critic::CriticReport;
use crate::control::mpc::MpcOutput;
use crate::model::srb::State;
use crate::plant::visual::{BodyPose, Visual};
use crate::plant::{JointTorques, RobotState};

/// What a sink learns when a run starts.
#[derive(Clone, Debug)]
pub struct RunInfo<'a> {
    /// Scenario name.
    pub scenario: &'a str,
    /// The force planner.
    pub controller: crate::scenario::ControllerKind,
    /// Horizon N.
    pub horizon: usize,
    /// Prediction step δ (s).
    pub delta: f64,
    /// Where the controller's state comes from.
    pub estimator: crate::estimator::EstimatorKind,
    /// The plant's geometry.
    pub visual: &'a Visual,
}

/// The robot's pose at one instant, for drawing.
#[derive(Clone, Debug)]
pub struct FrameRecord<'a> {
    /// Simulation time (s).
    pub time: f64,
    /// Body poses in [`Visual::bodies`] order.
    pub bodies: &'a [BodyPose],
}

/// Points along each swing path a tick record carries (`SWING_SAMPLES + 1` per path).
pub const SWING_SAMPLES: usize = 16;

/// Swing-leg geometry at a tick.
#[derive(Clone, Debug, PartialEq)]
pub struct SwingInfo {
    /// Lift-off position (world).
    pub liftoff: Vector3<f64>,
    /// Touchdown target (world).
    pub touchdown: Vector3<f64>,
    /// Progress through the swing, or `None` in stance.
    pub progress: Option<f64>,
    /// The swing path from lift-off to touchdown, `SWING_SAMPLES + 1` points (world);
    /// empty in stance.
    pub path: Vec<Vector3<f64>>,
}

/// One MPC tick as the runner saw it.
#[derive(Clone, Debug)]
pub struct TickRecord<'a> {
    /// Simulation time (s).
    pub time: f64,
    /// The robot's state (yaw unwrapped).
    pub state: &'a RobotState,
    /// What the controller believed of it.
    pub estimate: &'a RobotState,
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
    /// Swing legs' paths.
    pub swing: &'a [SwingInfo; 4],
    /// The RQL critic after this tick's update.
    pub critic: Option<CriticReport>,
    /// The sample the planner was shown: `z_k` and `r(x_k, x_des,k, u_{k−1})` (none at the
    /// first tick).
    pub sample: Option<&'a crate::control::Sample>,
}

/// Receives a run's traces.
pub trait Sink {
    /// The run starts.
    fn start(&mut self, info: &RunInfo) {
        let _ = info;
    }
    /// How often the sink wants [`Sink::frame`] (s); `None` = never.
    fn frame_period(&self) -> Option<f64> {
        None
    }
    /// Whether the sink wants [`Sink::tick`] (the simulation skips assembling tick records,
    /// swing paths included, for sinks that keep nothing of them).
    fn wants_ticks(&self) -> bool {
        true
    }
    /// The robot's pose, at the frame period.
    fn frame(&mut self, frame: &FrameRecord) {
        let _ = frame;
    }
    /// One MPC tick.
    fn tick(&mut self, record: &TickRecord) {
        let _ = record;
    }
    /// An event (start, end, fall, fallback, push, command change) at simulation `time`.
    fn event(&mut self, time: f64, event: &Event) {
        let _ = (time, event);
    }
    /// The run ended (normally or early); a sink flushes and closes here.
    fn finish(&mut self) -> Result<(), TelemetryError> {
        Ok(())
    }
}

impl Sink for () {
    fn wants_ticks(&self) -> bool {
        false
    }
}
