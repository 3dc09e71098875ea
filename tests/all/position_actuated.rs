//! A Unitree-style model as published for MuJoCo: position servos (`<position kp=…
//! forcerange=…>`) and its own start keyframe (`home`). Authored here as a variant of
//! `mjcf/a1.xml`.

use std::path::{Path, PathBuf};

use quadlab::plant::mujoco::{ActuatorKind, MujocoPlant};
use quadlab::sim::SimOptions;
use quadlab::telemetry::memory::MemorySink;

use crate::common::run::{assert_completed, load_scenario, run_error_on};

const MJCF: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/mjcf");

/// The A1 with every motor replaced by a position servo, its keyframe renamed `home`, and
/// `edit` applied; returns the scene.
fn servo_a1(name: &str, edit: impl Fn(String) -> String) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("quadlab-servo-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let robot = std::fs::read_to_string(format!("{MJCF}/a1.xml")).unwrap();
    let mut servo = robot.replace("<key name=\"stand\"", "<key name=\"home\"");
    for leg in ["FR", "FL", "RR", "RL"] {
        for joint in ["hip", "thigh", "calf"] {
            let motor = format!(
                "<motor name=\"{leg}_{joint}\" joint=\"{leg}_{joint}_joint\" class=\"a1_motor\"/>"
            );
            let position = format!(
                "<position name=\"{leg}_{joint}\" joint=\"{leg}_{joint}_joint\" kp=\"60\" kv=\"2\" ctrlrange=\"-3 3\" forcerange=\"-33.5 33.5\"/>"
            );
            assert!(servo.contains(&motor), "{motor}");
            servo = servo.replace(&motor, &position);
        }
    }
    std::fs::write(dir.join("a1.xml"), edit(servo)).unwrap();
    std::fs::copy(format!("{MJCF}/scene_flat.xml"), dir.join("scene_flat.xml")).unwrap();
    dir.join("scene_flat.xml")
}

fn run(mjcf: &Path, overrides: &[&str]) -> (quadlab::sim::metrics::Summary, MemorySink) {
    let scenario = load_scenario("trot", overrides);
    let options = SimOptions {
        mjcf: Some(mjcf.to_path_buf()),
        ..Default::default()
    };
    let mut sink = MemorySink::default();
    let summary = quadlab::sim::run(&scenario, &options, &mut sink).unwrap();
    (summary, sink)
}

#[test]
fn a_position_actuated_model_loads_as_torque_sources_and_starts_from_its_keyframe() {
    let scene = servo_a1("load", |s| s);
    let mut plant = MujocoPlant::load(&scene).unwrap();
    assert_eq!(plant.keyframe(), "home", "the model's only keyframe");
    let info = plant.info().unwrap();
    assert_eq!(info.actuators.len(), 12);
    for (name, _, kind, limits) in &info.actuators {
        assert_eq!(*kind, ActuatorKind::Servo, "{name}");
        assert_eq!(
            *limits,
            [-33.5, 33.5],
            "{name}: the forcerange is the torque limit"
        );
    }
    // A torque command is a torque: the servo's kp would have pulled the joints to 0.
    let before = plant.state().joint_positions;
    plant.step_torques(&[0.0; 12]).unwrap();
    let moved = plant
        .state()
        .joint_positions
        .iter()
        .zip(before)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(
        moved < 0.01,
        "joints moved {moved} rad in one step under zero torque"
    );
}

#[test]
fn the_servo_model_stands_and_trots_as_the_motor_model_does() {
    let scene = servo_a1("trot", |s| s);
    let (servo, sink) = run(&scene, &["duration=10.0"]);
    assert_completed(&servo, "servo A1 trot");
    assert!(servo.distance_m > 4.0, "{} m", servo.distance_m);
    let start = &sink.events[0].1.to_string();
    assert!(start.ends_with("from keyframe `home`"), "{start}");
    // Converted to gain 1 and no bias, the servos are the motors: the same run, bit for bit.
    let motor = {
        let scenario = load_scenario("trot", &["duration=10.0"]);
        quadlab::sim::run(&scenario, &SimOptions::default(), &mut ()).unwrap()
    };
    assert_eq!(servo.deterministic(), motor.deterministic());
}

#[test]
fn unreachable_start_poses_and_servos_without_a_torque_limit_are_refused() {
    let message = |scene: &PathBuf| MujocoPlant::load(scene).err().unwrap().to_string();
    // A keyframe with the feet below the floor is raised onto it, not refused.
    let sunk = servo_a1("sunk", |s| {
        s.replace("qpos=\"0 0 0.2687 ", "qpos=\"0 0 0.2000 ")
    });
    let lift = MujocoPlant::load(&sunk).unwrap().keyframe_lift();
    assert!((lift - 0.0687).abs() < 2e-3, "raised {lift} m");
    let high = servo_a1("high", |s| {
        s.replace("qpos=\"0 0 0.2687 ", "qpos=\"0 0 0.9000 ")
    });
    let m = message(&high);
    assert!(
        m.contains("keyframe `home` puts the trunk out of its legs' reach"),
        "{m}"
    );
    let unlimited = servo_a1("unlimited", |s| {
        s.replace(" forcerange=\"-33.5 33.5\"/>", "/>")
    });
    assert_eq!(
        message(&unlimited),
        format!(
            "MJCF {}: the servo of joint `FR_hip_joint` has no forcerange: it is the torque limit a torque-controlled leg needs",
            unlimited.display()
        )
    );
    // A keyframe the model does not have is named, with the ones it has.
    let scene = servo_a1("named", |s| s);
    let err = run_error_on(&scene, "stand", &["plant.keyframe=\"stand\""]);
    assert_eq!(
        err,
        format!(
            "MJCF {}: no keyframe named `stand` (the model has: home)",
            scene.display()
        )
    );
}
