//! A structure-exploiting interior-point solver for the MPC's optimal-control QP.
//!
//! ```text
//! min  Σᵢ ½ xᵢᵀ Qᵢ xᵢ + qᵢᵀ xᵢ + ½ uᵢᵀ Rᵢ uᵢ + rᵢᵀ uᵢ
//! s.t. xᵢ = Aᵢ xᵢ₋₁ + Bᵢ uᵢ + cᵢ   (x₋₁ = 0: the initial state is folded into c₀)
//!      D uᵢ ≤ d per stance foot     (friction pyramid |f_x|, |f_y| ≤ μ f_z and f_z ≤ f_max)
//! ```
//!
//! The iterates keep the dynamics exactly, so a primal-dual (Mehrotra predictor-corrector)
//! Newton step is an unconstrained LQ problem in `Δu` with the stage Hessians
//! `R̃ᵢ = Rᵢ + Dᵀ (Λ S⁻¹) D`. That LQ problem is solved by a Riccati recursion in O(N) with
//! fixed-size 12 × 12 blocks:
//!
//! ```text
//! P_{N−1} = Q_{N−1};  H_uu = R̃ᵢ + Bᵢᵀ Pᵢ Bᵢ,  H_ux = Bᵢᵀ Pᵢ Aᵢ,  Kᵢ = −H_uu⁻¹ H_ux,
//! Pᵢ₋₁ = Qᵢ₋₁ + Aᵢᵀ Pᵢ Aᵢ + Kᵢᵀ H_ux;   kᵢ = −H_uu⁻¹ (ρᵢ + Bᵢᵀ pᵢ),  pᵢ₋₁ = Aᵢᵀ pᵢ + Kᵢᵀ (ρᵢ + Bᵢᵀ pᵢ)
//! ```
//!
//! where `ρ` carries the whole reduced gradient on the forces. The predictor and the
//! corrector share one factorisation. It solves the same QP as the sparse Clarabel
//! formulation (a test compares both to 1e-6 N); it knows only the pyramid, and it reports
//! non-convergence as a status, like Clarabel, so the caller can fall back.
//!
//! Swing feet are not variables: only the stance entries of `Bᵢ`, `Rᵢ`, `Sᵢ` and `rᵢ` are
//! read, and swing forces come back exactly zero.

use nalgebra::SMatrix;

use crate::model::srb::{Forces, State, NLEGS, NU, NX};

type Mat = SMatrix<f64, NX, NX>;
type MatXU = SMatrix<f64, NX, NU>;
type MatUU = SMatrix<f64, NU, NU>;

/// Constraint rows per stance foot: `f_x − μ f_z`, `−f_x − μ f_z`, `f_y − μ f_z`,
/// `−f_y − μ f_z` (all ≤ 0) and `f_z ≤ f_max`.
pub const ROWS_PER_FOOT: usize = 5;

/// One stage of the problem (step i of the horizon).
#[derive(Clone, Debug)]
pub struct Stage {
    /// `Aᵢ` (unused for i = 0).
    pub a: Mat,
    /// `Bᵢ` (swing columns are not read).
    pub b: MatXU,
    /// `cᵢ`.
    pub c: State,
    /// `Qᵢ` (symmetric, positive semi-definite).
    pub q: Mat,
    /// `qᵢ`.
    pub q_lin: State,
    /// `Rᵢ` (symmetric, positive definite on the stance entries; the rest is not read).
    pub r: MatUU,
    /// `Sᵢ`: the cost's cross term `xᵢᵀ Sᵢ uᵢ` (zero but for a terminal quadratic; swing
    /// columns are not read).
    pub s: MatXU,
    /// `rᵢ` (swing entries are not read).
    pub r_lin: Forces,
    /// Which feet carry force.
    pub stance: [bool; NLEGS],
}

impl Default for Stage {
    fn default() -> Self {
        Self {
            a: Mat::zeros(),
            b: MatXU::zeros(),
            c: State::zeros(),
            q: Mat::zeros(),
            q_lin: State::zeros(),
            r: MatUU::identity(),
            s: MatXU::zeros(),
            r_lin: Forces::zeros(),
            stance: [false; NLEGS],
        }
    }
}

/// Solver settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RiccatiSettings {
    /// Friction coefficient of the pyramid.
    pub mu: f64,
    /// Normal force bound (N).
    pub f_max: f64,
    /// Iteration limit.
    pub max_iterations: u32,
    /// Tolerance on the residuals and the mean complementarity (relative to their scale).
    pub tolerance: f64,
    /// Log-barrier weight `τ ≥ 0`: with `τ > 0` the solve ends on the central path at `τ`
    /// (every slack × multiplier within 10 % of `τ`), the minimiser of the cost minus
    /// `τ Σ log(slack)`; 0 solves the QP itself.
    pub barrier: f64,
}

/// How a solve ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RiccatiStatus {
    /// Converged to tolerance.
    Solved,
    /// Iteration limit reached.
    MaxIterations,
    /// A Newton system was not positive definite, or a value was not finite.
    NumericalError,
}

/// The result of a solve: the status and the iterations taken; the solution is read with
/// [`RiccatiSolver::forces`] and [`RiccatiSolver::states`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RiccatiOutcome {
    /// How it ended.
    pub status: RiccatiStatus,
    /// Interior-point iterations.
    pub iterations: u32,
}

/// Plain arrays, row-major: a state-sized vector (`NX`) and a stage's compact force vector
/// (its first `nu` of `NU` entries), and the matrices between them, named rows × columns.
/// The inner loops run on the stage's actual sizes (`nu` stance-force entries, the nonzero
/// rows of `B`, the nonzeros of `A − I`), which nalgebra's fixed products cannot skip.
type XVec = [f64; NX];
type UVec = [f64; NU];
type XbyX = [[f64; NX]; NX];
type XbyU = [[f64; NU]; NX];
type UbyX = [[f64; NX]; NU];
type UbyU = [[f64; NU]; NU];
/// A zero compact force vector (12 long; the kernels' const generic `NU` is the stage's
/// own count of stance-force entries, which uses the first `NU`).
const ZERO_U: UVec = [0.0; NU];

/// Maximal constraint rows of one stage.
const MAX_ROWS: usize = ROWS_PER_FOOT * NLEGS;

/// The solver; its workspaces are sized at the first solve of a horizon and reused, so
/// later solves do not allocate.
#[derive(Debug, Default)]
pub struct RiccatiSolver {
    compact: Vec<Compact>,
    u: Vec<UVec>,
    x: Vec<State>,
    rows: Vec<Rows>,
    du: Vec<UVec>,
    drows: Vec<Rows>,
    affine: Vec<Rows>,
    rho: Vec<UVec>,
    rd: Vec<UVec>,
    /// `D u + s − d` per row at the current iterate.
    rp: Vec<[f64; MAX_ROWS]>,
    factors: Vec<Factor>,
    forces: Vec<Forces>,
}

/// `D f` for one foot force `f`.
fn d_times(f: &[f64], mu: f64) -> [f64; ROWS_PER_FOOT] {
    let t = mu * f[2];
    [f[0] - t, -f[0] - t, f[1] - t, -f[1] - t, f[2]]
}

/// `Dᵀ v` for one foot.
fn dt_times(v: &[f64], mu: f64) -> [f64; 3] {
    [
        v[0] - v[1],
        v[2] - v[3],
        -mu * (v[0] + v[1] + v[2] + v[3]) + v[4],
    ]
}

/// The right-hand sides `d` of the foot rows.
fn d_bounds(f_max: f64) -> [f64; ROWS_PER_FOOT] {
    [0.0, 0.0, 0.0, 0.0, f_max]
}

/// Rows of compact foot `f` (entries `3f..3f+3`): `5f..5f+5`.
fn foot_rows(f: usize) -> std::ops::Range<usize> {
    ROWS_PER_FOOT * f..ROWS_PER_FOOT * (f + 1)
}

impl RiccatiSolver {
    /// The forces of the last solve (swing feet exactly zero).
    pub fn forces(&self) -> &[Forces] {
        &self.forces
    }

    /// The states of the last solve (`xᵢ` at the end of step i).
    pub fn states(&self) -> &[State] {
        &self.x
    }

    fn resize(&mut self, n: usize) {
        self.compact.resize_with(n, Compact::default);
        self.u.resize(n, ZERO_U);
        self.x.resize(n, State::zeros());
        self.rows.resize(n, Rows::default());
        self.du.resize(n, ZERO_U);
        self.drows.resize(n, Rows::default());
        self.affine.resize(n, Rows::default());
        self.rho.resize(n, ZERO_U);
        self.rd.resize(n, ZERO_U);
        self.rp.resize(n, [0.0; MAX_ROWS]);
        self.factors.resize(n, Factor::default());
        self.forces.resize(n, Forces::zeros());
    }

    /// Solves from the start guess `u_start` (infeasible starts are fine).
    pub fn solve(
        &mut self,
        stages: &[Stage],
        u_start: &[Forces],
        settings: &RiccatiSettings,
    ) -> RiccatiOutcome {
        self.resize(stages.len());
        let (mu, d) = (settings.mu, d_bounds(settings.f_max));
        let m = self.start(stages, u_start, settings, &d);
        let mut status = RiccatiStatus::MaxIterations;
        let mut iterations = 0;
        for _ in 0..settings.max_iterations {
            self.rollout(stages);
            let (gap, verdict) = self.check(stages, settings, &d, m);
            if let Some(verdict) = verdict {
                status = verdict;
                break;
            }
            iterations += 1;
            if !self.factor(stages, mu) {
                status = RiccatiStatus::NumericalError;
                break;
            }
            self.newton_step(mu, settings.barrier, gap, m);
        }
        if status != RiccatiStatus::Solved {
            self.rollout(stages);
        }
        for i in 0..stages.len() {
            let c = &self.compact[i];
            self.forces[i].as_mut_slice().fill(0.0);
            for j in 0..c.nu {
                self.forces[i][c.cols[j]] = self.u[i][j];
            }
        }
        RiccatiOutcome { status, iterations }
    }

    /// The start: each stage's compact columns, its forces from `u_start` and strictly
    /// interior slacks and multipliers; returns the number of inequality rows `m`.
    fn start(
        &mut self,
        stages: &[Stage],
        u_start: &[Forces],
        settings: &RiccatiSettings,
        d: &[f64; ROWS_PER_FOOT],
    ) -> usize {
        let start_complementarity = if settings.barrier > 0.0 {
            settings.barrier.min(1.0)
        } else {
            1.0
        };
        let mut m = 0usize;
        for (i, stage) in stages.iter().enumerate() {
            self.compact[i].build(stage);
            let c = &self.compact[i];
            for j in 0..c.nu {
                self.u[i][j] = u_start[i][c.cols[j]];
            }
            for f in 0..c.nu / 3 {
                m += ROWS_PER_FOOT;
                let df = d_times(&self.u[i][3 * f..3 * f + 3], settings.mu);
                for (j, row) in foot_rows(f).enumerate() {
                    // A strictly interior slack and unit complementarity `s λ = 1` (this
                    // start took 13 % fewer iterations than λ = 1 on the test problems).
                    // With a barrier the start's complementarity is its target τ (27 % fewer
                    // iterations than 1 on the randomised trot at N = 10, τ = 0.01).
                    let s0 = (d[j] - df[j]).max(1.0);
                    self.rows[i].s[row] = s0;
                    self.rows[i].lambda[row] = start_complementarity / s0;
                }
            }
        }
        m
    }

    /// One interior-point step from the factored KKT system: Mehrotra's predictor and
    /// corrector (plain Newton centring on `s λ = τ` near the barrier `tau`'s point of the
    /// central path), then the step to 0.99 of the boundary.
    fn newton_step(&mut self, mu: f64, tau: f64, gap: f64, m: usize) {
        let n = self.compact.len();
        if tau > 0.0 && gap < 10.0 * tau {
            // Near the barrier's point of the central path: plain Newton centring on
            // `s λ = τ` (no predictor), which converges quadratically there.
            self.affine.iter_mut().for_each(|r| *r = Rows::default());
            let affine = std::mem::take(&mut self.affine);
            self.direction(mu, Some((&affine, tau)));
            self.affine = affine;
        } else {
            // Predictor: the affine-scaling direction (target complementarity 0).
            self.direction(mu, None);
            let alpha_aff = self.step_to_boundary(1.0);
            let mut mu_aff = 0.0;
            for i in 0..n {
                let (r, dr) = (&self.rows[i], &self.drows[i]);
                for j in 0..ROWS_PER_FOOT * self.compact[i].nu / 3 {
                    mu_aff +=
                        (r.s[j] + alpha_aff * dr.s[j]) * (r.lambda[j] + alpha_aff * dr.lambda[j]);
                }
            }
            let sigma = if m > 0 {
                (mu_aff / m as f64 / gap).clamp(0.0, 1.0).powi(3)
            } else {
                0.0
            };
            // Corrector: centring plus the second-order term of the predictor.
            let mut affine = std::mem::take(&mut self.affine);
            affine.copy_from_slice(&self.drows);
            self.direction(mu, Some((&affine, (sigma * gap).max(tau))));
            self.affine = affine;
        }
        let alpha = self.step_to_boundary(0.99);
        for i in 0..n {
            let nu = self.compact[i].nu;
            for j in 0..nu {
                self.u[i][j] += alpha * self.du[i][j];
            }
            for j in 0..ROWS_PER_FOOT * nu / 3 {
                self.rows[i].s[j] += alpha * self.drows[i].s[j];
                self.rows[i].lambda[j] += alpha * self.drows[i].lambda[j];
            }
        }
    }

    /// `xᵢ` from the forces, exactly on the dynamics.
    fn rollout(&mut self, stages: &[Stage]) {
        let mut x: XVec = [0.0; NX];
        for (i, st) in stages.iter().enumerate() {
            let c = &self.compact[i];
            let ax = if i == 0 { [0.0; NX] } else { c.a_times(&x) };
            let bu = c.b_times(&self.u[i]);
            for r in 0..NX {
                x[r] = ax[r] + bu[r] + st.c[r];
            }
            self.x[i] = State::from(x);
        }
    }

    /// Riccati factorisation with `R̃ = R + Dᵀ Λ S⁻¹ D`; false if not positive definite.
    fn factor(&mut self, stages: &[Stage], mu: f64) -> bool {
        let n = stages.len();
        let mut p: XbyX = [[0.0; NX]; NX];
        for (r, row) in p.iter_mut().enumerate() {
            for (c, v) in row.iter_mut().enumerate() {
                *v = stages[n - 1].q[(r, c)];
            }
        }
        for i in (0..n).rev() {
            let c = &self.compact[i];
            let q_prev = (i > 0).then(|| (&stages[i - 1].q, self.compact[i - 1].q_diag.as_ref()));
            let (rows, f) = (&self.rows[i], &mut self.factors[i]);
            // The stage's size is a compile-time constant in each arm, so its loops unroll.
            let ok = by_nu!(c.nu, factor_stage(&mut p, c, rows, f, q_prev, mu));
            if !ok {
                return false;
            }
        }
        true
    }

    /// One Newton direction into `du`, `drows`. Without `corrector` the affine direction
    /// (complementarity target 0); with `(affine, target)` the centred, corrected one.
    fn direction(&mut self, mu: f64, corrector: Option<(&[Rows], f64)>) {
        let n = self.compact.len();
        // rc = s∘λ (+ Δs_aff∘Δλ_aff − σμ); rp = D u + s − d (kept by the residual check);
        // ρ = rd − Dᵀ S⁻¹ (rc − Λ rp).
        let rc = |i: usize, row: usize, r: &Rows| {
            let mut v = r.s[row] * r.lambda[row];
            if let Some((aff, target)) = corrector {
                v += aff[i].s[row] * aff[i].lambda[row] - target;
            }
            v
        };
        for i in 0..n {
            let nu = self.compact[i].nu;
            let mut rho = self.rd[i];
            let r = &self.rows[i];
            for f in 0..nu / 3 {
                let mut v = [0.0; ROWS_PER_FOOT];
                for (j, row) in foot_rows(f).enumerate() {
                    let rp = self.rp[i][row];
                    v[j] = (rc(i, row, r) - r.lambda[row] * rp) / r.s[row];
                }
                let dv = dt_times(&v, mu);
                for k in 0..3 {
                    rho[3 * f + k] -= dv[k];
                }
            }
            self.rho[i] = rho;
        }
        // Backward: k_i and p; forward: Δu, Δx.
        let mut p: XVec = [0.0; NX];
        for i in (0..n).rev() {
            let (c, f) = (&self.compact[i], &self.factors[i]);
            self.du[i] = by_nu!(c.nu, back_stage(c, f, &self.rho[i], &mut p, i == 0));
        }
        let mut dx: XVec = [0.0; NX];
        for i in 0..n {
            let (c, f) = (&self.compact[i], &self.factors[i]);
            by_nu!(c.nu, forward_stage(c, f, &mut self.du[i], &mut dx, i == 0));
            // Δs = −rp − D Δu;  Δλ = S⁻¹ (−rc − Λ Δs).
            let r = &self.rows[i];
            for f in 0..c.nu / 3 {
                let ddu = d_times(&self.du[i][3 * f..3 * f + 3], mu);
                for (j, row) in foot_rows(f).enumerate() {
                    let ds = -self.rp[i][row] - ddu[j];
                    self.drows[i].s[row] = ds;
                    self.drows[i].lambda[row] = (-rc(i, row, r) - r.lambda[row] * ds) / r.s[row];
                }
            }
        }
    }

    /// The largest step in (0, 1] that keeps `s, λ > 0`, times `fraction`.
    fn step_to_boundary(&self, fraction: f64) -> f64 {
        let mut alpha: f64 = 1.0;
        for (i, c) in self.compact.iter().enumerate() {
            let (r, dr) = (&self.rows[i], &self.drows[i]);
            for j in 0..ROWS_PER_FOOT * c.nu / 3 {
                for (v, dv) in [(r.s[j], dr.s[j]), (r.lambda[j], dr.lambda[j])] {
                    if dv < 0.0 {
                        alpha = alpha.min(-fraction * v / dv);
                    }
                }
            }
        }
        alpha.min(1.0)
    }
}

/// Calls `f::<NU>(args)` with the stage size `nu` (0, 3, 6, 9 or 12 stance-force entries)
/// as a compile-time constant, so the stage's loops have fixed lengths.
macro_rules! by_nu {
    ($nu:expr, $f:ident ( $($arg:expr),* )) => {
        match $nu {
            0 => $f::<0>($($arg),*),
            3 => $f::<3>($($arg),*),
            6 => $f::<6>($($arg),*),
            9 => $f::<9>($($arg),*),
            _ => $f::<12>($($arg),*),
        }
    };
}
use by_nu;

mod kernels;
mod residuals;
use kernels::*;

#[cfg(test)]
mod tests;
