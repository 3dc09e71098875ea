//! One QP of the SQP loop, posed at the current linearisation and solved by the configured
//! method: the structured Riccati interior point, with Clarabel on the sparse formulation
//! when it is asked for or when the Riccati solve fails (counted as a Riccati fallback).

use super::assembly::{structure, walk_a, walk_p, Layout};
use super::cache::{CacheKey, Solved};
use super::settings::FrictionModel;
use super::stages::fill_stages;
use super::{Mpc, MpcError};
use crate::control::qp::{QpSettings, QpSolver, QpStatus};
use crate::control::riccati::{RiccatiSettings, RiccatiStatus};
use crate::model::legs;
use crate::model::srb::{Forces, State, NX};

impl Mpc {
    /// Poses and solves the QP at the current linearisation with the configured solver; the
    /// solution is left in `self.z` in the sparse layout (states, then stance forces).
    pub(super) fn solve_qp(
        &mut self,
        key: &CacheKey,
        layout: &Layout,
        states: &[State],
        forces: &[Forces],
    ) -> Result<Solved, MpcError> {
        let mut iterations = 0;
        if self.settings.uses_riccati() {
            match self.solve_riccati(key, layout, states, forces) {
                Ok(solved) => return Ok(solved),
                Err(spent) => iterations = spent,
            }
            // Not solved: Clarabel gets the same QP.
            self.riccati_fallbacks += 1;
        }
        let solved = self.solve_clarabel(key, layout, states, forces)?;
        Ok(Solved {
            iterations: iterations + solved.iterations,
            ..solved
        })
    }

    /// The QP by the structured Riccati solver: solved, its solution in `self.z`; or the
    /// iterations it spent without solving.
    fn solve_riccati(
        &mut self,
        key: &CacheKey,
        layout: &Layout,
        states: &[State],
        forces: &[Forces],
    ) -> Result<Solved, u32> {
        let cached = &self.cache[key];
        let (cost, terminal, gamma) = (&self.cost, &self.terminal, self.settings.gamma);
        fill_stages(
            &mut self.stages,
            layout,
            &cached.owners,
            &self.lin,
            states,
            forces,
            &self.q,
            |sink| walk_p(layout, cost, gamma, terminal, sink),
        );
        let settings = RiccatiSettings {
            mu: self.settings.mu,
            f_max: self.settings.f_max,
            max_iterations: self.settings.qp_max_iterations,
            tolerance: self.settings.qp_tolerance,
            barrier: self.settings.barrier(),
        };
        let out = self.riccati.solve(&self.stages, forces, &settings);
        if out.status != RiccatiStatus::Solved {
            return Err(out.iterations);
        }
        self.z.clear();
        self.z.resize(layout.n, 0.0);
        for (i, x) in self.riccati.states().iter().enumerate() {
            self.z[layout.x_col(i)..layout.x_col(i) + NX].copy_from_slice(x.as_slice());
        }
        for (i, u) in self.riccati.forces().iter().enumerate() {
            for (leg, col) in layout.force_col[i].iter().enumerate() {
                if let Some(col) = *col {
                    self.z[col..col + 3].copy_from_slice(&u.as_slice()[legs::range(leg)]);
                }
            }
        }
        Ok(Solved {
            status: QpStatus::Solved,
            iterations: out.iterations,
        })
    }

    /// The QP by Clarabel (its solver built once per pattern), its solution in `self.z`.
    fn solve_clarabel(
        &mut self,
        key: &CacheKey,
        layout: &Layout,
        states: &[State],
        forces: &[Forces],
    ) -> Result<Solved, MpcError> {
        self.p_values.clear();
        let p_values = &mut self.p_values;
        walk_p(
            layout,
            &self.cost,
            self.settings.gamma,
            &self.terminal,
            |_, _, v| p_values.push(v),
        );
        self.fill_b(layout, states, forces);
        self.a_values.clear();
        let a_values = &mut self.a_values;
        walk_a(layout, &self.settings, &self.lin, |_, _, v| {
            a_values.push(v)
        });
        let cached = self
            .cache
            .get_mut(key)
            .expect("pattern cached before solving");
        if cached.solver.is_none() {
            let qp_settings = QpSettings {
                max_iterations: self.settings.qp_max_iterations,
                tolerance: self.settings.qp_tolerance,
                ..QpSettings::default()
            };
            let shape = structure(layout, &self.settings, &self.terminal);
            cached.solver = Some(QpSolver::new(shape, &qp_settings)?);
        }
        let solver = cached.solver.as_mut().expect("solver was just built");
        let solution = solver.solve(&self.p_values, &self.q, &self.a_values, &self.b)?;
        self.z.clear();
        self.z.extend_from_slice(solution.z);
        Ok(Solved {
            status: solution.status,
            iterations: solution.iterations,
        })
    }

    /// `b`: `cᵢ = Φ(x̄ᵢ₋₁, ūᵢ) − Aᵢ x̄ᵢ₋₁ − Bᵢ ūᵢ` (plus `A₀ x₀` on the first step), then the
    /// inequality right-hand sides.
    fn fill_b(&mut self, layout: &Layout, states: &[State], forces: &[Forces]) {
        self.b.clear();
        for i in 0..layout.horizon {
            let l = &self.lin[i];
            let c = if i == 0 {
                l.f - l.dfdu * forces[0]
            } else {
                l.f - l.dfdx * states[i - 1] - l.dfdu * forces[i]
            };
            self.b.extend(c.iter());
        }
        let per_foot: &[f64] = match self.settings.friction {
            FrictionModel::Pyramid => &[0.0, 0.0, 0.0, 0.0],
            FrictionModel::Cone => &[],
        };
        for _ in 0..layout.n_stance {
            self.b.extend_from_slice(per_foot);
            self.b.push(self.settings.f_max);
        }
        if self.settings.friction == FrictionModel::Cone {
            self.b.extend(std::iter::repeat_n(0.0, 3 * layout.n_stance));
        }
    }
}
