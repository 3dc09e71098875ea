//! Plant-side model mismatch: changes applied to the MuJoCo model when it is loaded, so the
//! simulated robot differs from the one the controller plans for.

use nalgebra::{Matrix3, SymmetricEigen, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::model::params::parallel_axis;
use crate::range::RangeError;

/// Model mismatch. The physical fields change the simulated robot when the MJCF is loaded;
/// the controller keeps planning with the nominal model's SRB parameters, so they are true
/// mismatch. `latency_ticks` delays the actuation; `srb_mass` / `srb_inertia_scale` change
/// what the controller plans with instead.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Mismatch {
    /// Extra mass rigidly attached to the trunk (kg, ≥ 0).
    pub payload_mass: f64,
    /// Where the payload sits, trunk frame (m).
    pub payload_offset: [f64; 3],
    /// Scale of every leg body's mass (hip, thigh, calf), > 0.
    pub link_mass_scale: f64,
    /// Scale of every leg body's inertia, > 0.
    pub link_inertia_scale: f64,
    /// Sliding friction of the foot geoms (unset: the MJCF's).
    pub foot_friction: Option<f64>,
    /// Sliding friction of the floor (unset: the MJCF's).
    pub floor_friction: Option<f64>,
    /// Scale of the motor torque limits, > 0.
    pub torque_limit_scale: f64,
    /// Scale of every leg joint's viscous damping, ≥ 0.
    pub joint_damping_scale: f64,
    /// Scale of every leg joint's dry friction (friction loss), ≥ 0.
    pub joint_friction_scale: f64,
    /// Joint speed at which a motor's torque falls to zero (rad/s, > 0): the torque along
    /// the motion falls linearly from the limit at rest (the DC motor's torque–speed line;
    /// the A1's joints reach ≈ 21 rad/s). Unset: no speed limit.
    pub motor_speed_limit: Option<f64>,
    /// Physics steps between a leg command and its application (actuation latency).
    pub latency_ticks: usize,
    /// Controller-side SRB mass override (kg); unset: the nominal model's.
    pub srb_mass: Option<f64>,
    /// Controller-side scale of the SRB inertia, > 0.
    pub srb_inertia_scale: f64,
}

impl Default for Mismatch {
    fn default() -> Self {
        Self {
            payload_mass: 0.0,
            payload_offset: [0.0; 3],
            link_mass_scale: 1.0,
            link_inertia_scale: 1.0,
            foot_friction: None,
            floor_friction: None,
            torque_limit_scale: 1.0,
            joint_damping_scale: 1.0,
            joint_friction_scale: 1.0,
            motor_speed_limit: None,
            latency_ticks: 0,
            srb_mass: None,
            srb_inertia_scale: 1.0,
        }
    }
}

impl Mismatch {
    /// Whether this changes nothing on the plant side.
    pub fn is_nominal_plant(&self) -> bool {
        let d = Self::default();
        self.payload_mass == d.payload_mass
            && self.link_mass_scale == d.link_mass_scale
            && self.link_inertia_scale == d.link_inertia_scale
            && self.foot_friction.is_none()
            && self.floor_friction.is_none()
            && self.torque_limit_scale == d.torque_limit_scale
            && self.joint_damping_scale == d.joint_damping_scale
            && self.joint_friction_scale == d.joint_friction_scale
            && self.motor_speed_limit.is_none()
    }

    /// Checks ranges: the first value out of its range, as a [`RangeError`].
    pub fn check(&self) -> Result<(), RangeError> {
        let positive = |v: f64| v.is_finite() && v > 0.0;
        if !(self.payload_mass.is_finite() && self.payload_mass >= 0.0 && self.payload_mass <= 50.0)
        {
            return Err(RangeError::new(
                "payload_mass",
                "[0, 50] kg",
                self.payload_mass.to_string(),
            ));
        }
        if !self.payload_offset.iter().all(|v| (-1.0..=1.0).contains(v)) {
            return Err(RangeError::new(
                "payload_offset",
                "each within ±1 m",
                format!("{:?}", self.payload_offset),
            ));
        }
        for (field, v) in [
            ("link_mass_scale", self.link_mass_scale),
            ("link_inertia_scale", self.link_inertia_scale),
            ("torque_limit_scale", self.torque_limit_scale),
            ("srb_inertia_scale", self.srb_inertia_scale),
        ] {
            if !positive(v) {
                return Err(RangeError::new(field, "> 0", v.to_string()));
            }
        }
        for (field, v) in [
            ("joint_damping_scale", self.joint_damping_scale),
            ("joint_friction_scale", self.joint_friction_scale),
        ] {
            if !(v.is_finite() && (0.0..=100.0).contains(&v)) {
                return Err(RangeError::new(field, "[0, 100]", v.to_string()));
            }
        }
        if self.latency_ticks > 1000 {
            return Err(RangeError::new(
                "latency_ticks",
                "0..=1000",
                self.latency_ticks.to_string(),
            ));
        }
        for (field, v) in [
            ("foot_friction", self.foot_friction),
            ("floor_friction", self.floor_friction),
            ("srb_mass", self.srb_mass),
            ("motor_speed_limit", self.motor_speed_limit),
        ] {
            if let Some(v) = v {
                if !positive(v) {
                    return Err(RangeError::new(field, "> 0", v.to_string()));
                }
            }
        }
        Ok(())
    }
}

/// A body's inertial in its own frame: mass, CoM, principal moments and their frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertial {
    /// Mass (kg).
    pub mass: f64,
    /// CoM in the body frame (m).
    pub com: Vector3<f64>,
    /// Principal moments (kg·m²).
    pub principal: Vector3<f64>,
    /// Orientation of the principal axes in the body frame.
    pub axes: UnitQuaternion<f64>,
}

impl Inertial {
    /// The inertia tensor about the CoM, body frame.
    pub fn tensor(&self) -> Matrix3<f64> {
        let r = self.axes.to_rotation_matrix();
        r.matrix() * Matrix3::from_diagonal(&self.principal) * r.matrix().transpose()
    }
}

/// The body with a point mass `mass` added at `at` (body frame): new mass, CoM, and the
/// principal decomposition of `I_b + m_b P(c_b − c) + m P(at − c)` about the new CoM `c`.
pub fn add_point_mass(body: &Inertial, mass: f64, at: &Vector3<f64>) -> Inertial {
    let total = body.mass + mass;
    if mass <= 0.0 {
        return *body;
    }
    let com = (body.com * body.mass + at * mass) / total;
    let tensor = body.tensor()
        + parallel_axis(&(body.com - com)) * body.mass
        + parallel_axis(&(at - com)) * mass;
    let eigen = SymmetricEigen::new((tensor + tensor.transpose()) * 0.5);
    let mut axes = eigen.eigenvectors;
    if axes.determinant() < 0.0 {
        let flipped = -axes.column(2);
        axes.set_column(2, &flipped);
    }
    Inertial {
        mass: total,
        com,
        principal: eigen.eigenvalues,
        axes: UnitQuaternion::from_matrix(&axes),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_point_mass_shifts_the_com_and_adds_its_parallel_axis_inertia() {
        let body = Inertial {
            mass: 4.0,
            com: Vector3::zeros(),
            principal: Vector3::new(0.02, 0.04, 0.05),
            axes: UnitQuaternion::identity(),
        };
        let out = add_point_mass(&body, 1.0, &Vector3::new(0.1, 0.0, 0.05));
        assert_eq!(out.mass, 5.0);
        assert!((out.com - Vector3::new(0.02, 0.0, 0.01)).norm() < 1e-12);
        // The tensor about the new CoM equals the direct sum, whatever the principal axes.
        let d0 = -out.com;
        let d1 = Vector3::new(0.1, 0.0, 0.05) - out.com;
        let expected = body.tensor() + parallel_axis(&d0) * 4.0 + parallel_axis(&d1) * 1.0;
        assert!((out.tensor() - expected).norm() < 1e-12);
        assert!(out.principal.iter().all(|m| *m > 0.0));
    }

    #[test]
    fn ranges_are_checked() {
        let m = Mismatch {
            link_mass_scale: 0.0,
            ..Mismatch::default()
        };
        assert_eq!(m.check().unwrap_err().field, "link_mass_scale");
        let m = Mismatch {
            joint_friction_scale: -1.0,
            ..Mismatch::default()
        };
        assert_eq!(m.check().unwrap_err().field, "joint_friction_scale");
        assert!(Mismatch::default().is_nominal_plant());
    }
}
