//! The A1 model loads, and its mass, composite inertia, joint ranges and actuator limits
//! match A1_FACTS.md (computed here independently from the fact table).
#![allow(clippy::approx_constant)] // the fact table's joint limits, as written there

use nalgebra::{Matrix3, Vector3};
use quadlab::model::rotation::rot_y;
use quadlab::plant::mujoco::{FootRule, MujocoPlant};

const SCENE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/mjcf/scene_flat.xml");

/// (mass, com in body frame, principal inertia) from A1_FACTS.md.
struct Fact {
    mass: f64,
    com: Vector3<f64>,
    inertia: Vector3<f64>,
}

/// Composite mass and inertia about the CoM at the stand pose (0, 0.9, −1.8), computed
/// from the fact table with the kinematic offsets (trunk frame = world frame at stand).
fn expected_from_facts() -> (f64, Matrix3<f64>) {
    let mut bodies: Vec<(f64, Vector3<f64>, Matrix3<f64>)> = Vec::new();
    let mut add = |f: &Fact, origin: Vector3<f64>, r: Matrix3<f64>| {
        bodies.push((
            f.mass,
            origin + r * f.com,
            r * Matrix3::from_diagonal(&f.inertia) * r.transpose(),
        ));
    };
    add(
        &Fact {
            mass: 4.713,
            com: Vector3::new(0.0, 0.0041, -0.0005),
            inertia: Vector3::new(0.01585, 0.0378, 0.04565),
        },
        Vector3::zeros(),
        Matrix3::identity(),
    );
    for (sx, sy) in [(1.0, -1.0), (1.0, 1.0), (-1.0, -1.0), (-1.0, 1.0)] {
        let hip = Vector3::new(0.183 * sx, 0.047 * sy, 0.0);
        add(
            &Fact {
                mass: 0.696,
                com: Vector3::new(-0.0033, -0.0006 * sy, 0.0),
                inertia: Vector3::new(8.08e-4, 5.53e-4, 4.69e-4),
            },
            hip,
            Matrix3::identity(),
        );
        let thigh = hip + Vector3::new(0.0, 0.08505 * sy, 0.0);
        let r_thigh = rot_y(0.9);
        add(
            &Fact {
                mass: 1.013,
                com: Vector3::new(-0.0032, -0.0223 * sy, -0.0273),
                inertia: Vector3::new(5.56e-3, 5.14e-3, 1.34e-3),
            },
            thigh,
            r_thigh,
        );
        let calf = thigh + r_thigh * Vector3::new(0.0, 0.0, -0.2);
        add(
            &Fact {
                mass: 0.226,
                com: Vector3::new(0.0047, 0.0, -0.132),
                inertia: Vector3::new(3.40e-3, 3.39e-3, 3.5e-5),
            },
            calf,
            rot_y(0.9 - 1.8),
        );
    }
    let mass: f64 = bodies.iter().map(|b| b.0).sum();
    let com = bodies.iter().map(|b| b.1 * b.0).sum::<Vector3<f64>>() / mass;
    let mut inertia = Matrix3::zeros();
    for (m, c, i) in &bodies {
        let d = c - com;
        inertia += i + *m * (Matrix3::identity() * d.dot(&d) - d * d.transpose());
    }
    (mass, inertia)
}

#[test]
fn total_mass_and_composite_inertia_match_the_facts() {
    let plant = MujocoPlant::load(SCENE).expect("scene loads");
    let srb = plant.srb_params();
    let (mass, inertia) = expected_from_facts();
    assert!((mass - 12.453).abs() < 1e-9, "fact table sums to {mass}");
    assert!(
        (srb.mass - mass).abs() / mass < 0.01,
        "model mass {} vs facts {mass}",
        srb.mass
    );
    for i in 0..3 {
        let rel = (srb.inertia[(i, i)] - inertia[(i, i)]).abs() / inertia[(i, i)];
        assert!(
            rel < 0.01,
            "I[{i}{i}] model {} vs facts {}",
            srb.inertia[(i, i)],
            inertia[(i, i)]
        );
    }
    let off = (srb.inertia - Matrix3::from_diagonal(&srb.inertia.diagonal()))
        .abs()
        .max();
    let off_expected = (inertia - Matrix3::from_diagonal(&inertia.diagonal()))
        .abs()
        .max();
    assert!(
        (off - off_expected).abs() < 0.01 * inertia[(0, 0)],
        "off-diagonal {off} vs {off_expected}"
    );
    assert!((srb.gravity - 9.81).abs() < 1e-12);
}

#[test]
fn joint_ranges_and_actuator_limits_are_as_specified() {
    let mut plant = MujocoPlant::load(SCENE).expect("scene loads");
    let info = plant.info().unwrap();
    assert_eq!(info.joints.len(), 12);
    for (name, range) in &info.joints {
        let expected = if name.ends_with("_hip_joint") {
            [-0.8029, 0.8029]
        } else if name.ends_with("_thigh_joint") {
            [-1.0472, 4.1888]
        } else if name.ends_with("_calf_joint") {
            [-2.6965, -0.9163]
        } else {
            panic!("unexpected joint {name}")
        };
        assert_eq!(*range, expected, "{name}");
    }
    assert_eq!(info.actuators.len(), 12);
    for (name, joint, _, limits) in &info.actuators {
        assert_eq!(*limits, [-33.5, 33.5], "{name} on {joint}");
    }
    assert_eq!(info.timestep, 0.002);
    // The stand keyframe puts the feet on the floor (foot radius 0.02 m).
    for foot in &info.feet {
        let z = foot.position.z;
        assert!((z - 0.02).abs() < 2e-3, "{} at height {z}", foot.point);
        assert_eq!(foot.rule, FootRule::FootSite, "{}", foot.leg);
        assert_eq!(foot.point, format!("site `{}_foot`", foot.leg));
    }
    assert!((info.stand_height - 0.2687).abs() < 1e-9);
}

#[test]
fn torques_are_clamped_to_the_motor_limits() {
    let mut plant = MujocoPlant::load(SCENE).unwrap();
    // A huge hip torque on one leg, lifted robot so the floor does not interfere.
    plant.set_configuration(
        Vector3::new(0.0, 0.0, 1.0),
        [1.0, 0.0, 0.0, 0.0],
        &plant.state().joint_positions.clone(),
    );
    let mut tau = [0.0; 12];
    tau[0] = 1e4;
    plant.step_torques(&tau).unwrap();
    let clamped = plant.state().joint_velocities[0];
    let mut reference = MujocoPlant::load(SCENE).unwrap();
    reference.set_configuration(
        Vector3::new(0.0, 0.0, 1.0),
        [1.0, 0.0, 0.0, 0.0],
        &reference.state().joint_positions.clone(),
    );
    tau[0] = 33.5;
    reference.step_torques(&tau).unwrap();
    assert_eq!(clamped, reference.state().joint_velocities[0]);
    assert!(clamped > 0.0);
}
