//! QP assembly for the MPC: variable layout, and the walks over `A` and `P` that both build
//! the sparsity pattern (once per contact schedule) and fill the values (every tick).
//!
//! Constraint rows: 12 N dynamics equalities `x̂ᵢ − Aᵢ x̂ᵢ₋₁ − Bᵢ uᵢ = cᵢ`, then per stance
//! foot the friction rows (pyramid: `±f_x − μ f_z ≤ 0`, `±f_y − μ f_z ≤ 0`) and
//! `f_z ≤ f_max`, then (cone model) one second-order cone `(μ f_z, f_x, f_y)` per stance foot.

use crate::model::legs;
use nalgebra::Vector3;

use super::settings::{FrictionModel, MpcSettings};
use super::{Terminal, NZ, SUM_F};
use crate::control::cost::RunningCost;
use crate::control::qp::{Cone, Pattern, QpStructure};
use crate::model::friction::project_to_cone;
use crate::model::srb::{Linearization, State, NLEGS, NX, OMEGA, P, THETA, V};

/// Nonzero pattern of `∂Φ/∂x` (identity included), from the structure of `f`.
pub(super) fn state_jacobian_mask(row: usize, col: usize) -> bool {
    let blk = |o: usize, k: usize| k >= o && k < o + 3;
    if row == col {
        return true;
    }
    (blk(P, row) && col == row - P + V)
        || (blk(THETA, row) && (blk(THETA, col) || blk(OMEGA, col)))
        || (blk(OMEGA, row) && (blk(THETA, col) || blk(OMEGA, col)))
}

/// Nonzero pattern of `∂Φ/∂fⱼ` (row, column within the foot's 3 columns).
pub(super) fn input_jacobian_mask(row: usize, k: usize) -> bool {
    ((V..V + 3).contains(&row) && row - V == k) || (OMEGA..OMEGA + 3).contains(&row)
}

/// Where each variable lives in `z = [x₀ … x_{N−1}, stance forces of step 0, …]`.
#[derive(Clone, Debug)]
pub(super) struct Layout {
    pub(super) horizon: usize,
    /// Column of the first force entry of (step, leg), if in stance.
    pub(super) force_col: Vec<[Option<usize>; NLEGS]>,
    pub(super) n: usize,
    pub(super) n_stance: usize,
}

impl Layout {
    pub(super) fn new(contacts: &[[bool; NLEGS]]) -> Self {
        let horizon = contacts.len();
        let mut col = NX * horizon;
        let mut force_col = Vec::with_capacity(horizon);
        for c in contacts {
            let mut row = [None; NLEGS];
            for leg in 0..NLEGS {
                if c[leg] {
                    row[leg] = Some(col);
                    col += 3;
                }
            }
            force_col.push(row);
        }
        Self {
            horizon,
            force_col,
            n: col,
            n_stance: (col - NX * horizon) / 3,
        }
    }

    pub(super) fn x_col(&self, i: usize) -> usize {
        NX * i
    }

    /// The first force columns of step `i`'s stance feet (the first `count` entries).
    pub(super) fn stance_cols(&self, i: usize) -> ([usize; NLEGS], usize) {
        let mut cols = [0usize; NLEGS];
        let mut count = 0;
        for col in self.force_col[i].iter().flatten() {
            cols[count] = *col;
            count += 1;
        }
        (cols, count)
    }
}

/// Walks the entries of `A` in a fixed order, calling `sink(row, col, value)`; the same walk
/// builds the pattern and fills the values, so slots always match.
pub(super) fn walk_a(
    layout: &Layout,
    settings: &MpcSettings,
    lin: &[Linearization],
    mut sink: impl FnMut(usize, usize, f64),
) {
    for i in 0..layout.horizon {
        let row0 = NX * i;
        let l = &lin[i];
        for k in 0..NX {
            sink(row0 + k, layout.x_col(i) + k, 1.0);
        }
        if i > 0 {
            for r in 0..NX {
                for c in 0..NX {
                    if state_jacobian_mask(r, c) {
                        sink(row0 + r, layout.x_col(i - 1) + c, -l.dfdx[(r, c)]);
                    }
                }
            }
        }
        for leg in 0..NLEGS {
            if let Some(col) = layout.force_col[i][leg] {
                for r in 0..NX {
                    for k in 0..3 {
                        if input_jacobian_mask(r, k) {
                            sink(row0 + r, col + k, -l.dfdu[(r, legs::index(leg, k))]);
                        }
                    }
                }
            }
        }
    }
    // Inequalities (rows after the 12 N equalities).
    let mu = settings.mu;
    let mut row = NX * layout.horizon;
    let stance_cols = || {
        layout
            .force_col
            .iter()
            .flat_map(|r| r.iter().flatten().copied())
    };
    for col in stance_cols() {
        if settings.friction == FrictionModel::Pyramid {
            for (t, sign) in [(0, 1.0), (0, -1.0), (1, 1.0), (1, -1.0)] {
                sink(row, col + t, sign);
                sink(row, col + 2, -mu);
                row += 1;
            }
        }
        sink(row, col + 2, 1.0);
        row += 1;
    }
    if settings.friction == FrictionModel::Cone {
        for col in stance_cols() {
            sink(row, col + 2, -mu);
            sink(row + 1, col, -1.0);
            sink(row + 2, col + 1, -1.0);
            row += 3;
        }
    }
}

/// Walks the upper triangle of `P` like [`walk_a`].
pub(super) fn walk_p(
    layout: &Layout,
    cost: &RunningCost,
    gamma: f64,
    terminal: &Terminal,
    mut sink: impl FnMut(usize, usize, f64),
) {
    let last = layout.horizon - 1;
    for i in 0..layout.horizon {
        if let (Terminal::Quadratic { m, .. }, true) = (terminal, i == last) {
            walk_quadratic_terminal(layout, i, m, &mut sink);
            continue;
        }
        let discount = gamma.powi(i as i32);
        let q_weights = match terminal {
            Terminal::Q(w) if i == last => Some(w),
            _ => None,
        };
        for k in 0..NX {
            let w = match q_weights {
                Some(w) => w[k],
                None => discount * cost.state_weights[k],
            };
            sink(layout.x_col(i) + k, layout.x_col(i) + k, 2.0 * w);
        }
        let (cols, ncols) = layout.stance_cols(i);
        let cols = &cols[..ncols];
        for (a, &ca) in cols.iter().enumerate() {
            for k in 0..3 {
                let w = match q_weights {
                    Some(w) => w[SUM_F + k],
                    None => discount * cost.force_weights[k],
                };
                sink(ca + k, ca + k, 2.0 * w);
            }
            if let Some(w) = q_weights {
                // (Σ f − m g)ᵀ W (Σ f − m g) couples every pair of stance feet.
                for &cb in &cols[a + 1..] {
                    for k in 0..3 {
                        sink(ca + k, cb + k, 2.0 * w[SUM_F + k]);
                    }
                }
            }
        }
    }
}

/// The upper triangle of `2 GᵀMG` on step `i`, for `z = G y − z_ref` with
/// `y = [x̂ᵢ; stance forces of step i]`: the state block, every state–force coupling and
/// every force–force coupling (all entries, zero or not: the pattern depends only on the
/// contact schedule).
fn walk_quadratic_terminal(
    layout: &Layout,
    i: usize,
    m: &nalgebra::SMatrix<f64, NZ, NZ>,
    sink: &mut impl FnMut(usize, usize, f64),
) {
    let x = layout.x_col(i);
    for a in 0..NX {
        for b in a..NX {
            sink(x + a, x + b, 2.0 * m[(a, b)]);
        }
    }
    let (cols, ncols) = layout.stance_cols(i);
    let cols = &cols[..ncols];
    for a in 0..NX {
        for &col in cols {
            for k in 0..3 {
                sink(x + a, col + k, 2.0 * m[(a, SUM_F + k)]);
            }
        }
    }
    for (ia, &ca) in cols.iter().enumerate() {
        for k in 0..3 {
            for k2 in k..3 {
                sink(ca + k, ca + k2, 2.0 * m[(SUM_F + k, SUM_F + k2)]);
            }
        }
        for &cb in &cols[ia + 1..] {
            for k in 0..3 {
                for k2 in 0..3 {
                    sink(ca + k, cb + k2, 2.0 * m[(SUM_F + k, SUM_F + k2)]);
                }
            }
        }
    }
}

pub(super) fn structure(
    layout: &Layout,
    settings: &MpcSettings,
    terminal: &Terminal,
) -> QpStructure {
    let zero = Linearization {
        f: State::zeros(),
        dfdx: nalgebra::SMatrix::zeros(),
        dfdu: nalgebra::SMatrix::zeros(),
    };
    let lin = vec![zero; layout.horizon];
    let mut a = Pattern::default();
    walk_a(layout, settings, &lin, |r, c, _| {
        a.push(r, c);
    });
    let mut p = Pattern::default();
    let cost = RunningCost::new(settings.state_weights, settings.force_weights, 1.0, 1.0);
    walk_p(layout, &cost, settings.gamma, terminal, |r, c, _| {
        p.push(r, c);
    });
    let per_foot = match settings.friction {
        FrictionModel::Pyramid => 5,
        FrictionModel::Cone => 1,
    };
    let mut cones = vec![Cone::Zero(NX * layout.horizon)];
    if layout.n_stance > 0 {
        cones.push(Cone::Nonnegative(per_foot * layout.n_stance));
    }
    if settings.friction == FrictionModel::Cone {
        cones.extend(std::iter::repeat_n(Cone::SecondOrder(3), layout.n_stance));
    }
    QpStructure {
        n: layout.n,
        p,
        a,
        cones,
    }
}

/// Projects one foot force onto the planner's constraint set (removes solver round-off).
pub(super) fn project_force(f: Vector3<f64>, settings: &MpcSettings) -> Vector3<f64> {
    match settings.friction {
        FrictionModel::Pyramid => {
            let fz = f.z.clamp(0.0, settings.f_max);
            let limit = settings.mu * fz;
            Vector3::new(f.x.clamp(-limit, limit), f.y.clamp(-limit, limit), fz)
        }
        FrictionModel::Cone => project_to_cone(f, settings.mu, settings.f_max),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::params::SrbParams;
    use crate::model::srb::{Forces, Levers, SrbModel, NU};

    #[test]
    fn jacobian_masks_cover_every_structural_nonzero() {
        let params = SrbParams {
            mass: 12.0,
            inertia: nalgebra::Matrix3::new(0.1, 0.01, 0.02, 0.01, 0.3, 0.03, 0.02, 0.03, 0.4),
            gravity: 9.81,
        };
        let model = SrbModel::new(params).unwrap();
        let x = State::from_fn(|i, _| 0.3 + 0.17 * i as f64);
        let levers: Levers =
            std::array::from_fn(|i| Vector3::new(0.1 + i as f64 * 0.03, -0.12, -0.25));
        let u = Forces::from_fn(|i, _| 5.0 + i as f64);
        let lin = model.step_euler_linearized(0.03, &x, &levers, &u);
        for r in 0..NX {
            for c in 0..NX {
                if lin.dfdx[(r, c)] != 0.0 {
                    assert!(state_jacobian_mask(r, c), "dΦ/dx ({r}, {c}) not in mask");
                }
            }
            for c in 0..NU {
                if lin.dfdu[(r, c)] != 0.0 {
                    assert!(
                        input_jacobian_mask(r, c % 3),
                        "dΦ/du ({r}, {c}) not in mask"
                    );
                }
            }
        }
    }
}
