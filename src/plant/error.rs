//! Plant errors.

use std::path::PathBuf;

use thiserror::Error;

/// Errors of a plant: loading a model, binding its objects, stepping it.
#[derive(Debug, Error)]
pub enum PlantError {
    /// The MJCF file does not exist.
    #[error("MJCF file {path} not found")]
    FileNotFound {
        /// The path as given.
        path: PathBuf,
    },
    /// MuJoCo rejected the model.
    #[error("cannot load MJCF {path}: {message}")]
    Load {
        /// The path as given.
        path: PathBuf,
        /// MuJoCo's message.
        message: String,
    },
    /// A named object is missing.
    #[error("MJCF {path}: no {kind} named `{name}`")]
    MissingObject {
        /// The model file.
        path: PathBuf,
        /// Object kind (`body`, `joint`, `site`, `keyframe`).
        kind: &'static str,
        /// The expected name.
        name: String,
    },
    /// A joint has no motor actuator, or the wrong type.
    #[error("MJCF {path}: {message}")]
    BadObject {
        /// The model file.
        path: PathBuf,
        /// What is wrong, naming the object.
        message: String,
    },
    /// MuJoCo raised a warning (the simulation diverged or ran out of buffers).
    #[error("simulation diverged at t = {time:.4} s: MuJoCo warning {warning} (info {info})")]
    Diverged {
        /// Simulation time of the last good step (s).
        time: f64,
        /// MuJoCo's warning name, e.g. `mjWARN_BADQACC`.
        warning: &'static str,
        /// MuJoCo's extra information (e.g. the offending DOF).
        info: i32,
    },
    /// A command contains NaN or infinite values.
    #[error("invalid {what}: {detail}")]
    InvalidInput {
        /// Which input.
        what: &'static str,
        /// What is wrong.
        detail: String,
    },
}
