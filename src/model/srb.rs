//! The paper's single-rigid-body dynamics (section 2, eq. "full dynamics"):
//!
//! ```text
//!      d  ⎡ p   ⎤   ⎡ v                                          ⎤
//!     ―― ⎢ Θ   ⎥ = ⎢ J⁻¹(Θ) ω_B                                 ⎥
//!     dt ⎢ v   ⎥   ⎢ Σᵢ fᵢ / m − g                              ⎥
//!        ⎣ ω_B ⎦   ⎣ I_B⁻¹ (Rᵀ Σᵢ rᵢ × fᵢ − ω_B × I_B ω_B)      ⎦
//! ```
//!
//! with `x = [p, Θ, v, ω_B]` (12), `u = [f₁ … f₄]` world-frame ground reaction forces,
//! `ϑ = [r₁ … r₄]` world-frame levers from the CoM to the feet and the full rotation
//! `R = Rz(ψ) Ry(θ) Rx(φ)`. The explicit Euler step is `Φ(δ, x, ϑ, u) = x + δ f(x, ϑ, u)`.

use crate::model::legs;
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

use super::params::SrbParams;
use super::rotation::{
    euler_rate_matrix, euler_rate_matrix_partials, rotation_zyx, rotation_zyx_partials, skew,
};

/// Number of state entries.
pub const NX: usize = 12;
/// Short names of the state entries, in state order (plot and column names).
pub const STATE_NAMES: [&str; NX] = [
    "x", "y", "z", "roll", "pitch", "yaw", "vx", "vy", "vz", "wx", "wy", "wz",
];
/// Number of legs.
pub const NLEGS: usize = 4;
/// Number of force entries (`3 × NLEGS`).
pub const NU: usize = 3 * NLEGS;
/// Offset of the CoM position `p` in `x`.
pub const P: usize = 0;
/// Offset of the Euler angles `Θ` in `x`.
pub const THETA: usize = 3;
/// Offset of the CoM velocity `v` in `x`.
pub const V: usize = 6;
/// Offset of the body angular velocity `ω_B` in `x`.
pub const OMEGA: usize = 9;

/// One classical Runge–Kutta 4 step of `ẋ = f(x)` from `x` over `dt`:
/// `x + dt/6 (k₁ + 2k₂ + 2k₃ + k₄)`.
pub fn rk4(x: &State, dt: f64, f: impl Fn(&State) -> State) -> State {
    let k1 = f(x);
    let k2 = f(&(x + k1 * (dt / 2.0)));
    let k3 = f(&(x + k2 * (dt / 2.0)));
    let k4 = f(&(x + k3 * dt));
    x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0)
}

/// SRB state `x = [p, Θ, v, ω_B]`.
pub type State = SVector<f64, NX>;
/// Stacked forces `u = [f₁, f₂, f₃, f₄]` (world frame, N).
pub type Forces = SVector<f64, NU>;
/// Levers `ϑ = [r₁ … r₄]`: world-frame vectors from the CoM to each foot (m).
pub type Levers = [Vector3<f64>; NLEGS];
/// `∂f/∂x`.
pub type StateJacobian = SMatrix<f64, NX, NX>;
/// `∂f/∂u`.
pub type InputJacobian = SMatrix<f64, NX, NU>;

/// Reads a 3-vector block of `x` at `offset`.
pub fn block(x: &State, offset: usize) -> Vector3<f64> {
    x.fixed_rows::<3>(offset).into_owned()
}

/// Force of leg `leg` in `u`.
pub fn leg_force(u: &Forces, leg: usize) -> Vector3<f64> {
    u.fixed_rows::<3>(legs::start(leg)).into_owned()
}

/// Builds a state from its four blocks.
pub fn state(p: Vector3<f64>, theta: Vector3<f64>, v: Vector3<f64>, omega: Vector3<f64>) -> State {
    let mut x = State::zeros();
    x.fixed_rows_mut::<3>(P).copy_from(&p);
    x.fixed_rows_mut::<3>(THETA).copy_from(&theta);
    x.fixed_rows_mut::<3>(V).copy_from(&v);
    x.fixed_rows_mut::<3>(OMEGA).copy_from(&omega);
    x
}

/// A linearisation `{f, ∂f/∂x, ∂f/∂u}` of a model at one point.
#[derive(Clone, Debug)]
pub struct Linearization {
    /// The value at the point.
    pub f: State,
    /// Jacobian with respect to the state.
    pub dfdx: StateJacobian,
    /// Jacobian with respect to the forces.
    pub dfdu: InputJacobian,
}

/// The SRB model with its parameters and the inverse inertia precomputed.
#[derive(Clone, Debug)]
pub struct SrbModel {
    params: SrbParams,
    inertia_inv: Matrix3<f64>,
}

impl SrbModel {
    /// A model for `params`. The inertia must be symmetric positive definite.
    pub fn new(params: SrbParams) -> Option<Self> {
        let inertia_inv = params.inertia.try_inverse()?;
        Some(Self {
            params,
            inertia_inv,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &SrbParams {
        &self.params
    }

    /// Total torque about the CoM in the world frame, `Σᵢ rᵢ × fᵢ`.
    fn world_torque(levers: &Levers, u: &Forces) -> Vector3<f64> {
        (0..NLEGS).map(|i| levers[i].cross(&leg_force(u, i))).sum()
    }

    /// `ẋ = f(x, ϑ, u)`.
    pub fn dynamics(&self, x: &State, levers: &Levers, u: &Forces) -> State {
        let theta = block(x, THETA);
        let v = block(x, V);
        let omega = block(x, OMEGA);
        let r = rotation_zyx(&theta);
        let inertia = &self.params.inertia;
        let total_force: Vector3<f64> = (0..NLEGS).map(|i| leg_force(u, i)).sum();
        let gravity = Vector3::new(0.0, 0.0, self.params.gravity);
        let tau = r.transpose() * Self::world_torque(levers, u);
        let omega_dot = self.inertia_inv * (tau - omega.cross(&(inertia * omega)));
        state(
            v,
            euler_rate_matrix(&theta) * omega,
            total_force / self.params.mass - gravity,
            omega_dot,
        )
    }

    /// `f` with its analytic Jacobians:
    ///
    /// - `∂ṗ/∂v = 1`, `∂Θ̇/∂Θ = [∂J⁻¹/∂φ ω, ∂J⁻¹/∂θ ω, 0]`, `∂Θ̇/∂ω = J⁻¹`,
    /// - `∂v̇/∂fᵢ = 1/m`,
    /// - `∂ω̇/∂Θₖ = I⁻¹ (∂R/∂Θₖ)ᵀ τ`, `∂ω̇/∂ω = −I⁻¹ (skew(ω) I − skew(I ω))`,
    /// - `∂ω̇/∂fᵢ = I⁻¹ Rᵀ skew(rᵢ)`.
    pub fn linearize(&self, x: &State, levers: &Levers, u: &Forces) -> Linearization {
        let theta = block(x, THETA);
        let omega = block(x, OMEGA);
        let r = rotation_zyx(&theta);
        let inertia = &self.params.inertia;
        let tau_world = Self::world_torque(levers, u);

        let mut dfdx = StateJacobian::zeros();
        dfdx.fixed_view_mut::<3, 3>(P, V)
            .copy_from(&Matrix3::identity());
        let dj = euler_rate_matrix_partials(&theta);
        for (k, djk) in dj.iter().enumerate() {
            dfdx.fixed_view_mut::<3, 1>(THETA, THETA + k)
                .copy_from(&(djk * omega));
        }
        dfdx.fixed_view_mut::<3, 3>(THETA, OMEGA)
            .copy_from(&euler_rate_matrix(&theta));
        let dr = rotation_zyx_partials(&theta);
        for (k, drk) in dr.iter().enumerate() {
            dfdx.fixed_view_mut::<3, 1>(OMEGA, THETA + k)
                .copy_from(&(self.inertia_inv * drk.transpose() * tau_world));
        }
        let i_omega = inertia * omega;
        dfdx.fixed_view_mut::<3, 3>(OMEGA, OMEGA)
            .copy_from(&(-self.inertia_inv * (skew(&omega) * inertia - skew(&i_omega))));

        let mut dfdu = InputJacobian::zeros();
        let inv_mass = Matrix3::identity() / self.params.mass;
        let i_inv_rt = self.inertia_inv * r.transpose();
        for (i, lever) in levers.iter().enumerate() {
            dfdu.fixed_view_mut::<3, 3>(V, legs::start(i))
                .copy_from(&inv_mass);
            dfdu.fixed_view_mut::<3, 3>(OMEGA, legs::start(i))
                .copy_from(&(i_inv_rt * skew(lever)));
        }
        Linearization {
            f: self.dynamics(x, levers, u),
            dfdx,
            dfdu,
        }
    }

    /// The explicit Euler step `Φ(δ, x, ϑ, u) = x + δ f(x, ϑ, u)`.
    pub fn step_euler(&self, delta: f64, x: &State, levers: &Levers, u: &Forces) -> State {
        x + self.dynamics(x, levers, u) * delta
    }

    /// `Φ` with its Jacobians `∂Φ/∂x = 1 + δ ∂f/∂x`, `∂Φ/∂u = δ ∂f/∂u`.
    pub fn step_euler_linearized(
        &self,
        delta: f64,
        x: &State,
        levers: &Levers,
        u: &Forces,
    ) -> Linearization {
        let lin = self.linearize(x, levers, u);
        Linearization {
            f: x + lin.f * delta,
            dfdx: StateJacobian::identity() + lin.dfdx * delta,
            dfdu: lin.dfdu * delta,
        }
    }

    /// The state derivative caused by an external force `force` (world, N) acting at
    /// `lever` from the CoM: `v̇ = F / m`, `ω̇_B = I_B⁻¹ Rᵀ (r × F)`.
    pub fn external_acceleration(
        &self,
        x: &State,
        force: &Vector3<f64>,
        lever: &Vector3<f64>,
    ) -> State {
        let r = rotation_zyx(&block(x, THETA));
        state(
            Vector3::zeros(),
            Vector3::zeros(),
            force / self.params.mass,
            self.inertia_inv * r.transpose() * lever.cross(force),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model() -> SrbModel {
        SrbModel::new(SrbParams {
            mass: 12.45,
            inertia: Matrix3::new(0.11, 0.001, -0.002, 0.001, 0.28, 0.003, -0.002, 0.003, 0.32),
            gravity: 9.81,
        })
        .unwrap()
    }

    /// A deterministic pseudo-random sequence in [-1, 1] (xorshift), to avoid a dependency.
    fn noise(seed: &mut u64) -> f64 {
        *seed ^= *seed << 13;
        *seed ^= *seed >> 7;
        *seed ^= *seed << 17;
        (*seed as f64 / u64::MAX as f64) * 2.0 - 1.0
    }

    fn rel_err(a: f64, b: f64) -> f64 {
        (a - b).abs() / (1.0 + a.abs().max(b.abs()))
    }

    #[test]
    fn jacobians_match_central_differences() {
        let m = model();
        let mut seed = 0x1234_5678_9abc_def0u64;
        for trial in 0..50 {
            let mut x = State::zeros();
            for k in 0..NX {
                x[k] = noise(&mut seed) * 2.0;
            }
            // Large roll/pitch, away from the gimbal lock.
            x[THETA] = noise(&mut seed) * 1.3;
            x[THETA + 1] = noise(&mut seed) * 1.2;
            let mut u = Forces::zeros();
            for k in 0..NU {
                u[k] = noise(&mut seed) * 80.0;
            }
            let levers: Levers = std::array::from_fn(|_| {
                Vector3::new(noise(&mut seed) * 0.2, noise(&mut seed) * 0.15, -0.27)
            });
            let lin = m.linearize(&x, &levers, &u);
            let h = 1e-6;
            for j in 0..NX {
                let mut e = State::zeros();
                e[j] = h;
                let fd = (m.dynamics(&(x + e), &levers, &u) - m.dynamics(&(x - e), &levers, &u))
                    / (2.0 * h);
                for i in 0..NX {
                    assert!(
                        rel_err(fd[i], lin.dfdx[(i, j)]) < 1e-6,
                        "trial {trial}: df{i}/dx{j}: fd {} vs {}",
                        fd[i],
                        lin.dfdx[(i, j)]
                    );
                }
            }
            for j in 0..NU {
                let mut e = Forces::zeros();
                e[j] = h;
                let fd = (m.dynamics(&x, &levers, &(u + e)) - m.dynamics(&x, &levers, &(u - e)))
                    / (2.0 * h);
                for i in 0..NX {
                    assert!(rel_err(fd[i], lin.dfdu[(i, j)]) < 1e-6, "df{i}/du{j}");
                }
            }
        }
    }

    #[test]
    fn weight_split_over_four_feet_holds_the_body_still() {
        let m = model();
        let mg4 = m.params().mg() / 4.0;
        let levers: Levers = [
            Vector3::new(0.18, -0.13, -0.27),
            Vector3::new(0.18, 0.13, -0.27),
            Vector3::new(-0.18, -0.13, -0.27),
            Vector3::new(-0.18, 0.13, -0.27),
        ];
        let mut u = Forces::zeros();
        for i in 0..NLEGS {
            u[legs::normal(i)] = mg4;
        }
        let x = state(
            Vector3::new(0.0, 0.0, 0.27),
            Vector3::zeros(),
            Vector3::zeros(),
            Vector3::zeros(),
        );
        assert!(m.dynamics(&x, &levers, &u).norm() < 1e-12);
        // And the Euler step leaves the state unchanged.
        assert!((m.step_euler(0.03, &x, &levers, &u) - x).norm() < 1e-12);
    }

    #[test]
    fn euler_step_jacobian_is_identity_plus_delta_dfdx() {
        let m = model();
        let x = state(
            Vector3::zeros(),
            Vector3::new(0.2, -0.1, 0.5),
            Vector3::x(),
            Vector3::new(0.3, 0.1, -0.2),
        );
        let levers: Levers = [Vector3::new(0.1, 0.1, -0.25); NLEGS];
        let u = Forces::from_element(10.0);
        let lin = m.linearize(&x, &levers, &u);
        let step = m.step_euler_linearized(0.03, &x, &levers, &u);
        assert!((step.dfdx - (StateJacobian::identity() + lin.dfdx * 0.03)).norm() < 1e-14);
        assert!((step.f - m.step_euler(0.03, &x, &levers, &u)).norm() < 1e-14);
    }
}
