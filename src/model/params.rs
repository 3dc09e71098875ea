//! SRB parameters (mass, inertia) derived from a robot's bodies, never hard-coded.

use nalgebra::{Matrix3, Vector3};

/// Standard gravity used across quadlab (m/s²), matching the MJCF's `gravity`.
pub const GRAVITY: f64 = 9.81;

/// One body's inertial properties in the world frame at a given pose.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyInertial {
    /// Body name (for reports).
    pub name: String,
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the world frame (m).
    pub com: Vector3<f64>,
    /// Inertia about the body's own CoM, expressed in the world frame (kg·m²).
    pub inertia: Matrix3<f64>,
}

/// The single-rigid-body parameters the controllers plan with.
#[derive(Clone, Debug, PartialEq)]
pub struct SrbParams {
    /// Total mass `m` (kg).
    pub mass: f64,
    /// Composite inertia `I_B` about the CoM, in the trunk (body) frame (kg·m²).
    pub inertia: Matrix3<f64>,
    /// Gravitational acceleration magnitude `g` (m/s²).
    pub gravity: f64,
}

impl SrbParams {
    /// Composite parameters of `bodies` (world-frame inertials at one pose), with the
    /// inertia rotated into the frame whose world orientation is `trunk_rotation`:
    /// `I_B = Rᵀ (Σᵢ Iᵢ + mᵢ (|dᵢ|² 1 − dᵢ dᵢᵀ)) R`, `dᵢ = cᵢ − c`, `c = Σ mᵢ cᵢ / m`.
    pub fn composite(bodies: &[BodyInertial], trunk_rotation: &Matrix3<f64>) -> Self {
        let mass: f64 = bodies.iter().map(|b| b.mass).sum();
        let com = composite_com(bodies);
        let mut inertia = Matrix3::zeros();
        for b in bodies {
            let d = b.com - com;
            inertia += b.inertia + parallel_axis(&d) * b.mass;
        }
        let inertia = trunk_rotation.transpose() * inertia * trunk_rotation;
        Self {
            mass,
            inertia: (inertia + inertia.transpose()) * 0.5,
            gravity: GRAVITY,
        }
    }

    /// The weight `m g` (N).
    pub fn mg(&self) -> f64 {
        self.mass * self.gravity
    }

    /// The weight vector `m g` (N), pointing up: the total force that holds the body.
    pub fn weight(&self) -> Vector3<f64> {
        Vector3::new(0.0, 0.0, self.mg())
    }
}

/// `|d|² 1 − d dᵀ`: the parallel-axis term per unit mass for an offset `d`.
pub fn parallel_axis(d: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::identity() * d.dot(d) - d * d.transpose()
}

/// Centre of mass of a set of bodies (world frame).
pub fn composite_com(bodies: &[BodyInertial]) -> Vector3<f64> {
    let mass: f64 = bodies.iter().map(|b| b.mass).sum();
    bodies.iter().map(|b| b.com * b.mass).sum::<Vector3<f64>>() / mass
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_point_masses_give_parallel_axis_inertia() {
        let point = |x: f64| BodyInertial {
            name: "p".into(),
            mass: 1.0,
            com: Vector3::new(x, 0.0, 0.0),
            inertia: Matrix3::zeros(),
        };
        let p = SrbParams::composite(&[point(-1.0), point(1.0)], &Matrix3::identity());
        assert_eq!(p.mass, 2.0);
        assert!((p.inertia - Matrix3::from_diagonal(&Vector3::new(0.0, 2.0, 2.0))).norm() < 1e-12);
    }
}
