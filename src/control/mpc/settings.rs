//! MPC settings and their validation.

use serde::{Deserialize, Serialize};

use super::MpcError;
use crate::model::srb::NX;
use crate::range::RangeError;

/// Which friction constraint bounds the tangential forces.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FrictionModel {
    /// `|f_x| ≤ μ f_z`, `|f_y| ≤ μ f_z` (the paper's).
    #[default]
    Pyramid,
    /// `‖(f_x, f_y)‖ ≤ μ f_z`, a second-order cone.
    Cone,
}

/// The longest horizon accepted.
pub const MAX_HORIZON: usize = 200;

/// Which solver solves each SQP iteration's QP (the same QP either way).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum QpMethod {
    /// `riccati` with the friction pyramid, `clarabel` with the cone.
    #[default]
    Auto,
    /// The structure-exploiting interior point (`control::riccati`); pyramid only. A tick
    /// it does not solve is solved again by Clarabel.
    Riccati,
    /// Clarabel on the sparse formulation (states and stance forces as variables).
    Clarabel,
}

/// MPC settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MpcSettings {
    /// Prediction horizon `N` (steps), at least 1.
    pub horizon: usize,
    /// Prediction step `δ` (s).
    pub delta: f64,
    /// Friction coefficient `μ` assumed by the planner (default 0.3, the paper's).
    pub mu: f64,
    /// Normal force bound `f_max` per foot (N).
    pub f_max: f64,
    /// Discount `γ` of the running costs, in (0, 1].
    pub gamma: f64,
    /// Friction pyramid or cone.
    pub friction: FrictionModel,
    /// `diag(P_x)` in state order `[p, Θ, v, ω_B]`.
    pub state_weights: [f64; NX],
    /// `diag(P_u)` per foot `(f_x, f_y, f_z)`.
    pub force_weights: [f64; 3],
    /// SQP iterations per tick (1 = real-time iteration).
    pub sqp_iterations: usize,
    /// SQP stops early when the step's largest entry is below this.
    pub sqp_tolerance: f64,
    /// Interior-point iteration limit of each QP.
    pub qp_max_iterations: u32,
    /// QP tolerance.
    pub qp_tolerance: f64,
    /// Log-barrier weight `τ` on the force constraints. With `τ > 0` the Riccati solver
    /// returns the point of its central path where every constraint's slack × multiplier is
    /// `τ`: the minimiser of the cost `− τ Σ log(slack)`, which keeps the forces strictly
    /// inside the friction pyramid and the force bound. `Some(0)` solves the QP exactly.
    /// Unset (the default): `qp_barrier_per_step × horizon` when the Riccati solver plans,
    /// else 0 ([`MpcSettings::barrier`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub qp_barrier: Option<f64>,
    /// The default barrier's weight per horizon step, `c` in `τ = c N` (default 5e-4: chosen
    /// on the design seeds by `studies/qp_barrier_scaled.toml`). Without a barrier the QP's
    /// solution is not unique to its tolerance: the force weights (1e-6) leave the feet's
    /// internal forces almost free, and the interior point's path picks them.
    pub qp_barrier_per_step: f64,
    /// QP solver: `auto` (default), `riccati` or `clarabel`.
    pub solver: QpMethod,
    /// The actuation delay the controller compensates (s): it plans from the state its SRB
    /// model predicts that far ahead under the forces already sent (`control::delay`), and
    /// the leg stack acts on that prediction (`sim::lookahead`). Default 0.
    pub latency_s: f64,
}

impl Default for MpcSettings {
    fn default() -> Self {
        Self {
            horizon: 10,
            delta: 0.03,
            mu: 0.3,
            // The paper's code bounded forces at 150 N; 200 N is below the ~215 N of vertical
            // foot force at which the A1's knee meets its 33.5 N·m limit at the stand pose,
            // and survives 300 N forward pushes that 150 N does not
            // (docs/results/f_max_design.md).
            f_max: 200.0,
            gamma: 1.0,
            friction: FrictionModel::Pyramid,
            // p: x, y, z; Θ: roll, pitch, yaw; v; ω_B.
            state_weights: [
                100.0, 100.0, 500.0, 25.0, 25.0, 50.0, 1.0, 1.0, 2.0, 0.5, 0.5, 1.0,
            ],
            force_weights: [1e-6, 1e-6, 1e-6],
            sqp_iterations: 1,
            sqp_tolerance: 1e-4,
            qp_max_iterations: 50,
            qp_tolerance: 1e-6,
            qp_barrier: None,
            qp_barrier_per_step: 5e-4,
            solver: QpMethod::default(),
            latency_s: 0.0,
        }
    }
}

/// The first row `(field, in range, range, value)` out of its range, as a [`RangeError`].
fn first_outside<const N: usize>(rows: [(&str, bool, &str, String); N]) -> Result<(), RangeError> {
    match rows.into_iter().find(|(_, ok, ..)| !ok) {
        Some((field, _, range, value)) => Err(RangeError::new(field, range, value)),
        None => Ok(()),
    }
}

impl MpcSettings {
    /// Checks ranges; the error names the field and the allowed range.
    pub fn validate(&self) -> Result<(), MpcError> {
        self.check_ranges()
            .and_then(|()| self.check_solver_ranges())
            .and_then(|()| self.check_solver())
            .map_err(MpcError::Setting)
    }

    /// Each setting of the problem inside its range: the first outside it.
    fn check_ranges(&self) -> Result<(), RangeError> {
        let finite_non_negative = |w: &[f64]| w.iter().all(|w| *w >= 0.0 && w.is_finite());
        let rows: [(&str, bool, &str, String); 7] = [
            (
                "horizon",
                (1..=MAX_HORIZON).contains(&self.horizon),
                "1..=200",
                self.horizon.to_string(),
            ),
            (
                "delta",
                self.delta > 0.0 && self.delta <= 1.0,
                "(0, 1] s",
                self.delta.to_string(),
            ),
            (
                "mu",
                self.mu > 0.0 && self.mu.is_finite(),
                "> 0",
                self.mu.to_string(),
            ),
            (
                "f_max",
                self.f_max > 0.0 && self.f_max.is_finite(),
                "> 0 N",
                self.f_max.to_string(),
            ),
            (
                "gamma",
                self.gamma > 0.0 && self.gamma <= 1.0,
                "(0, 1]",
                self.gamma.to_string(),
            ),
            (
                "state_weights",
                finite_non_negative(&self.state_weights),
                "finite, >= 0",
                format!("{:?}", self.state_weights),
            ),
            (
                "force_weights",
                finite_non_negative(&self.force_weights),
                "finite, >= 0",
                format!("{:?}", self.force_weights),
            ),
        ];
        first_outside(rows)
    }

    /// Each setting of the solvers inside its range: the first outside it.
    fn check_solver_ranges(&self) -> Result<(), RangeError> {
        let rows: [(&str, bool, &str, String); 6] = [
            (
                "sqp_iterations",
                (1..=100).contains(&self.sqp_iterations),
                "1..=100",
                self.sqp_iterations.to_string(),
            ),
            (
                "sqp_tolerance",
                self.sqp_tolerance > 0.0 && self.sqp_tolerance.is_finite(),
                "> 0, finite",
                self.sqp_tolerance.to_string(),
            ),
            (
                "qp_max_iterations",
                (1..=10_000).contains(&self.qp_max_iterations),
                "1..=10000",
                self.qp_max_iterations.to_string(),
            ),
            (
                "qp_tolerance",
                self.qp_tolerance > 0.0 && self.qp_tolerance < 1.0,
                "(0, 1)",
                self.qp_tolerance.to_string(),
            ),
            (
                "qp_barrier_per_step",
                (0.0..=0.01).contains(&self.qp_barrier_per_step),
                "[0, 0.01]",
                self.qp_barrier_per_step.to_string(),
            ),
            (
                "latency_s",
                self.latency_s >= 0.0 && self.latency_s <= 1.0,
                "[0, 1] s",
                self.latency_s.to_string(),
            ),
        ];
        first_outside(rows)
    }

    /// The barrier and the solver agree with the friction model.
    fn check_solver(&self) -> Result<(), RangeError> {
        if let Some(tau) = self.qp_barrier {
            if !(0.0..=1.0).contains(&tau) {
                return Err(RangeError::new("qp_barrier", "[0, 1]", tau.to_string()));
            }
            if tau > 0.0 && !self.uses_riccati() {
                return Err(RangeError::new(
                    "qp_barrier",
                    "0 unless the Riccati solver plans (friction = \"pyramid\", solver \"auto\" or \"riccati\")",
                    tau.to_string(),
                ));
            }
        }
        if self.solver == QpMethod::Riccati && self.friction == FrictionModel::Cone {
            return Err(RangeError::new(
                "solver",
                "\"clarabel\" or \"auto\" with friction = \"cone\" (riccati knows only the pyramid)",
                "\"riccati\"",
            ));
        }
        Ok(())
    }

    /// The barrier weight `τ` each QP is solved with: `qp_barrier` when set, else
    /// `qp_barrier_per_step × horizon` when the Riccati solver plans, else 0 (Clarabel solves
    /// the exact QP).
    pub fn barrier(&self) -> f64 {
        match self.qp_barrier {
            Some(tau) => tau,
            None if self.uses_riccati() => self.qp_barrier_per_step * self.horizon as f64,
            None => 0.0,
        }
    }

    /// Whether the Riccati solver is used (else Clarabel).
    pub fn uses_riccati(&self) -> bool {
        match self.solver {
            QpMethod::Auto => self.friction == FrictionModel::Pyramid,
            QpMethod::Riccati => true,
            QpMethod::Clarabel => false,
        }
    }
}
