//! Rotations for the SRB model: ZYX Euler angles `Θ = [φ, θ, ψ]` (roll, pitch, yaw) and
//! the small helpers that the dynamics and its Jacobians are written with.

use nalgebra::{Matrix3, Vector3};

/// The cross-product matrix: `skew(a) b = a × b`.
pub fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// Elementary rotation about x by `phi`: `Rx(φ)`.
pub fn rot_x(phi: f64) -> Matrix3<f64> {
    let (s, c) = phi.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

/// Elementary rotation about y by `theta`: `Ry(θ)`.
pub fn rot_y(theta: f64) -> Matrix3<f64> {
    let (s, c) = theta.sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

/// Elementary rotation about z by `psi`: `Rz(ψ)`.
pub fn rot_z(psi: f64) -> Matrix3<f64> {
    let (s, c) = psi.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// Derivative of `Rx(φ)` with respect to φ.
fn d_rot_x(phi: f64) -> Matrix3<f64> {
    let (s, c) = phi.sin_cos();
    Matrix3::new(0.0, 0.0, 0.0, 0.0, -s, -c, 0.0, c, -s)
}

/// Derivative of `Ry(θ)` with respect to θ.
fn d_rot_y(theta: f64) -> Matrix3<f64> {
    let (s, c) = theta.sin_cos();
    Matrix3::new(-s, 0.0, c, 0.0, 0.0, 0.0, -c, 0.0, -s)
}

/// Derivative of `Rz(ψ)` with respect to ψ.
fn d_rot_z(psi: f64) -> Matrix3<f64> {
    let (s, c) = psi.sin_cos();
    Matrix3::new(-s, -c, 0.0, c, -s, 0.0, 0.0, 0.0, 0.0)
}

/// Body-to-world rotation `R = Rz(ψ) Ry(θ) Rx(φ)` for `Θ = [φ, θ, ψ]` (the full rotation,
/// no small-angle shortcut).
pub fn rotation_zyx(theta: &Vector3<f64>) -> Matrix3<f64> {
    rot_z(theta.z) * rot_y(theta.y) * rot_x(theta.x)
}

/// Partial derivatives `[∂R/∂φ, ∂R/∂θ, ∂R/∂ψ]` of [`rotation_zyx`].
pub fn rotation_zyx_partials(theta: &Vector3<f64>) -> [Matrix3<f64>; 3] {
    let (rx, ry, rz) = (rot_x(theta.x), rot_y(theta.y), rot_z(theta.z));
    [
        rz * ry * d_rot_x(theta.x),
        rz * d_rot_y(theta.y) * rx,
        d_rot_z(theta.z) * ry * rx,
    ]
}

/// ZYX Euler angles `[φ, θ, ψ]` of a rotation matrix, with θ in [−π/2, π/2] and φ, ψ in
/// (−π, π].
pub fn euler_zyx(r: &Matrix3<f64>) -> Vector3<f64> {
    let pitch = (-r[(2, 0)]).clamp(-1.0, 1.0).asin();
    let roll = r[(2, 1)].atan2(r[(2, 2)]);
    let yaw = r[(1, 0)].atan2(r[(0, 0)]);
    Vector3::new(roll, pitch, yaw)
}

/// The matrix `J⁻¹(Θ)` that maps body angular velocity to Euler-angle rates,
/// `Θ̇ = J⁻¹(Θ) ω_B`:
///
/// ```text
/// φ̇ = ω_x + sin φ tan θ ω_y + cos φ tan θ ω_z
/// θ̇ =        cos φ       ω_y − sin φ       ω_z
/// ψ̇ =       (sin φ ω_y + cos φ ω_z) / cos θ
/// ```
///
/// Singular at θ = ±π/2 (the ZYX gimbal lock), which a walking trunk never reaches.
pub fn euler_rate_matrix(theta: &Vector3<f64>) -> Matrix3<f64> {
    let (sp, cp) = theta.x.sin_cos();
    let (st, ct) = theta.y.sin_cos();
    let tt = st / ct;
    Matrix3::new(1.0, sp * tt, cp * tt, 0.0, cp, -sp, 0.0, sp / ct, cp / ct)
}

/// Partial derivatives `[∂J⁻¹/∂φ, ∂J⁻¹/∂θ]` of [`euler_rate_matrix`] (it does not depend
/// on ψ).
pub fn euler_rate_matrix_partials(theta: &Vector3<f64>) -> [Matrix3<f64>; 2] {
    let (sp, cp) = theta.x.sin_cos();
    let (st, ct) = theta.y.sin_cos();
    let tt = st / ct;
    let sec2 = 1.0 / (ct * ct);
    let d_phi = Matrix3::new(
        0.0,
        cp * tt,
        -sp * tt,
        0.0,
        -sp,
        -cp,
        0.0,
        cp / ct,
        -sp / ct,
    );
    let d_theta = Matrix3::new(
        0.0,
        sp * sec2,
        cp * sec2,
        0.0,
        0.0,
        0.0,
        0.0,
        sp * st * sec2,
        cp * st * sec2,
    );
    [d_phi, d_theta]
}

/// Wraps an angle to (−π, π].
pub fn wrap_angle(a: f64) -> f64 {
    let two_pi = std::f64::consts::TAU;
    let mut w = a % two_pi;
    if w > std::f64::consts::PI {
        w -= two_pi;
    } else if w <= -std::f64::consts::PI {
        w += two_pi;
    }
    w
}

/// The angle equal to `a` modulo 2π that is closest to `reference` (for continuous yaw).
pub fn unwrap_near(a: f64, reference: f64) -> f64 {
    reference + wrap_angle(a - reference)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn euler_round_trip_at_large_angles() {
        for theta in [
            Vector3::new(0.3, -0.4, 2.5),
            Vector3::new(-1.2, 1.1, -3.0),
            Vector3::new(0.0, 0.0, 0.0),
        ] {
            let back = euler_zyx(&rotation_zyx(&theta));
            assert!((back - theta).norm() < 1e-12, "{theta} -> {back}");
        }
    }

    #[test]
    fn euler_rates_match_rotation_derivative() {
        // Ṙ = R skew(ω_B): check that Θ̇ = J⁻¹ ω_B reproduces it by finite differences.
        let theta = Vector3::new(0.4, -0.7, 1.3);
        let omega = Vector3::new(0.5, -1.2, 0.8);
        let theta_dot = euler_rate_matrix(&theta) * omega;
        let h = 1e-6;
        let r_dot = (rotation_zyx(&(theta + theta_dot * h))
            - rotation_zyx(&(theta - theta_dot * h)))
            / (2.0 * h);
        let expected = rotation_zyx(&theta) * skew(&omega);
        assert!((r_dot - expected).norm() < 1e-8);
    }

    #[test]
    fn partials_match_finite_differences() {
        let theta = Vector3::new(0.9, 0.6, -2.0);
        let h = 1e-6;
        let dr = rotation_zyx_partials(&theta);
        let dj = euler_rate_matrix_partials(&theta);
        for k in 0..3 {
            let mut e = Vector3::zeros();
            e[k] = h;
            let fd = (rotation_zyx(&(theta + e)) - rotation_zyx(&(theta - e))) / (2.0 * h);
            assert!((fd - dr[k]).norm() < 1e-8, "dR/dΘ{k}");
            if k < 2 {
                let fd =
                    (euler_rate_matrix(&(theta + e)) - euler_rate_matrix(&(theta - e))) / (2.0 * h);
                assert!((fd - dj[k]).norm() < 1e-7, "dJ/dΘ{k}");
            }
        }
    }

    #[test]
    fn unwrap_keeps_yaw_continuous() {
        assert!((unwrap_near(-3.1, 3.1) - (-3.1 + std::f64::consts::TAU)).abs() < 1e-12);
        assert!((unwrap_near(0.2, 0.1) - 0.2).abs() < 1e-12);
    }
}
