//! The robot as the controller expects it to be when its next command acts: under a known
//! actuation delay `L` (`controller.latency_s`) the force planner and the leg stack both act
//! on this prediction, not on the state seen. The trunk is the SRB model's prediction
//! ([`crate::control::delay::DelayCompensator::predict`]); the legs are rolled forward at
//! their measured speeds:
//!
//! ```text
//! q̂ = q + q̇ L                      joints
//! p̂_foot = p_foot + v_foot L       feet in the air (a foot in contact stays where it is)
//! ```
//!
//! and a foot in the air whose predicted centre is at or below its resting height on the
//! ground is taken to be in contact then, so measured contact (`gait.contact`) does not
//! hold back a landing the delay hides.
//!
//! The Jacobians are the ones at the pose seen (20 ms of swing turns them by a few degrees).
//! The gait clock stays at `t`: on the design seeds (100–109 of `trot_randomized`), reading
//! it at `t + L` as well cost more at 20 ms (0.314 ± 0.026 against 0.206 ± 0.017 per tick)
//! and completed 7 of 10 runs at 30 ms against 10 of 10 (`studies/latency_design.toml`).

use nalgebra::{Rotation3, UnitQuaternion};

use crate::model::rotation::rotation_zyx;
use crate::model::srb::{self, State, OMEGA, P, THETA, V};
use crate::plant::RobotState;

/// `state` moved `latency` s ahead, its trunk at the predicted SRB state `x`; `rest(x, y)`
/// is the height of a foot's centre resting on the ground there.
pub fn ahead(
    state: &RobotState,
    x: &State,
    latency: f64,
    rest: impl Fn(f64, f64) -> f64,
) -> RobotState {
    let mut ahead = state.clone();
    let dp = srb::block(x, P) - state.com_position;
    let dv = srb::block(x, V) - state.com_velocity;
    ahead.time += latency;
    ahead.com_position += dp;
    ahead.trunk_position += dp;
    ahead.com_velocity += dv;
    ahead.trunk_velocity += dv;
    ahead.euler = srb::block(x, THETA);
    ahead.rotation = rotation_zyx(&ahead.euler);
    let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(ahead.rotation));
    ahead.trunk_quaternion = [q.w, q.i, q.j, q.k];
    ahead.omega_body = srb::block(x, OMEGA);
    for (q, qd) in ahead
        .joint_positions
        .iter_mut()
        .zip(&state.joint_velocities)
    {
        *q += qd * latency;
    }
    for foot in ahead.feet.iter_mut().filter(|f| !f.contact) {
        foot.position += foot.velocity * latency;
        foot.contact = foot.position.z <= rest(foot.position.x, foot.position.y);
    }
    ahead
}

#[cfg(test)]
mod tests {
    use nalgebra::{Matrix3, Vector3};

    use super::*;

    #[test]
    fn the_trunk_takes_the_prediction_and_only_airborne_feet_move() {
        let mut state = RobotState {
            com_position: Vector3::new(0.0, 0.0, 0.26),
            rotation: Matrix3::identity(),
            trunk_quaternion: [1.0, 0.0, 0.0, 0.0],
            ..Default::default()
        };
        state.joint_velocities[4] = 2.0;
        state.joint_positions[4] = 0.9;
        for (leg, foot) in state.feet.iter_mut().enumerate() {
            foot.velocity = Vector3::new(1.0, 0.0, 0.5);
            foot.contact = leg != 1;
        }
        // A third foot 5 mm up, coming down at 0.5 m/s: on the ground within 20 ms.
        state.feet[2].contact = false;
        state.feet[2].position.z = 0.005;
        state.feet[2].velocity.z = -0.5;
        let x = srb::state(
            Vector3::new(0.01, 0.0, 0.25),
            Vector3::new(0.0, 0.1, 0.0),
            Vector3::new(0.5, 0.0, -0.1),
            Vector3::new(0.0, 0.2, 0.0),
        );
        let a = ahead(&state, &x, 0.02, |_, _| 0.0);
        assert!((a.time - 0.02).abs() < 1e-15);
        assert_eq!(a.com_position, Vector3::new(0.01, 0.0, 0.25));
        assert!((a.trunk_position - Vector3::new(0.01, 0.0, -0.01)).norm() < 1e-15);
        assert_eq!(a.com_velocity, Vector3::new(0.5, 0.0, -0.1));
        assert!((a.rotation - rotation_zyx(&Vector3::new(0.0, 0.1, 0.0))).norm() < 1e-15);
        // A pitch of 0.1 rad about y: w = cos 0.05, y = sin 0.05.
        assert!((a.trunk_quaternion[0] - 0.05f64.cos()).abs() < 1e-12);
        assert!((a.trunk_quaternion[2] - 0.05f64.sin()).abs() < 1e-12);
        assert_eq!(a.omega_body, Vector3::new(0.0, 0.2, 0.0));
        assert!((a.joint_positions[4] - 0.94).abs() < 1e-12);
        assert_eq!(a.joint_positions[0], 0.0);
        assert_eq!(a.feet[0].position, Vector3::zeros(), "a planted foot stays");
        assert!((a.feet[1].position - Vector3::new(0.02, 0.0, 0.01)).norm() < 1e-15);
        assert!(!a.feet[1].contact, "rising, it stays in the air");
        assert!((a.feet[2].position.z + 0.005).abs() < 1e-15);
        assert!(
            a.feet[2].contact,
            "predicted on the ground when the command acts"
        );
    }
}
