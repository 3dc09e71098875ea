//! Typed run events: what happened and when, for the sinks (a log level, a marker) and, via
//! [`std::fmt::Display`], for people (the text the recording's log shows).

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::control::mpc::Outcome;
use crate::control::qp::QpStatus;
use crate::plant::StartPose;
use crate::scenario::{ControllerKind, PlantKind};

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Ran its full duration.
    Completed,
    /// Trunk height or tilt beyond the termination limits.
    Fell,
    /// The simulation diverged.
    Diverged,
    /// Stopped on request (Ctrl-C).
    Interrupted,
    /// Still running: a summary taken before the run ended ([`crate::sim::Simulation::summary`]).
    Running,
}

/// Something that happened during a run.
#[derive(Clone, Debug, PartialEq)]
pub enum Event {
    /// The run starts.
    Start {
        /// Scenario name.
        scenario: String,
        /// The force planner.
        controller: ControllerKind,
        /// The plant.
        plant: PlantKind,
        /// Horizon N.
        horizon: usize,
        /// Prediction step δ (s).
        delta: f64,
        /// Gait name.
        gait: String,
        /// The start pose: the keyframe, raised or replaced.
        start: StartPose,
    },
    /// A new entry of the command timeline takes over.
    Command {
        /// Forward speed (m/s).
        vx: f64,
        /// Lateral speed (m/s).
        vy: f64,
        /// Yaw rate (rad/s).
        yaw_rate: f64,
        /// CoM height (m).
        height: f64,
    },
    /// A gait change was asked for; it takes over at `at`.
    Gait {
        /// The new gait.
        name: String,
        /// When it takes over (s).
        at: f64,
    },
    /// A push on the trunk starts.
    Push {
        /// Force, world frame (N).
        force: [f64; 3],
        /// Point, trunk frame (m).
        point: [f64; 3],
        /// Duration (s).
        duration: f64,
    },
    /// The active push ends.
    PushEnds,
    /// The QP did not solve; the planner fell back.
    SolverFallback {
        /// Which fallback.
        outcome: Outcome,
        /// The QP's status.
        status: QpStatus,
    },
    /// The robot fell (termination limits).
    Fell {
        /// When (s).
        time: f64,
        /// CoM height (m).
        height: f64,
        /// Roll (rad).
        roll: f64,
        /// Pitch (rad).
        pitch: f64,
    },
    /// The simulation diverged.
    Diverged {
        /// Time of the last good step (s).
        time: f64,
        /// The plant's warning.
        warning: String,
        /// Extra information (e.g. MuJoCo's DOF index).
        info: i32,
    },
    /// Who drives the joints changes: torques from outside the controller
    /// (`Simulation::step_torques`) from here on, or the controller again.
    Driver {
        /// Whether the torques now come from outside.
        external: bool,
    },
    /// Stopped on request.
    Interrupted {
        /// When (s).
        time: f64,
    },
    /// The run could not go on (the error's text).
    Error(String),
    /// The run ended.
    End {
        /// How.
        status: Status,
        /// Simulated time (s).
        sim_time: f64,
        /// Σ r over MPC ticks.
        accumulated_cost: f64,
    },
}

impl Event {
    /// Whether a viewer should flag this event (a fall, a divergence, an error, a fallback).
    pub fn is_warning(&self) -> bool {
        matches!(
            self,
            Event::Fell { .. }
                | Event::Diverged { .. }
                | Event::Error(_)
                | Event::SolverFallback { .. }
        )
    }
}

impl fmt::Display for Event {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Event::Start {
                scenario,
                controller,
                plant,
                horizon,
                delta,
                gait,
                start,
            } => write!(
                f,
                "start: scenario `{scenario}`, {controller:?} on {plant:?}, N = {horizon}, δ = {delta} s, gait {gait}, {start}"
            ),
            Event::Command {
                vx,
                vy,
                yaw_rate,
                height,
            } => write!(
                f,
                "command: vx {vx} m/s, vy {vy} m/s, yaw rate {yaw_rate} rad/s, height {height:.3} m"
            ),
            Event::Gait { name, at } => write!(f, "gait: {name} from t = {at:.3} s"),
            Event::Push {
                force,
                point,
                duration,
            } => write!(f, "push: {force:?} N at {point:?} m for {duration} s"),
            Event::PushEnds => write!(f, "push ends"),
            Event::SolverFallback { outcome, status } => {
                write!(f, "solver fallback ({outcome:?}): QP status {status:?}")
            }
            Event::Fell {
                time,
                height,
                roll,
                pitch,
            } => write!(
                f,
                "fell at t = {time:.3} s: CoM height {height:.3} m, roll {:.1}°, pitch {:.1}°",
                roll.to_degrees(),
                pitch.to_degrees()
            ),
            Event::Diverged {
                time,
                warning,
                info,
            } => write!(f, "diverged at t = {time:.4} s: {warning} (info {info})"),
            Event::Driver { external: true } => {
                write!(f, "joint torques from outside the controller (step_torques)")
            }
            Event::Driver { external: false } => write!(f, "the controller drives the joints"),
            Event::Interrupted { time } => write!(f, "interrupted at t = {time:.3} s"),
            Event::Error(text) => write!(f, "error: {text}"),
            Event::End {
                status,
                sim_time,
                accumulated_cost,
            } => write!(
                f,
                "end: {status:?} after {sim_time:.3} s, accumulated running cost {accumulated_cost:.4}"
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn warnings_are_the_bad_endings_and_fallbacks() {
        let fell = Event::Fell {
            time: 1.0,
            height: 0.1,
            roll: 0.0,
            pitch: 0.9,
        };
        assert!(fell.is_warning());
        assert_eq!(
            fell.to_string(),
            "fell at t = 1.000 s: CoM height 0.100 m, roll 0.0°, pitch 51.6°"
        );
        assert!(!Event::PushEnds.is_warning());
        assert!(Event::Error("x".into()).is_warning());
        assert_eq!(
            Event::Interrupted { time: 2.5 }.to_string(),
            "interrupted at t = 2.500 s"
        );
    }
}
