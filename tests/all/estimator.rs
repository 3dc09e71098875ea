//! The controller knows only what a robot knows: its nominal model evaluated at the state
//! it believes, and (with `estimator.kind = "kf"`) a Kalman filter on noisy sensors.

use quadlab::plant::mujoco::{MujocoPlant, NominalModel};
use quadlab::plant::{BaseState, JointTorques, RobotModel};
use quadlab::scenario::shipped;
use quadlab::sim::SimOptions;
use quadlab::telemetry::{Sink, TickRecord};

use crate::common::run::{assert_completed, load_scenario, run_error_on, run_scenario};

const MJCF: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/mjcf");

/// Keeps the torques and planned forces of the first planner tick.
#[derive(Default)]
struct FirstTick(Option<(JointTorques, Vec<f64>)>);

impl Sink for FirstTick {
    fn wants_ticks(&self) -> bool {
        true
    }
    fn tick(&mut self, record: &TickRecord) {
        if self.0.is_none() {
            let forces = record.plan.forces[0].iter().copied().collect();
            self.0 = Some((*record.torques, forces));
        }
    }
}

fn first_tick(overrides: &[&str]) -> (JointTorques, Vec<f64>) {
    let mut o = vec!["duration=0.05"];
    o.extend_from_slice(overrides);
    let scenario = load_scenario("trot", &o);
    let mut sink = FirstTick::default();
    quadlab::sim::run(&scenario, &SimOptions::default(), &mut sink).unwrap();
    sink.0.expect("a tick was recorded")
}

#[test]
fn the_leg_stack_sees_the_nominal_model_whatever_the_plant() {
    // At t = 0 every plant starts in the same pose, so the truth-based estimate is the
    // same; what the simulated robot's legs weigh or how its joints damp must not reach
    // the commands (the plant's own bias forces did, before the nominal model).
    let nominal = first_tick(&[]);
    for mismatch in [
        "mismatch.link_mass_scale=1.5",
        "mismatch.payload_mass=3.0",
        "mismatch.joint_damping_scale=3.0",
        "mismatch.joint_friction_scale=3.0",
        "mismatch.motor_speed_limit=21.0",
    ] {
        assert_eq!(first_tick(&[mismatch]), nominal, "{mismatch}");
    }
    // …while the plant itself did change: the heavier legs stand lower.
    let (_, light, _) = run_scenario("stand", &["duration=1.0"]);
    let (_, heavy, _) = run_scenario("stand", &["duration=1.0", "mismatch.link_mass_scale=1.5"]);
    assert_ne!(light.final_position, heavy.final_position);
}

#[test]
fn the_nominal_model_reproduces_the_nominal_plant_bit_for_bit() {
    let path = format!("{MJCF}/scene_flat.xml");
    let mut plant = MujocoPlant::load(&path).unwrap();
    plant.perturb_base(
        nalgebra::Vector3::new(0.1, -0.05, 0.02),
        0.4,
        nalgebra::Vector3::new(0.3, 0.1, -0.2),
        nalgebra::Vector3::new(0.5, -0.3, 0.8),
    );
    for _ in 0..20 {
        plant.step_torques(&[1.0; 12]).unwrap();
    }
    let truth = plant.state().clone();
    let mut model = NominalModel::load(std::path::Path::new(&path), None).unwrap();
    let seen = model.evaluate(&BaseState::of(&truth)).clone();
    assert_eq!(seen.com_position, truth.com_position);
    assert_eq!(seen.com_velocity, truth.com_velocity);
    assert_eq!(seen.joint_bias, truth.joint_bias);
    for leg in 0..4 {
        assert_eq!(seen.feet[leg].position, truth.feet[leg].position);
        assert_eq!(seen.feet[leg].jacobian, truth.feet[leg].jacobian);
        assert!(
            !seen.feet[leg].contact,
            "contacts are the sensors', not the model's"
        );
    }
    // A mismatched plant is not the nominal model: its legs' bias forces differ.
    let mismatch = quadlab::plant::mismatch::Mismatch {
        link_mass_scale: 1.5,
        ..Default::default()
    };
    let heavy = MujocoPlant::load_with(&path, &mismatch, &Default::default(), None).unwrap();
    let seen = model.evaluate(&BaseState::of(heavy.state())).clone();
    assert_ne!(seen.joint_bias, heavy.state().joint_bias);
}

#[test]
fn the_nominal_model_knows_when_it_is_the_plant_and_then_its_state_is_the_truth() {
    use quadlab::plant::mismatch::Mismatch;
    use quadlab::plant::Plant;
    let path = format!("{MJCF}/scene_flat.xml");
    let mut plant = MujocoPlant::load(&path).unwrap();
    for _ in 0..50 {
        plant.step_torques(&[1.0; 12]).unwrap();
    }
    let mut model = plant.nominal_model().unwrap().unwrap();
    assert!(
        model.matches_plant(),
        "no mismatch: the nominal model is the plant's robot"
    );
    // What ground-truth perception may then take without evaluating the model: the whole
    // state, bit for bit, but the feet's sensors (the plant's, never the model's).
    let truth = plant.state().clone();
    let mut seen = model.evaluate(&BaseState::of(&truth)).clone();
    for (s, t) in seen.feet.iter_mut().zip(&truth.feet) {
        s.contact = t.contact;
        s.force = t.force;
    }
    assert_eq!(seen, truth);
    for mismatch in [
        Mismatch {
            payload_mass: 2.0,
            ..Default::default()
        },
        Mismatch {
            link_mass_scale: 1.5,
            ..Default::default()
        },
        Mismatch {
            joint_damping_scale: 2.0,
            ..Default::default()
        },
    ] {
        let other = MujocoPlant::load_with(&path, &mismatch, &Default::default(), None).unwrap();
        let model = other.nominal_model().unwrap().unwrap();
        assert!(!model.matches_plant(), "{mismatch:?} changes the robot");
    }
}

#[test]
fn the_kf_tracks_the_trot_within_its_targets() {
    let (_, s, _) = run_scenario("trot", &["estimator.kind=\"kf\""]);
    assert_completed(&s, "trot with the kf");
    assert!(s.distance_m > 6.0, "{}", s.distance_m);
    assert!(
        s.estimator_velocity_rms_mps <= 0.05,
        "velocity RMS {}",
        s.estimator_velocity_rms_mps
    );
    assert!(
        // Measured 0.002 m over 6.9 m (0.18 m before the feet's rolling was modelled).
        s.estimator_position_drift_m <= 0.005 * s.distance_m,
        "drift {} over {} m",
        s.estimator_position_drift_m,
        s.distance_m
    );
    assert!(
        s.estimator_height_rms_m <= 0.01,
        "{}",
        s.estimator_height_rms_m
    );
    // Ground truth has no estimation error to report.
    let (_, g, _) = run_scenario("trot", &["duration=2.0"]);
    assert_eq!(g.estimator_velocity_rms_mps, 0.0);
    assert_eq!(g.estimator_position_drift_m, 0.0);
}

#[test]
fn the_legs_correct_a_biased_accelerometer_and_without_them_it_drifts() {
    // A 0.2 m/s² accelerometer bias integrates to 0.8 m/s in 4 s; the planted feet's
    // kinematics hold the velocity. With every foot distrusted (a trust ramp of 10 s and
    // untrusted feet 10⁹ times less believed) the filter dead-reckons on the IMU alone.
    let biased = [
        "duration=4.0",
        "estimator.kind=\"kf\"",
        "estimator.noise.accelerometer_bias=[0.2, 0.0, 0.0]",
    ];
    let (_, s, _) = run_scenario("trot", &biased);
    assert_completed(&s, "biased IMU");
    assert!(
        s.estimator_velocity_rms_mps <= 0.05,
        "{}",
        s.estimator_velocity_rms_mps
    );
    let mut blind = biased.to_vec();
    blind.extend([
        "estimator.kf.contact_ramp_s=10.0",
        "estimator.kf.untrusted_scale=1e9",
    ]);
    let (_, s, _) = run_scenario("trot", &blind);
    assert!(
        s.estimator_velocity_rms_mps > 0.2,
        "{}",
        s.estimator_velocity_rms_mps
    );
    assert!(
        s.estimator_position_drift_m > 0.5,
        "{}",
        s.estimator_position_drift_m
    );
}

#[test]
fn every_shipped_scenario_completes_with_the_kf() {
    for name in shipped::SCENARIOS
        .iter()
        .map(|(n, _)| n.trim_end_matches(".toml"))
    {
        let (_, s, _) = run_scenario(name, &["estimator.kind=\"kf\""]);
        assert_completed(&s, name);
        assert!(
            s.estimator_height_rms_m < 0.03,
            "{name}: {}",
            s.estimator_height_rms_m
        );
    }
}

#[test]
fn the_kf_needs_the_imu_and_says_which_sensor_is_missing() {
    let dir = std::env::temp_dir().join(format!("quadlab-test-nosensor-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let robot = std::fs::read_to_string(format!("{MJCF}/a1.xml")).unwrap();
    let start = robot.find("  <sensor>").unwrap();
    let end = robot.find("</sensor>").unwrap() + "</sensor>".len();
    let bare = format!("{}{}", &robot[..start], &robot[end..]);
    std::fs::write(dir.join("a1.xml"), bare).unwrap();
    std::fs::copy(format!("{MJCF}/scene_flat.xml"), dir.join("scene_flat.xml")).unwrap();
    let mjcf = dir.join("scene_flat.xml");
    let err = run_error_on(&mjcf, "stand", &["duration=0.1", "estimator.kind=\"kf\""]);
    assert_eq!(
        err,
        format!(
            "MJCF {}: no `framequat` sensor on a site of body `trunk`",
            mjcf.display()
        )
    );
    // Without sensors the robot still runs on the truth.
    let scenario = load_scenario("stand", &["duration=0.1"]);
    let options = SimOptions {
        mjcf: Some(mjcf),
        ..Default::default()
    };
    quadlab::sim::run(&scenario, &options, &mut ()).unwrap();
}

#[test]
fn the_rigid_body_plant_refuses_the_kf() {
    let path = format!("{}/scenarios/trot.toml", env!("CARGO_MANIFEST_DIR"));
    let o = [
        "plant.kind=\"rigid_body\"".to_string(),
        "estimator.kind=\"kf\"".to_string(),
    ];
    let err = quadlab::scenario::Scenario::load(&path, &o)
        .unwrap_err()
        .to_string();
    assert!(
        err.ends_with("`estimator.kind`: the kf estimator reads the MuJoCo plant's sensors; the rigid-body plant has none (use plant.kind = \"mujoco\" or estimator.kind = \"ground_truth\")"),
        "{err}"
    );
}

#[test]
fn the_new_mismatch_keys_change_the_simulated_robot() {
    let path = format!("{MJCF}/scene_flat.xml");
    let nominal = MujocoPlant::load(&path).unwrap();
    let changed = MujocoPlant::load_with(
        &path,
        &quadlab::plant::mismatch::Mismatch {
            joint_damping_scale: 3.0,
            joint_friction_scale: 0.5,
            ..Default::default()
        },
        &Default::default(),
        None,
    )
    .unwrap();
    let (n, c) = (nominal.state(), changed.state());
    for j in 0..12 {
        assert_eq!(c.joint_damping[j], 3.0 * n.joint_damping[j], "joint {j}");
        assert_eq!(
            c.joint_frictionloss[j],
            0.5 * n.joint_frictionloss[j],
            "joint {j}"
        );
    }
    // Motors that lose their torque at 2 rad/s cannot swing the legs of a 1 m/s trot.
    let (_, fast, _) = run_scenario(
        "trot",
        &[
            "duration=4.0",
            "commands=[{t = 0.0, vx = 0.0}, {t = 1.0, vx = 1.0}]",
        ],
    );
    let (_, slow, _) = run_scenario(
        "trot",
        &[
            "duration=4.0",
            "commands=[{t = 0.0, vx = 0.0}, {t = 1.0, vx = 1.0}]",
            "mismatch.motor_speed_limit=2.0",
        ],
    );
    assert_completed(&fast, "unlimited motors");
    assert!(
        slow.status != quadlab::sim::metrics::Status::Completed
            || slow.mean_running_cost > 3.0 * fast.mean_running_cost,
        "{:?}: {} vs {}",
        slow.status,
        slow.mean_running_cost,
        fast.mean_running_cost
    );
}
