//! A critic's parameters as saved to and loaded from JSON (`critic.save` / `critic.load`).
//!
//! ```json
//! {"weights": [15 numbers]}                                   // diagonal
//! {"model": "full", "input_scale": [15], "l": [120]}          // full
//! {"model": "mlp", "input_scale": [15], "l": [120], "layers": [{"inputs": 15,
//!   "outputs": 100, "weights": [...], "bias": [...]}, ...]}    // mlp
//! ```
//!
//! `l` is the lower triangle of `L`, row by row; a layer's weights are row-major
//! (`outputs × inputs`). Only parameters are saved, not the optimiser's moments or the
//! replay buffer: a load is a warm start.

use serde::{Deserialize, Serialize};

use super::{CriticModel, NZ};

/// Entries of the lower triangle of an `NZ × NZ` matrix.
pub const TRIANGLE: usize = NZ * (NZ + 1) / 2;

/// One dense layer.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SavedLayer {
    /// Input width.
    pub inputs: usize,
    /// Output width.
    pub outputs: usize,
    /// `outputs × inputs`, row-major.
    pub weights: Vec<f64>,
    /// `outputs`.
    pub bias: Vec<f64>,
}

/// Saved parameters of any model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SavedCritic {
    /// The model (absent = `diagonal`, the format before models existed).
    #[serde(default)]
    pub model: CriticModel,
    /// `diagonal`: the 15 weights (12 state, 3 force).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub weights: Vec<f64>,
    /// `full`/`mlp`: the input scaling `S` the parameters were learned in.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub input_scale: Vec<f64>,
    /// `full`/`mlp`: the lower triangle of `L`, row by row.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub l: Vec<f64>,
    /// `mlp`: the layers of `h`, input first.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub layers: Vec<SavedLayer>,
}

impl SavedCritic {
    /// A diagonal critic's file.
    pub fn diagonal(w: &[f64; NZ]) -> Self {
        Self {
            model: CriticModel::Diagonal,
            weights: w.to_vec(),
            input_scale: Vec::new(),
            l: Vec::new(),
            layers: Vec::new(),
        }
    }

    /// Reads and parses `path`.
    pub fn read(path: &std::path::Path) -> Result<Self, CriticFileError> {
        let text = std::fs::read_to_string(path)?;
        Ok(serde_json::from_str(&text)?)
    }

    /// Writes `self` to `path` as pretty JSON.
    pub fn write(&self, path: &std::path::Path) -> Result<(), CriticFileError> {
        let text = serde_json::to_string_pretty(self)?;
        Ok(std::fs::write(path, text + "\n")?)
    }

    /// Checks that the file holds a `model` critic.
    pub fn expect_model(&self, model: CriticModel) -> Result<(), CriticFileError> {
        if self.model == model {
            Ok(())
        } else {
            Err(CriticFileError::Content(format!(
                "it holds a `{}` critic, but `controller.critic.model` = \"{}\"",
                self.model.name(),
                model.name()
            )))
        }
    }

    /// The 15 diagonal weights, checked.
    pub fn diagonal_weights(&self) -> Result<[f64; NZ], CriticFileError> {
        self.expect_model(CriticModel::Diagonal)?;
        if self.weights.len() != NZ || self.weights.iter().any(|w| !w.is_finite() || *w < 0.0) {
            return Err(CriticFileError::Content(format!(
                "{} weights (need 15 finite values >= 0)",
                self.weights.len()
            )));
        }
        Ok(std::array::from_fn(|k| self.weights[k]))
    }
}

/// Why a critic file cannot be read, written or used.
#[derive(Debug, thiserror::Error)]
pub enum CriticFileError {
    /// The file cannot be read or written.
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// It is not a critic file.
    #[error("{0}")]
    Json(#[from] serde_json::Error),
    /// It holds a critic this controller cannot use.
    #[error("{0}")]
    Content(String),
}
