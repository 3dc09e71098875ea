//! The interior-point iteration's residuals at an iterate — the dual residual (the reduced
//! gradient plus `Dᵀ λ`), the primal residual `D u + s − d` and the mean complementarity —
//! and the convergence test on them.

use super::*;

impl RiccatiSolver {
    /// The residuals at the current iterate (after its rollout), left in `rd` and `rp` for
    /// the Newton step that follows; returns the mean complementarity `gap`, and `Solved` or
    /// `NumericalError` when the iteration is to stop.
    pub(super) fn check(
        &mut self,
        stages: &[Stage],
        settings: &RiccatiSettings,
        d: &[f64; ROWS_PER_FOOT],
        m: usize,
    ) -> (f64, Option<RiccatiStatus>) {
        let (grad_scale, objective) = self.dual_residual(stages, settings.mu);
        let (rp_max, gap) = self.primal_residual_and_gap(settings.mu, d, m);
        let rd_max = self
            .rd
            .iter()
            .flat_map(|r| r.iter())
            .fold(0.0f64, |a, v| a.max(v.abs()));
        if !(rd_max.is_finite() && rp_max.is_finite() && gap.is_finite()) {
            return (gap, Some(RiccatiStatus::NumericalError));
        }
        let tol = settings.tolerance;
        // Clarabel's tests: residuals relative to their scale, and the duality gap
        // `sᵀλ` absolute or relative to the objective.
        let total_gap = gap * m as f64;
        let gap_ok = if settings.barrier > 0.0 {
            self.centred(settings.barrier, 0.1)
        } else {
            total_gap <= tol || total_gap <= tol * objective.abs()
        };
        let scale_d = settings.f_max.max(1.0);
        let solved = rd_max <= tol * (1.0 + grad_scale) && rp_max <= tol * scale_d && gap_ok;
        (gap, solved.then_some(RiccatiStatus::Solved))
    }

    /// The reduced gradient plus `Dᵀ λ` per stage into `rd`; returns the gradient's scale
    /// and the objective.
    fn dual_residual(&mut self, stages: &[Stage], mu: f64) -> (f64, f64) {
        let n = stages.len();
        let mut costate: XVec = [0.0; NX];
        let mut scale: f64 = 0.0;
        let mut objective = 0.0;
        for i in (0..n).rev() {
            let st = &stages[i];
            let qx = match &self.compact[i].q_diag {
                Some(q) => State::from_fn(|r, _| q[r] * self.x[i][r]),
                None => st.q * self.x[i],
            };
            objective += self.x[i].dot(&(0.5 * qx + st.q_lin));
            let mut own = qx + st.q_lin;
            // The cross term xᵀ S u: ∂/∂x = S u (into the costate), ∂/∂u = Sᵀ x (below).
            if let Some(s) = &self.compact[i].s {
                let nu = self.compact[i].nu;
                for (r, row) in s.iter().enumerate() {
                    let su: f64 = (0..nu).map(|j| row[j] * self.u[i][j]).sum();
                    own[r] += su;
                    objective += self.x[i][r] * su;
                }
            }
            let next = if i + 1 < n {
                self.compact[i + 1].at_times(&costate)
            } else {
                [0.0; NX]
            };
            for r in 0..NX {
                costate[r] = own[r] + next[r];
            }
            let c = &self.compact[i];
            let mut rd = c.bt_times(&costate);
            for j in 0..c.nu {
                let ru: f64 = (0..c.nu).map(|k| c.r[j][k] * self.u[i][k]).sum();
                objective += self.u[i][j] * (0.5 * ru + c.r_lin[j]);
                rd[j] += c.r_lin[j] + ru;
                if let Some(s) = &c.s {
                    rd[j] += (0..NX).map(|r| s[r][j] * self.x[i][r]).sum::<f64>();
                }
                scale = scale.max(rd[j].abs());
            }
            for f in 0..c.nu / 3 {
                let dl = dt_times(&self.rows[i].lambda[foot_rows(f)], mu);
                for k in 0..3 {
                    rd[3 * f + k] += dl[k];
                }
            }
            self.rd[i] = rd;
        }
        (scale, objective)
    }

    /// The largest `|D u + s − d|` and the mean complementarity `sᵀλ / m`.
    /// Also keeps each row's `D u + s − d` for the iteration's two Newton directions.
    fn primal_residual_and_gap(
        &mut self,
        mu: f64,
        d: &[f64; ROWS_PER_FOOT],
        m: usize,
    ) -> (f64, f64) {
        let mut rp_max: f64 = 0.0;
        let mut gap = 0.0;
        for (i, c) in self.compact.iter().enumerate() {
            let r = &self.rows[i];
            for f in 0..c.nu / 3 {
                let df = d_times(&self.u[i][3 * f..3 * f + 3], mu);
                for (j, row) in foot_rows(f).enumerate() {
                    let rp = df[j] + r.s[row] - d[j];
                    self.rp[i][row] = rp;
                    rp_max = rp_max.max(rp.abs());
                    gap += r.s[row] * r.lambda[row];
                }
            }
        }
        (rp_max, if m > 0 { gap / m as f64 } else { 0.0 })
    }

    /// Whether every row's `s λ` is within `band × τ` of `τ`.
    fn centred(&self, tau: f64, band: f64) -> bool {
        self.compact.iter().zip(&self.rows).all(|(c, r)| {
            (0..ROWS_PER_FOOT * c.nu / 3).all(|j| (r.s[j] * r.lambda[j] - tau).abs() <= band * tau)
        })
    }
}
