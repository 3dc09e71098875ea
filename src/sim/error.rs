//! The errors that stop a run.

use thiserror::Error;

use crate::control::mpc::MpcError;
use crate::locomotion::gait::GaitError;
use crate::plant::PlantError;
use crate::telemetry::TelemetryError;

/// Errors that stop a run (a fall or a divergence is a result, not an error).
#[derive(Debug, Error)]
pub enum RunError {
    /// The plant could not be built or stepped.
    #[error(transparent)]
    Plant(#[from] PlantError),
    /// The planner rejected its settings or inputs.
    #[error(transparent)]
    Controller(#[from] MpcError),
    /// The gait is invalid.
    #[error(transparent)]
    Gait(#[from] GaitError),
    /// The timing does not fit together.
    #[error("{0}")]
    Timing(String),
    /// A sink could not write its output.
    #[error(transparent)]
    Telemetry(#[from] TelemetryError),
    /// A request the run cannot follow (joint torques on a plant without joints).
    #[error("{0}")]
    Mode(String),
    /// Stopped on request before a measurement finished (`quadlab bench`).
    #[error("interrupted")]
    Interrupted,
}
