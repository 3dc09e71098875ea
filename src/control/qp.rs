//! The QP layer: a sparse convex problem with a fixed sparsity pattern, solved by Clarabel.
//!
//! ```text
//! minimise ½ zᵀ P z + qᵀ z   subject to   A z + s = b,  s ∈ K
//! ```
//!
//! A [`QpStructure`] fixes the pattern of `P` (upper triangle) and `A` as lists of entry
//! *slots*; a [`QpSolver`] is built once per structure and afterwards takes new values for
//! the slots every tick (Clarabel's `update_P/q/A/b`), so a tick never re-analyses the
//! pattern. This is the only module that imports `clarabel`.

use std::time::Instant;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use thiserror::Error;

/// A cone block of the constraint rows, in row order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Cone {
    /// `s = 0`: equality rows.
    Zero(usize),
    /// `s ≥ 0`: inequality rows `a·z ≤ b`.
    Nonnegative(usize),
    /// `s₀ ≥ ‖s₁..‖`: one second-order cone of this dimension.
    SecondOrder(usize),
}

impl Cone {
    fn rows(&self) -> usize {
        match *self {
            Cone::Zero(n) | Cone::Nonnegative(n) | Cone::SecondOrder(n) => n,
        }
    }
}

/// A sparse matrix pattern built entry by entry; each pushed entry is a slot whose value
/// is set per solve. Entries pushed twice at one position are summed.
#[derive(Clone, Debug, Default)]
pub struct Pattern {
    entries: Vec<(usize, usize)>,
}

impl Pattern {
    /// Adds entry (`row`, `col`) and returns its slot index.
    pub fn push(&mut self, row: usize, col: usize) -> usize {
        self.entries.push((row, col));
        self.entries.len() - 1
    }

    /// Number of slots.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether there are no slots.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }
}

/// The fixed shape of a QP.
#[derive(Clone, Debug)]
pub struct QpStructure {
    /// Number of variables.
    pub n: usize,
    /// Pattern of `P` (upper triangle: row ≤ col).
    pub p: Pattern,
    /// Pattern of `A`.
    pub a: Pattern,
    /// Cones covering the rows of `A`, in order.
    pub cones: Vec<Cone>,
}

impl QpStructure {
    /// Number of constraint rows.
    pub fn m(&self) -> usize {
        self.cones.iter().map(Cone::rows).sum()
    }
}

/// Solver settings, chosen for speed in a control loop.
#[derive(Clone, Debug, PartialEq)]
pub struct QpSettings {
    /// Interior-point iteration limit.
    pub max_iterations: u32,
    /// Absolute and relative gap and feasibility tolerance.
    pub tolerance: f64,
    /// Clarabel's iterative refinement of KKT solves (off: measured faster here).
    pub iterative_refinement: bool,
}

impl Default for QpSettings {
    fn default() -> Self {
        Self {
            max_iterations: 50,
            tolerance: 1e-6,
            iterative_refinement: false,
        }
    }
}

/// The outcome of a solve.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum QpStatus {
    /// Solved to tolerance.
    Solved,
    /// Solved to reduced accuracy.
    AlmostSolved,
    /// The constraints cannot be met.
    Infeasible,
    /// Iteration limit reached.
    MaxIterations,
    /// Numerical trouble or no progress.
    NumericalError,
    /// Not solved (no solve ran).
    #[default]
    Unsolved,
}

impl QpStatus {
    /// Whether the solution can be used.
    pub fn is_usable(self) -> bool {
        matches!(self, QpStatus::Solved | QpStatus::AlmostSolved)
    }

    fn from_clarabel(status: SolverStatus) -> Self {
        match status {
            SolverStatus::Solved => QpStatus::Solved,
            SolverStatus::AlmostSolved => QpStatus::AlmostSolved,
            SolverStatus::PrimalInfeasible
            | SolverStatus::DualInfeasible
            | SolverStatus::AlmostPrimalInfeasible
            | SolverStatus::AlmostDualInfeasible => QpStatus::Infeasible,
            SolverStatus::MaxIterations | SolverStatus::MaxTime => QpStatus::MaxIterations,
            SolverStatus::Unsolved => QpStatus::Unsolved,
            _ => QpStatus::NumericalError,
        }
    }
}

/// QP set-up errors (bugs in the caller's structure, or values Clarabel refuses).
#[derive(Debug, Error)]
pub enum QpError {
    /// Clarabel refused the problem.
    #[error("QP set-up failed: {0}")]
    Setup(String),
    /// Value arrays do not match the structure.
    #[error("QP data mismatch: {what} has {got} values, expected {expected}")]
    Mismatch {
        /// Which array.
        what: &'static str,
        /// Its length.
        got: usize,
        /// The structure's length.
        expected: usize,
    },
}

/// The result of one solve.
#[derive(Clone, Debug)]
pub struct QpSolution<'a> {
    /// Primal solution.
    pub z: &'a [f64],
    /// Outcome.
    pub status: QpStatus,
    /// Interior-point iterations.
    pub iterations: u32,
    /// Wall time of the solve (s).
    pub solve_time: f64,
}

/// A CSC matrix with a map from slots to its nonzeros.
struct SlottedCsc {
    matrix: CscMatrix<f64>,
    slot_to_nz: Vec<usize>,
}

impl SlottedCsc {
    fn new(rows: usize, cols: usize, pattern: &Pattern) -> Self {
        let mut order: Vec<usize> = (0..pattern.len()).collect();
        order.sort_by_key(|&s| {
            let (r, c) = pattern.entries[s];
            (c, r)
        });
        let mut colptr = vec![0usize; cols + 1];
        let mut rowval = Vec::with_capacity(pattern.len());
        let mut slot_to_nz = vec![0usize; pattern.len()];
        let mut last: Option<(usize, usize)> = None;
        for &s in &order {
            let (r, c) = pattern.entries[s];
            if last != Some((r, c)) {
                rowval.push(r);
                colptr[c + 1] += 1;
                last = Some((r, c));
            }
            slot_to_nz[s] = rowval.len() - 1;
        }
        for c in 0..cols {
            colptr[c + 1] += colptr[c];
        }
        let nnz = rowval.len();
        Self {
            matrix: CscMatrix::new(rows, cols, colptr, rowval, vec![0.0; nnz]),
            slot_to_nz,
        }
    }

    fn scatter(&mut self, values: &[f64]) {
        self.matrix.nzval.iter_mut().for_each(|v| *v = 0.0);
        for (slot, &v) in values.iter().enumerate() {
            self.matrix.nzval[self.slot_to_nz[slot]] += v;
        }
    }
}

/// A Clarabel solver for one [`QpStructure`], reused across solves.
pub struct QpSolver {
    structure: QpStructure,
    settings: DefaultSettings<f64>,
    p: SlottedCsc,
    a: SlottedCsc,
    solver: Option<DefaultSolver<f64>>,
    cones: Vec<SupportedConeT<f64>>,
    q_buffer: Vec<f64>,
    b_buffer: Vec<f64>,
}

impl QpSolver {
    /// A solver for `structure`; Clarabel itself is set up at the first solve.
    pub fn new(structure: QpStructure, settings: &QpSettings) -> Result<Self, QpError> {
        let m = structure.m();
        let n = structure.n;
        if let Some(&(r, c)) = structure.p.entries.iter().find(|&&(r, c)| r > c || c >= n) {
            return Err(QpError::Setup(format!(
                "P entry ({r}, {c}) is not in the upper triangle of {n}×{n}"
            )));
        }
        if let Some(&(r, c)) = structure.a.entries.iter().find(|&&(r, c)| r >= m || c >= n) {
            return Err(QpError::Setup(format!(
                "A entry ({r}, {c}) outside {m}×{n}"
            )));
        }
        let clarabel_settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .presolve_enable(false)
            .input_sparse_dropzeros(false)
            .iterative_refinement_enable(settings.iterative_refinement)
            .max_iter(settings.max_iterations)
            .tol_gap_abs(settings.tolerance)
            .tol_gap_rel(settings.tolerance)
            .tol_feas(settings.tolerance)
            .tol_ktratio(settings.tolerance)
            .build()
            .map_err(|e| QpError::Setup(e.to_string()))?;
        let cones = structure
            .cones
            .iter()
            .map(|c| match *c {
                Cone::Zero(k) => SupportedConeT::ZeroConeT(k),
                Cone::Nonnegative(k) => SupportedConeT::NonnegativeConeT(k),
                Cone::SecondOrder(k) => SupportedConeT::SecondOrderConeT(k),
            })
            .collect();
        Ok(Self {
            p: SlottedCsc::new(n, n, &structure.p),
            a: SlottedCsc::new(m, n, &structure.a),
            structure,
            settings: clarabel_settings,
            solver: None,
            cones,
            q_buffer: Vec::new(),
            b_buffer: Vec::new(),
        })
    }

    /// Solves with new values: `p_values`/`a_values` per slot, `q` and `b` dense.
    pub fn solve(
        &mut self,
        p_values: &[f64],
        q: &[f64],
        a_values: &[f64],
        b: &[f64],
    ) -> Result<QpSolution<'_>, QpError> {
        let check = |what, got: usize, expected: usize| {
            if got == expected {
                Ok(())
            } else {
                Err(QpError::Mismatch {
                    what,
                    got,
                    expected,
                })
            }
        };
        check("P", p_values.len(), self.structure.p.len())?;
        check("A", a_values.len(), self.structure.a.len())?;
        check("q", q.len(), self.structure.n)?;
        check("b", b.len(), self.structure.m())?;
        let start = Instant::now();
        self.p.scatter(p_values);
        self.a.scatter(a_values);
        // Clarabel's update_q/update_b take vectors: copied into kept ones (no allocation).
        self.q_buffer.clear();
        self.q_buffer.extend_from_slice(q);
        self.b_buffer.clear();
        self.b_buffer.extend_from_slice(b);
        match self.solver.as_mut() {
            Some(solver) => {
                solver
                    .update_P(&self.p.matrix.nzval)
                    .and_then(|_| solver.update_A(&self.a.matrix.nzval))
                    .and_then(|_| solver.update_q(&self.q_buffer))
                    .and_then(|_| solver.update_b(&self.b_buffer))
                    .map_err(|e| QpError::Setup(e.to_string()))?;
            }
            None => {
                let solver = DefaultSolver::new(
                    &self.p.matrix,
                    q,
                    &self.a.matrix,
                    b,
                    &self.cones,
                    self.settings.clone(),
                )
                .map_err(|e| QpError::Setup(e.to_string()))?;
                self.solver = Some(solver);
            }
        }
        let solver = self.solver.as_mut().expect("solver was just set up");
        solver.solve();
        let solve_time = start.elapsed().as_secs_f64();
        let solution = &solver.solution;
        Ok(QpSolution {
            z: &solution.x,
            status: QpStatus::from_clarabel(solution.status),
            iterations: solution.iterations,
            solve_time,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// min (z0 − 1)² + (z1 − 2)²  s.t.  z0 + z1 = 1,  z0 ≤ 0.2, ‖(z1 … )‖ cone unused.
    fn small() -> (QpSolver, Vec<usize>) {
        let mut p = Pattern::default();
        let p0 = p.push(0, 0);
        let p1 = p.push(1, 1);
        let mut a = Pattern::default();
        a.push(0, 0);
        a.push(0, 1);
        a.push(1, 0);
        let s = QpStructure {
            n: 2,
            p,
            a,
            cones: vec![Cone::Zero(1), Cone::Nonnegative(1)],
        };
        (
            QpSolver::new(s, &QpSettings::default()).unwrap(),
            vec![p0, p1],
        )
    }

    #[test]
    fn solves_and_resolves_with_new_data() {
        let (mut qp, _) = small();
        let sol = qp
            .solve(&[2.0, 2.0], &[-2.0, -4.0], &[1.0, 1.0, 1.0], &[1.0, 0.2])
            .unwrap();
        assert_eq!(sol.status, QpStatus::Solved);
        // Unconstrained by the bound: z = (1 − 1/1)… solve by hand: z0 = 0, z1 = 1.
        assert!(
            (sol.z[0] - 0.0).abs() < 1e-5 && (sol.z[1] - 1.0).abs() < 1e-5,
            "{:?}",
            sol.z
        );
        // Tighter bound z0 ≤ −0.5 and a new target.
        let sol = qp
            .solve(&[2.0, 2.0], &[-2.0, -4.0], &[1.0, 1.0, 1.0], &[1.0, -0.5])
            .unwrap();
        assert_eq!(sol.status, QpStatus::Solved);
        assert!(
            (sol.z[0] + 0.5).abs() < 1e-5 && (sol.z[1] - 1.5).abs() < 1e-5,
            "{:?}",
            sol.z
        );
    }

    #[test]
    fn infeasible_is_a_status() {
        let (mut qp, _) = small();
        // z0 + z1 = 1 and z0 ≤ 0.2 is feasible; make it infeasible with 0·z ≤ −1.
        let sol = qp
            .solve(&[2.0, 2.0], &[0.0, 0.0], &[1.0, 1.0, 0.0], &[1.0, -1.0])
            .unwrap();
        assert_eq!(sol.status, QpStatus::Infeasible);
    }

    #[test]
    fn wrong_lengths_are_errors() {
        let (mut qp, _) = small();
        let err = qp
            .solve(&[2.0], &[0.0, 0.0], &[1.0, 1.0, 1.0], &[1.0, 0.2])
            .err()
            .unwrap();
        assert_eq!(
            err.to_string(),
            "QP data mismatch: P has 1 values, expected 2"
        );
    }
}
