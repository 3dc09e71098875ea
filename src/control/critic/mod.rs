//! The RQL critic `Q(x̂_N, x_des,N, u_N)` (the paper's sections 3.2 and 4.1): a function of
//!
//! ```text
//! z = [x − x_des; Σᵢ fᵢ − m g]   (12 state errors, 3 net-force errors)
//! ```
//!
//! learned live by temporal differences on a replay buffer of the last M transitions
//! `(z_k, r_k, z_{k+1})`, with the TD target `r_k + γ Q(z_{k+1})` built from the weights
//! before the update. Three models ([`CriticModel`]):
//!
//! - `diagonal` (the paper's experiments, [`Diagonal`]): `Q = zᵀ diag(w) z`, refit exactly
//!   every tick by bounded least squares over the whole buffer.
//! - `full` ([`Factored`]): `Q = ẑᵀ (F + L Lᵀ) ẑ` with `L` lower triangular — every cross
//!   term between state and force errors, positive semi-definite by construction.
//! - `mlp` ([`Factored`]): `Q = ẑᵀ F ẑ + ‖Lᵀ ẑ + h(ẑ)‖²`, `h` a leaky-ReLU perceptron
//!   (hidden 100-50-10 by default, as in the authors' framework) — the full quadratic plus a
//!   learned nonlinear residual, non-negative by construction.
//!
//! `ẑ = S z` with `S = diag(√r_k)` scales each entry by the running cost's weight (1 where
//! that is 0), so that `‖ẑ‖²` is the running cost's own quadratic and every input is O(1);
//! `F = diag(floor)` in those coordinates (`I` with `floor_at_running_cost`, since
//! `Q ≥ r`). `full` and `mlp` are trained by Adam on a fixed budget of `batch` sampled
//! transitions per tick, so a tick costs the same whatever the buffer holds.
//!
//! The actor's QP stays convex with every model: `diagonal` and `full` are quadratics;
//! `mlp` enters as its Gauss-Newton model at the predicted terminal state (see
//! [`Factored::local_model`]), rebuilt at every SQP iteration.

mod adam;
mod box_qp;
mod diagonal;
mod factored;
mod network;
mod replay;
mod saved;
mod td_sums;

use serde::{Deserialize, Serialize};

pub use self::box_qp::bounded_quadratic_min;
pub use self::diagonal::Diagonal;
pub use self::factored::Factored;
pub use self::network::Network;
pub use self::saved::{CriticFileError, SavedCritic};
use super::mpc::TerminalModel;
pub use super::mpc::{z_vector, NZ};
use crate::model::srb::NX;
use crate::range::RangeError;

/// Which entries of `z` the critic uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Features {
    /// `[x − x_des; Σ f − m g]`, the paper's (15 entries).
    #[default]
    WithForce,
    /// `x − x_des` only, as in the authors' published code (12 entries; the force entries
    /// are zeroed).
    StateOnly,
}

impl Features {
    /// Number of active entries.
    pub fn len(self) -> usize {
        match self {
            Features::WithForce => NZ,
            Features::StateOnly => NX,
        }
    }

    /// Whether no entries are active (never).
    pub fn is_empty(self) -> bool {
        false
    }
}

/// The critic's function class.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CriticModel {
    /// `zᵀ diag(w) z`, refit by exact TD least squares every tick (the paper's).
    #[default]
    Diagonal,
    /// `ẑᵀ (F + L Lᵀ) ẑ`: a positive semi-definite quadratic with cross terms.
    Full,
    /// `ẑᵀ F ẑ + ‖Lᵀ ẑ + h(ẑ)‖²` with `h` a leaky-ReLU perceptron.
    Mlp,
}

impl CriticModel {
    /// The name used in scenario files.
    pub fn name(self) -> &'static str {
        match self {
            CriticModel::Diagonal => "diagonal",
            CriticModel::Full => "full",
            CriticModel::Mlp => "mlp",
        }
    }
}

/// Critic settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CriticSettings {
    /// Function class.
    pub model: CriticModel,
    /// Feature set.
    pub features: Features,
    /// Initial diagonal weights (15: state then force); unset = the running cost's weights
    /// times `initial_scale` (force weights: `P_u` times `initial_scale / 4`). Every model
    /// starts from this diagonal quadratic.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub initial_weights: Option<Vec<f64>>,
    /// Scale of the default initial weights.
    pub initial_scale: f64,
    /// Lower bound of every diagonal weight (≥ 0 keeps the actor convex; `diagonal` only).
    pub w_min: f64,
    /// Upper bound of every diagonal weight (`diagonal` only).
    pub w_max: f64,
    /// Unit-aware upper bounds: each diagonal weight at most this multiple of the running
    /// cost's weight on its feature (so each bound is in its feature's own units, m⁻², rad⁻²
    /// or N⁻²); replaces `w_max` where that weight is > 0 (`diagonal` only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub w_max_relative: Option<f64>,
    /// Floor the critic at the running cost (`Q ≥ r`, since `Q(z) = r(z) + γ Q(z′)` with
    /// `r, Q ≥ 0`): each diagonal weight on top of `w_min`, or `F = I` for `full`/`mlp`.
    pub floor_at_running_cost: bool,
    /// Regularisation λ toward the previous weights, per weight relative to its feature's
    /// energy `Σ φᵢ²` (dimensionless; `diagonal` only): the penalty is
    /// `(λ/2) Σᵢ Hᵢᵢ (wᵢ − w_prev,ᵢ)²`.
    pub lambda: f64,
    /// Replay buffer size M (transitions).
    pub buffer: usize,
    /// Discount γ of the TD target, in (0, 1].
    pub gamma: f64,
    /// Whether the critic learns; `false` freezes it at its initial weights (MPC with a
    /// fixed terminal cost: the baseline that isolates learning).
    pub learn: bool,
    /// Transitions in the buffer before the first update (100 = 3 s at δ = 0.03 s: fitting
    /// on the first second of standing, when every error is ~0, gave weights that
    /// destabilised the trot at N = 3 and N = 20).
    pub warmup: usize,
    /// Transitions per tick in the TD step of `full` and `mlp` (their fixed per-tick
    /// compute budget): one Adam step on a minibatch drawn uniformly from the buffer.
    pub batch: usize,
    /// Adam step size for `full` and `mlp` (in the scaled coordinates `ẑ`).
    pub learning_rate: f64,
    /// Hidden layer widths of the `mlp` (leaky ReLU, slope 0.01).
    pub hidden: Vec<usize>,
    /// Seed of the `mlp`'s initial weights and of every model's minibatch draws; unset =
    /// the scenario's `seed`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// Load the initial critic from this JSON file (written by `save`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub load: Option<std::path::PathBuf>,
    /// Save the final critic to this JSON file.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub save: Option<std::path::PathBuf>,
}

impl Default for CriticSettings {
    fn default() -> Self {
        Self {
            model: CriticModel::Diagonal,
            features: Features::WithForce,
            initial_weights: None,
            initial_scale: 10.0,
            w_min: 0.0,
            w_max: 1e6,
            w_max_relative: None,
            floor_at_running_cost: true,
            lambda: 1e-3,
            buffer: 500,
            gamma: 0.95,
            learn: true,
            warmup: 100,
            batch: 16,
            learning_rate: 1e-3,
            hidden: vec![100, 50, 10],
            seed: None,
            load: None,
            save: None,
        }
    }
}

impl CriticSettings {
    /// Checks ranges: the first value out of its range, as a [`RangeError`].
    pub fn check(&self) -> Result<(), RangeError> {
        if !(self.w_min >= 0.0 && self.w_max > self.w_min && self.w_max.is_finite()) {
            return Err(RangeError::new(
                "critic.w_min/w_max",
                "0 <= w_min < w_max, finite",
                format!("{} / {}", self.w_min, self.w_max),
            ));
        }
        if let Some(rel) = self.w_max_relative {
            if !(rel > 0.0 && rel.is_finite()) {
                return Err(RangeError::new(
                    "critic.w_max_relative",
                    "> 0, finite",
                    rel.to_string(),
                ));
            }
        }
        if !(self.lambda >= 0.0 && self.lambda.is_finite()) {
            return Err(RangeError::new(
                "critic.lambda",
                ">= 0",
                self.lambda.to_string(),
            ));
        }
        if !(2..=1_000_000).contains(&self.buffer) {
            return Err(RangeError::new(
                "critic.buffer",
                "[2, 1000000]",
                self.buffer.to_string(),
            ));
        }
        if !(self.gamma > 0.0 && self.gamma <= 1.0) {
            return Err(RangeError::new(
                "critic.gamma",
                "(0, 1]",
                self.gamma.to_string(),
            ));
        }
        if !(self.initial_scale >= 0.0 && self.initial_scale.is_finite()) {
            return Err(RangeError::new(
                "critic.initial_scale",
                ">= 0",
                self.initial_scale.to_string(),
            ));
        }
        if let Some(w) = &self.initial_weights {
            if w.len() != NZ || w.iter().any(|v| !v.is_finite() || *v < 0.0) {
                return Err(RangeError::new(
                    "critic.initial_weights",
                    "15 finite values >= 0",
                    format!("{w:?}"),
                ));
            }
        }
        if !(1..=4096).contains(&self.batch) {
            return Err(RangeError::new(
                "critic.batch",
                "[1, 4096]",
                self.batch.to_string(),
            ));
        }
        if !(self.learning_rate > 0.0 && self.learning_rate <= 1.0) {
            return Err(RangeError::new(
                "critic.learning_rate",
                "(0, 1]",
                self.learning_rate.to_string(),
            ));
        }
        if self.hidden.is_empty()
            || self.hidden.len() > 8
            || self.hidden.iter().any(|&h| !(1..=1024).contains(&h))
        {
            return Err(RangeError::new(
                "critic.hidden",
                "1 to 8 layer widths in [1, 1024]",
                format!("{:?}", self.hidden),
            ));
        }
        Ok(())
    }
}

/// `φ(z) = z ∘ z`, restricted to the active features (inactive entries are zero).
pub fn features(z: &[f64; NZ], set: Features) -> [f64; NZ] {
    std::array::from_fn(|k| if k < set.len() { z[k] * z[k] } else { 0.0 })
}

/// The critic's state after an update, for telemetry.
#[derive(Clone, Debug, PartialEq)]
pub struct CriticReport {
    /// Current diagonal weights (15; inactive ones are 0): `w` for `diagonal`; the diagonal
    /// of the terminal cost's Hessian/2 in `z` for `full`, and of the `mlp`'s Gauss-Newton
    /// model at the last predicted terminal state (at `z = 0` before the first plan).
    pub weights: [f64; NZ],
    /// RMS TD residual at the current weights: over the buffer (`diagonal`) or over this
    /// tick's minibatch before its step (`full`, `mlp`).
    pub td_residual: f64,
    /// Transitions in the buffer.
    pub buffer_fill: usize,
    /// Updates so far.
    pub updates: usize,
    /// The diagonal weights the critic started from.
    pub initial_weights: [f64; NZ],
    /// RMS TD residual at the initial weights, when the first update ran (NaN before it).
    pub td_residual_first: f64,
    /// How far the parameters moved from their start, `‖θ − θ₀‖ / ‖θ₀‖`.
    pub parameter_change: f64,
    /// The latest sample `z_k = [x_k − x_des,k; Σ f − m g]` observed, `f` the command that
    /// led to `x_k` (none before the first).
    pub latest: Option<[f64; NZ]>,
}

/// `‖θ − θ₀‖ / ‖θ₀‖` (the plain distance when `θ₀ = 0`).
pub fn relative_change(theta: &[f64], theta0: &[f64]) -> f64 {
    let d = theta
        .iter()
        .zip(theta0)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        .sqrt();
    let n = theta0.iter().map(|b| b * b).sum::<f64>().sqrt();
    if n > 0.0 {
        d / n
    } else {
        d
    }
}

/// A critic of any model (one per planner, so the variants' sizes do not matter).
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug)]
pub enum Critic {
    /// `diagonal`.
    Diagonal(Diagonal),
    /// `full` or `mlp`.
    Factored(Factored),
}

impl Critic {
    /// A critic of `settings.model` starting from the diagonal quadratic `w0`; `running`
    /// holds the running cost's weights on `z` (state weights, then `P_u / 4`), which set the
    /// floor and (for `full`/`mlp`) the input scaling.
    pub fn new(settings: CriticSettings, w0: [f64; NZ], running: [f64; NZ]) -> Self {
        match settings.model {
            CriticModel::Diagonal => Critic::Diagonal(Diagonal::new(settings, w0, running)),
            CriticModel::Full | CriticModel::Mlp => {
                let seed = settings.seed.unwrap_or(0);
                Critic::Factored(Factored::new(settings, w0, running, seed))
            }
        }
    }

    /// The settings.
    pub fn settings(&self) -> &CriticSettings {
        match self {
            Critic::Diagonal(c) => c.settings(),
            Critic::Factored(c) => c.settings(),
        }
    }

    /// Adds a sample `(z_k, r_k)`; it forms a transition with the previous sample.
    pub fn observe(&mut self, z: &[f64; NZ], cost: f64) {
        match self {
            Critic::Diagonal(c) => c.observe(z, cost),
            Critic::Factored(c) => c.observe(z, cost),
        }
    }

    /// One update (a no-op during warm-up and when frozen). Returns whether it ran.
    pub fn update(&mut self) -> bool {
        match self {
            Critic::Diagonal(c) => c.update(),
            Critic::Factored(c) => c.update(),
        }
    }

    /// Telemetry snapshot.
    pub fn report(&self) -> CriticReport {
        match self {
            Critic::Diagonal(c) => c.report(),
            Critic::Factored(c) => c.report(),
        }
    }

    /// The critic's parameters, for `save`.
    pub fn saved(&self) -> SavedCritic {
        match self {
            Critic::Diagonal(c) => SavedCritic::diagonal(c.weights()),
            Critic::Factored(c) => c.saved(),
        }
    }

    /// Replaces the parameters by `saved` (from `load`). The error names what does not fit.
    pub fn restore(&mut self, saved: &SavedCritic) -> Result<(), CriticFileError> {
        match self {
            Critic::Diagonal(c) => c.restore(saved),
            Critic::Factored(c) => c.restore(saved),
        }
    }

    /// The terminal-cost model the actor plans with, for the models that are not a fixed
    /// diagonal.
    pub fn terminal_model(&mut self) -> Option<&mut dyn TerminalModel> {
        match self {
            Critic::Diagonal(_) => None,
            Critic::Factored(c) => Some(c),
        }
    }
}
