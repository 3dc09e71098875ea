//! What the planner takes and gives: its input, its plan and outcome, its errors.

use super::*;

/// MPC errors: bad settings or inputs (never a solver failure, which is an outcome).
#[derive(Debug, Error)]
pub enum MpcError {
    /// A setting is out of range.
    #[error("controller setting {0}")]
    Setting(crate::range::RangeError),
    /// A critic file cannot be read, written or used.
    #[error("`controller.{field}` file {path}: {reason}")]
    CriticFile {
        /// `critic.load` or `critic.save`.
        field: &'static str,
        /// The file.
        path: String,
        /// What is wrong.
        reason: String,
    },
    /// An input contains NaN or infinity.
    #[error("MPC input `{what}` is not finite")]
    NonFinite {
        /// Which input, e.g. `x0` or `x_des[3]`.
        what: String,
    },
    /// The per-step inputs do not cover the horizon.
    #[error("MPC input `{what}` has {got} steps, the horizon is {horizon}")]
    Horizon {
        /// Which input.
        what: &'static str,
        /// Its length.
        got: usize,
        /// The horizon.
        horizon: usize,
    },
    /// The terminal quadratic is not symmetric positive semi-definite.
    #[error("terminal quadratic M is not symmetric positive semi-definite (largest asymmetry {asymmetry:e}, smallest eigenvalue {smallest:e})")]
    NotConvex {
        /// `max |M − Mᵀ|`.
        asymmetry: f64,
        /// The smallest eigenvalue.
        smallest: f64,
    },
    /// A terminal cost was given to a planner whose terminal is its critic.
    #[error("the terminal cost belongs to the RQL critic; set_terminal needs `controller.kind = \"mpc\"`")]
    TerminalOwned,
    /// The SRB inertia is singular.
    #[error("SRB inertia is not invertible")]
    SingularInertia,
    /// A QP set-up bug.
    #[error(transparent)]
    Qp(#[from] QpError),
}

/// One tick's inputs over the horizon (index i = 0..N−1 is the paper's step i+1).
#[derive(Clone, Copy, Debug)]
pub struct MpcInput<'a> {
    /// Current state `x_k`.
    pub x0: &'a State,
    /// Desired states `x_des(i)`.
    pub x_des: &'a [State],
    /// Levers `ϑ(i)`.
    pub levers: &'a [Levers],
    /// Contact schedule `C(i)`: true = stance.
    pub contacts: &'a [[bool; NLEGS]],
}

/// How the returned plan was obtained.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// The QP was solved.
    Optimal,
    /// The QP failed; the previous plan, shifted by one step, is returned.
    FallbackShifted,
    /// The QP failed with no previous plan; m g is split among the stance feet.
    FallbackStatic,
    /// No foot is in stance anywhere in the horizon: zero forces, ballistic prediction.
    #[default]
    NoStance,
}

/// A tick's result.
#[derive(Clone, Debug, Default)]
pub struct MpcOutput {
    /// Planned forces `u*(i)`, world frame; swing feet are exactly zero.
    pub forces: Vec<Forces>,
    /// Predicted states `x̂(i)`.
    pub states: Vec<State>,
    /// How the plan was obtained.
    pub outcome: Outcome,
    /// Status of the last QP solve.
    pub status: QpStatus,
    /// Interior-point iterations summed over SQP iterations.
    pub qp_iterations: u32,
    /// SQP iterations run.
    pub sqp_iterations: usize,
    /// Largest entry of each SQP step (states and forces).
    pub step_norms: Vec<f64>,
    /// Wall time of the whole tick (s).
    pub solve_time: f64,
}
