//! The terminal cost of the horizon: a fixed multiple of the running cost, or a model
//! (the critic) in the coordinates `z = [x − x_des; Σ f − m g]`.

use super::*;

/// Entries of the Q-function's argument `z = [x̂_N − x_des,N; Σ f_N − m g]`.
pub const NZ: usize = NX + 3;

/// Where `Σ f − m g` (x, y, z) starts in `z`, after the state error.
pub const SUM_F: usize = NX;

/// `z = [x − x_des; Σ f − m g]`, the terminal cost's argument (`weight` = m g).
pub fn z_vector(x: &State, x_des: &State, u: &Forces, weight: f64) -> [f64; NZ] {
    let total: Vector3<f64> = (0..NLEGS).map(|i| leg_force(u, i)).sum();
    let mut z = [0.0; NZ];
    for k in 0..NX {
        z[k] = x[k] - x_des[k];
    }
    z[SUM_F] = total.x;
    z[SUM_F + 1] = total.y;
    z[SUM_F + legs::Z] = total.z - weight;
    z
}

/// The cost on the last step.
// Kept inline (1.9 kB for the quadratic) rather than boxed: a critic sets it every tick and
// a box would allocate every tick.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq)]
pub enum Terminal {
    /// The running cost, as on every other step (plain MPC).
    Running,
    /// A diagonal quadratic Q-function: 12 state weights then 3 weights on `Σ f − m g`.
    Q([f64; NZ]),
    /// A general quadratic `zᵀ M z + gᵀ z` (M symmetric positive semi-definite, couplings
    /// between states and forces included): e.g. a critic's local quadratic model at the
    /// predicted terminal state. The actor's QP stays convex.
    Quadratic {
        /// `M`.
        m: SMatrix<f64, NZ, NZ>,
        /// `g`.
        g: SVector<f64, NZ>,
    },
}

/// A terminal cost that is not a fixed quadratic (a nonlinear critic): the actor asks it
/// for its local quadratic model at the predicted terminal point at every SQP iteration.
pub trait TerminalModel {
    /// The convex local model `zᵀ M z + gᵀ z` (up to a constant; M symmetric positive
    /// semi-definite) of the terminal cost around `z_bar`, into `m` and `g`.
    fn local_model(
        &mut self,
        z_bar: &SVector<f64, NZ>,
        m: &mut SMatrix<f64, NZ, NZ>,
        g: &mut SVector<f64, NZ>,
    );
}

impl Terminal {
    /// A terminal cost the QP stays convex with: `Q`'s weights finite and ≥ 0; a
    /// quadratic's `M` and `g` finite and `M` symmetric positive semi-definite.
    pub fn check(&self) -> Result<(), MpcError> {
        let non_finite = |what: &str| Err(MpcError::NonFinite { what: what.into() });
        match self {
            Terminal::Running => Ok(()),
            Terminal::Q(w) if w.iter().any(|v| !v.is_finite() || *v < 0.0) => {
                non_finite("terminal Q weights (must be finite and >= 0)")
            }
            Terminal::Q(_) => Ok(()),
            Terminal::Quadratic { m, g } => {
                if m.iter().chain(g.iter()).any(|v| !v.is_finite()) {
                    return non_finite("terminal quadratic M or g");
                }
                let scale = m.amax().max(1e-300);
                let asymmetry = (m - m.transpose()).amax();
                let smallest = m.symmetric_eigenvalues().min();
                if asymmetry > 1e-9 * scale || smallest < -1e-9 * scale {
                    return Err(MpcError::NotConvex {
                        asymmetry,
                        smallest,
                    });
                }
                Ok(())
            }
        }
    }

    /// 0, 1, 2: which sparsity pattern of the last step's cost it needs.
    pub(super) fn pattern(&self) -> u8 {
        match self {
            Terminal::Running => 0,
            Terminal::Q(_) => 1,
            Terminal::Quadratic { .. } => 2,
        }
    }
}
