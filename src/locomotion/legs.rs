//! Stance legs: `τ = −Jᵀ f` turns a planned ground reaction force `f` on the foot into the
//! leg's joint torques (the leg pushes on the ground with `−f`), clamped to the motor limit.

use nalgebra::{Matrix3, Vector3};

/// Joint torques of a stance leg exerting the ground reaction force `force` (world frame).
pub fn stance_torques(jacobian: &Matrix3<f64>, force: &Vector3<f64>) -> Vector3<f64> {
    -(jacobian.transpose() * force)
}

/// Clamps each torque to its joint's `[min, max]`.
pub fn clamp_torques(tau: Vector3<f64>, limits: [[f64; 2]; 3]) -> Vector3<f64> {
    Vector3::from_fn(|k, _| tau[k].clamp(limits[k][0], limits[k][1]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_joint_torques_produce_the_force_through_the_jacobian() {
        // A leg whose Jacobian is a pure rotation: Jᵀ f recovers the force components.
        let j = crate::model::rotation::rot_y(0.4);
        let f = Vector3::new(3.0, -2.0, 40.0);
        let tau = stance_torques(&j, &f);
        // The force the foot exerts on the ground through τ is J^{-T} τ = −f.
        let back = j.transpose().try_inverse().unwrap() * tau;
        assert!((back + f).norm() < 1e-12);
        assert_eq!(
            clamp_torques(
                Vector3::new(50.0, -40.0, 1.0),
                [[-33.5, 33.5], [-20.0, 30.0], [-1.0, 0.5]]
            ),
            Vector3::new(33.5, -20.0, 0.5)
        );
    }
}
