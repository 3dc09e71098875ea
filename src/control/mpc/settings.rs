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

/// The ranges of the scalar settings, declared once: [`MpcSettings::validate`] checks them
/// and the scenario's key declarations (`scenario::keys`) print them.
pub mod ranges {
    use crate::range::{Bounds, End};
    /// `delta` (s).
    pub const DELTA: Bounds = Bounds::new(0.0, 1.0, End::Open, End::Closed);
    /// `mu`.
    pub const MU: Bounds = Bounds::new(0.0, f64::INFINITY, End::Open, End::Open);
    /// `f_max` (N).
    pub const F_MAX: Bounds = Bounds::new(0.0, f64::INFINITY, End::Open, End::Open);
    /// `gamma`.
    pub const GAMMA: Bounds = Bounds::new(0.0, 1.0, End::Open, End::Closed);
    /// `sqp_tolerance`.
    pub const SQP_TOLERANCE: Bounds = Bounds::new(0.0, f64::INFINITY, End::Open, End::Open);
    /// `qp_tolerance`.
    pub const QP_TOLERANCE: Bounds = Bounds::new(0.0, 1.0, End::Open, End::Open);
    /// `qp_barrier_per_step`.
    pub const QP_BARRIER_PER_STEP: Bounds = Bounds::new(0.0, 0.01, End::Closed, End::Closed);
    /// `latency_s` (s).
    pub const LATENCY_S: Bounds = Bounds::new(0.0, 1.0, End::Closed, End::Closed);
    /// `horizon`: `1..=MAX_HORIZON` steps.
    pub const HORIZON: (u64, u64) = (1, super::MAX_HORIZON as u64);
    /// `sqp_iterations`.
    pub const SQP_ITERATIONS: (u64, u64) = (1, 100);
    /// `qp_max_iterations`.
    pub const QP_MAX_ITERATIONS: (u64, u64) = (1, 10_000);
}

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

impl MpcSettings {
    /// Checks ranges; the error names the field and the allowed range.
    pub fn validate(&self) -> Result<(), MpcError> {
        self.check_ranges()
            .and_then(|()| self.check_solver())
            .map_err(MpcError::Setting)
    }

    /// Each scalar setting inside its declared range ([`ranges`]) and the weights finite and
    /// non-negative: the first outside.
    fn check_ranges(&self) -> Result<(), RangeError> {
        use ranges::*;
        for (field, (min, max), v) in [
            ("horizon", HORIZON, self.horizon as u64),
            ("sqp_iterations", SQP_ITERATIONS, self.sqp_iterations as u64),
            (
                "qp_max_iterations",
                QP_MAX_ITERATIONS,
                self.qp_max_iterations as u64,
            ),
        ] {
            if !(min..=max).contains(&v) {
                return Err(RangeError::new(field, format!("{min}..={max}"), v));
            }
        }
        for (field, bounds, unit, v) in [
            ("delta", DELTA, "s", self.delta),
            ("mu", MU, "—", self.mu),
            ("f_max", F_MAX, "N", self.f_max),
            ("gamma", GAMMA, "—", self.gamma),
            ("sqp_tolerance", SQP_TOLERANCE, "—", self.sqp_tolerance),
            ("qp_tolerance", QP_TOLERANCE, "—", self.qp_tolerance),
            (
                "qp_barrier_per_step",
                QP_BARRIER_PER_STEP,
                "—",
                self.qp_barrier_per_step,
            ),
            ("latency_s", LATENCY_S, "s", self.latency_s),
        ] {
            bounds.check(field, unit, v)?;
        }
        let finite_non_negative = |w: &[f64]| w.iter().all(|w| *w >= 0.0 && w.is_finite());
        if !finite_non_negative(&self.state_weights) {
            let v = format!("{:?}", self.state_weights);
            return Err(RangeError::new("state_weights", "finite, >= 0", v));
        }
        if !finite_non_negative(&self.force_weights) {
            let v = format!("{:?}", self.force_weights);
            return Err(RangeError::new("force_weights", "finite, >= 0", v));
        }
        Ok(())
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
