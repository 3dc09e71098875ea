//! The MPC's QP as stages for the Riccati solver ([`crate::control::riccati`]).
//!
//! The stage data come from the same walks as the sparse Clarabel problem — `walk_p` gives
//! the Hessian, `fill_q` the linear terms, the linearisation gives `Aᵢ`, `Bᵢ` and
//! `cᵢ = Φ(x̄ᵢ₋₁, ūᵢ) − Aᵢ x̄ᵢ₋₁ − Bᵢ ūᵢ` — so both solvers see one problem.

use super::assembly::Layout;
use crate::control::riccati::Stage;
use crate::model::legs;
use crate::model::srb::{Forces, Linearization, State, NX};

/// For each force column of the sparse layout: its step and its entry in that step's
/// 12 forces.
#[derive(Clone, Debug)]
pub(super) struct ForceOwners {
    owner: Vec<(usize, usize)>,
}

impl ForceOwners {
    pub(super) fn new(layout: &Layout) -> Self {
        let off = NX * layout.horizon;
        let mut owner = vec![(0, 0); layout.n - off];
        for (i, row) in layout.force_col.iter().enumerate() {
            for (leg, col) in row.iter().enumerate() {
                if let Some(col) = *col {
                    for k in 0..3 {
                        owner[col - off + k] = (i, legs::index(leg, k));
                    }
                }
            }
        }
        Self { owner }
    }
}

/// Fills `stages` (resized to the horizon, reused between ticks) for the QP linearised at
/// `(states, forces)`; `q` is the sparse problem's linear term and `cost_walk` walks the
/// upper triangle of its Hessian.
#[allow(clippy::too_many_arguments)]
pub(super) fn fill_stages(
    stages: &mut Vec<Stage>,
    layout: &Layout,
    owners: &ForceOwners,
    lin: &[Linearization],
    states: &[State],
    forces: &[Forces],
    q: &[f64],
    mut cost_walk: impl FnMut(&mut dyn FnMut(usize, usize, f64)),
) {
    let n = layout.horizon;
    let off = NX * n;
    stages.resize_with(n, Stage::default);
    for (i, st) in stages.iter_mut().enumerate() {
        let l = &lin[i];
        st.a = l.dfdx;
        st.b = l.dfdu;
        st.c = if i == 0 {
            l.f - l.dfdu * forces[0]
        } else {
            l.f - l.dfdx * states[i - 1] - l.dfdu * forces[i]
        };
        // Zeroed through their slices (a memset; nalgebra's `fill` walks them element by
        // element, which was most of this function's time).
        st.q.as_mut_slice().fill(0.0);
        st.s.as_mut_slice().fill(0.0);
        st.q_lin = State::from_fn(|r, _| q[layout.x_col(i) + r]);
        st.r.as_mut_slice().fill(0.0);
        st.r_lin.as_mut_slice().fill(0.0);
        st.stance = layout.force_col[i].map(|c| c.is_some());
        for (leg, col) in layout.force_col[i].iter().enumerate() {
            if let Some(col) = *col {
                for k in 0..3 {
                    st.r_lin[legs::index(leg, k)] = q[col + k];
                }
            }
        }
    }
    cost_walk(&mut |r, c, v| {
        if r < off && c < off {
            // State–state (one step: the running cost is diagonal, the terminal may not be).
            debug_assert_eq!(r / NX, c / NX, "state weights couple one step only");
            let st = &mut stages[r / NX];
            st.q[(r % NX, c % NX)] += v;
            if r != c {
                st.q[(c % NX, r % NX)] += v;
            }
        } else if r < off {
            // State–force: the cross term xᵢᵀ S uᵢ of a terminal quadratic.
            let (i, b) = owners.owner[c - off];
            debug_assert_eq!(r / NX, i, "a state couples to its own step's forces only");
            stages[i].s[(r % NX, b)] += v;
        } else {
            let (i, a) = owners.owner[r - off];
            let (j, b) = owners.owner[c - off];
            debug_assert_eq!(i, j, "force weights couple one step only");
            stages[i].r[(a, b)] += v;
            if a != b {
                stages[i].r[(b, a)] += v;
            }
        }
    });
}
