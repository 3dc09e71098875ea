//! Coulomb friction cone: the set of contact forces a foot can exert.

use nalgebra::Vector3;

/// The force with its normal part clamped to `[0, fz_max]` and its tangential part scaled
/// into `‖(f_x, f_y)‖ ≤ μ f_z` (direction kept).
pub fn project_to_cone(f: Vector3<f64>, mu: f64, fz_max: f64) -> Vector3<f64> {
    let fz = f.z.clamp(0.0, fz_max);
    let limit = mu * fz;
    let t = f.xy().norm();
    let scale = if t > limit { limit / t } else { 1.0 };
    Vector3::new(f.x * scale, f.y * scale, fz)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forces_land_on_the_cone() {
        let p = project_to_cone(Vector3::new(30.0, 40.0, 100.0), 0.3, 150.0);
        assert!((p.xy().norm() - 30.0).abs() < 1e-12 && p.z == 100.0);
        assert!((p.x / p.y - 0.75).abs() < 1e-12, "direction kept");
        assert_eq!(
            project_to_cone(Vector3::new(1.0, 0.0, -5.0), 0.3, 150.0),
            Vector3::zeros()
        );
        assert_eq!(
            project_to_cone(Vector3::new(0.0, 0.0, 200.0), 0.3, 150.0).z,
            150.0
        );
        let inside = Vector3::new(1.0, -2.0, 50.0);
        assert_eq!(project_to_cone(inside, 0.3, 150.0), inside);
    }
}
