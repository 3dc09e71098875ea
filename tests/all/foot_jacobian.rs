//! Each leg's 3×3 foot Jacobian matches central finite differences of the foot position.

use nalgebra::Vector3;
use quadlab::model::legs;
use quadlab::plant::mujoco::MujocoPlant;

const SCENE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/mjcf/scene_flat.xml");

#[test]
fn foot_jacobians_match_finite_differences() {
    let mut plant = MujocoPlant::load(SCENE).unwrap();
    let base = Vector3::new(0.1, -0.2, 0.4);
    // A tilted, yawed base and a non-nominal leg pose.
    let quat = {
        let (r, p, y) = (0.2f64, -0.15f64, 0.7f64);
        let q = nalgebra::UnitQuaternion::from_euler_angles(r, p, y);
        [q.w, q.i, q.j, q.k]
    };
    let q0: [f64; 12] = [
        0.1, 0.7, -1.5, -0.2, 1.0, -2.0, 0.05, 0.8, -1.6, 0.3, 1.1, -1.2,
    ];
    plant.set_configuration(base, quat, &q0);
    let jacobians: Vec<_> = plant.state().feet.iter().map(|f| f.jacobian).collect();
    let h = 1e-6;
    for leg in 0..4 {
        for k in 0..3 {
            let mut qp = q0;
            let mut qm = q0;
            qp[legs::index(leg, k)] += h;
            qm[legs::index(leg, k)] -= h;
            plant.set_configuration(base, quat, &qp);
            let fp = plant.state().feet[leg].position;
            plant.set_configuration(base, quat, &qm);
            let fm = plant.state().feet[leg].position;
            let fd = (fp - fm) / (2.0 * h);
            let err = (fd - jacobians[leg].column(k)).norm();
            assert!(err < 1e-6, "leg {leg} joint {k}: |fd − J| = {err}");
            // The other legs' joints do not move this foot.
            plant.set_configuration(base, quat, &q0);
            let at_q0 = plant.state().feet[leg].position;
            let other = (leg + 1) % 4;
            let mut q = q0;
            q[legs::index(other, k)] += 0.1;
            plant.set_configuration(base, quat, &q);
            let moved = (plant.state().feet[leg].position - at_q0).norm();
            assert!(
                moved < 1e-12,
                "leg {leg} foot moved {moved} m by leg {other}'s joint"
            );
        }
    }
    // And the Jacobian is not trivially zero.
    assert!(jacobians.iter().all(|j| j.norm() > 0.1));
}

#[test]
fn foot_velocity_matches_the_motion_of_the_foot() {
    let mut plant = MujocoPlant::load(SCENE).unwrap();
    // Lift the robot clear of the floor and swing FL's thigh with a constant torque.
    let q0 = plant.state().joint_positions;
    plant.set_configuration(Vector3::new(0.0, 0.0, 1.0), [1.0, 0.0, 0.0, 0.0], &q0);
    let mut tau = [0.0; 12];
    tau[4] = 10.0;
    for _ in 0..20 {
        plant.step_torques(&tau).unwrap();
    }
    let before = plant.state().feet[1].position;
    plant.step_torques(&tau).unwrap();
    let s = plant.state();
    assert!(!s.feet[1].contact);
    // MuJoCo's Euler step moves positions with the new velocity: Δp ≈ dt · v.
    let fd = (s.feet[1].position - before) / plant.timestep();
    let v = s.feet[1].velocity;
    assert!(v.norm() > 0.1, "foot speed {}", v.norm());
    assert!((fd - v).norm() < 0.02 * v.norm(), "fd {fd} vs v {v}");
}
