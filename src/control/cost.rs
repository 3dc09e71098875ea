//! The paper's running cost `r(x, x_des, u) = e_xᵀ P_x e_x + e_uᵀ P_u e_u` with
//! `e_x = x − x_des`, `e_u = u − u_des` and `u_des = (0, 0, m g / 4)` per foot.

use nalgebra::Vector3;

use crate::model::srb::{leg_force, Forces, State, NLEGS, NX};

/// Diagonal weights of the running cost.
#[derive(Clone, Debug, PartialEq)]
pub struct RunningCost {
    /// `diag(P_x)` in state order `[p, Θ, v, ω_B]`.
    pub state_weights: [f64; NX],
    /// `diag(P_u)` per foot, `(f_x, f_y, f_z)`.
    pub force_weights: [f64; 3],
    /// `u_des` per foot: `(0, 0, m g / 4)` (N).
    pub force_reference: Vector3<f64>,
}

impl RunningCost {
    /// Weights with `u_des = (0, 0, m g / 4)`.
    pub fn new(state_weights: [f64; NX], force_weights: [f64; 3], mass: f64, gravity: f64) -> Self {
        Self {
            state_weights,
            force_weights,
            force_reference: Vector3::new(0.0, 0.0, mass * gravity / NLEGS as f64),
        }
    }

    /// `e_xᵀ P_x e_x`.
    pub fn state_term(&self, x: &State, x_des: &State) -> f64 {
        (0..NX)
            .map(|k| self.state_weights[k] * (x[k] - x_des[k]).powi(2))
            .sum()
    }

    /// `e_uᵀ P_u e_u` over all four feet (a swing foot's zero force counts as an error).
    pub fn force_term(&self, u: &Forces) -> f64 {
        (0..NLEGS)
            .map(|i| {
                let e = leg_force(u, i) - self.force_reference;
                (0..3)
                    .map(|k| self.force_weights[k] * e[k] * e[k])
                    .sum::<f64>()
            })
            .sum()
    }

    /// `m g`, the weight `u_des` carries (exact: 4 `u_des,z`).
    pub fn weight(&self) -> f64 {
        self.force_reference.z * NLEGS as f64
    }

    /// `r(x, x_des, u)`.
    pub fn eval(&self, x: &State, x_des: &State, u: &Forces) -> f64 {
        self.state_term(x, x_des) + self.force_term(u)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::legs;

    #[test]
    fn zero_when_standing_on_the_reference_with_ideal_forces() {
        let cost = RunningCost::new([1.0; NX], [1e-3; 3], 12.0, 10.0);
        let x = State::from_element(0.3);
        let mut u = Forces::zeros();
        for i in 0..NLEGS {
            u[legs::normal(i)] = 30.0;
        }
        assert_eq!(cost.eval(&x, &x, &u), 0.0);
        let mut x2 = x;
        x2[2] += 0.1;
        assert!((cost.eval(&x2, &x, &u) - 0.01).abs() < 1e-12);
        // A swing foot (zero force) costs (m g / 4)² P_u,z.
        u[2] = 0.0;
        assert!((cost.force_term(&u) - 900.0 * 1e-3).abs() < 1e-9);
    }
}
