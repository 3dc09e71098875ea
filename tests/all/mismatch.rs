//! Model mismatch: a payload on the trunk changes what MuJoCo simulates (not what the
//! controller plans with), lowers the standing height or raises the cost, and the summary
//! records it; friction, torque limits and latency act; controller-side overrides apply.

use crate::common;

use common::run::{assert_completed, run_scenario};
use quadlab::plant::mismatch::Mismatch;
use quadlab::plant::mujoco::MujocoPlant;

const SCENE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/mjcf/scene_flat.xml");

#[test]
fn a_payload_changes_the_simulated_robot_not_the_controllers_model() {
    let nominal = MujocoPlant::load(SCENE).unwrap();
    let m = Mismatch {
        payload_mass: 2.0,
        payload_offset: [0.05, 0.0, 0.06],
        ..Mismatch::default()
    };
    let loaded = MujocoPlant::load_with(SCENE, &m, &Default::default(), None).unwrap();
    assert_eq!(
        loaded.srb_params(),
        nominal.srb_params(),
        "the controller's SRB stays nominal"
    );
    let actual = loaded.actual_srb_params();
    assert!(
        (actual.mass - nominal.srb_params().mass - 2.0).abs() < 1e-9,
        "{}",
        actual.mass
    );
    // The payload is above and ahead of the CoM: the composite CoM moves that way and the
    // roll/pitch inertia grows.
    assert!(loaded.state().com_position.x > nominal.state().com_position.x + 0.005);
    assert!(loaded.state().com_position.z > nominal.state().com_position.z + 0.005);
    assert!(actual.inertia[(1, 1)] > nominal.srb_params().inertia[(1, 1)] + 0.005);
}

#[test]
fn a_two_kilogram_payload_is_felt_and_recorded() {
    let (_, base, base_sink) = run_scenario("stand", &["duration=4.0"]);
    let (_, heavy, heavy_sink) =
        run_scenario("stand", &["duration=4.0", "mismatch.payload_mass=2.0"]);
    assert_completed(&base, "nominal");
    assert_completed(&heavy, "payload");
    assert_eq!(heavy.mismatch.payload_mass, 2.0);
    assert_eq!(base.mismatch, Mismatch::default());
    let mean_z = |sink: &quadlab::telemetry::memory::MemorySink| {
        let t: Vec<f64> = sink
            .ticks
            .iter()
            .filter(|t| t.time > 2.0)
            .map(|t| t.x[2])
            .collect();
        t.iter().sum::<f64>() / t.len() as f64
    };
    let (z0, z1) = (mean_z(&base_sink), mean_z(&heavy_sink));
    // The controller plans for 12.45 kg and carries 14.45: the body sags (the MPC's height
    // feedback takes most of it back) and the running cost rises. Measured: −1.0 mm, 2.5e-5 →
    // 6.2e-3 per tick.
    let lower = z1 < z0 - 0.0005;
    let costlier = heavy.mean_running_cost > 1.2 * base.mean_running_cost;
    assert!(
        lower && costlier,
        "height {z0:.4} -> {z1:.4} m, mean cost {} -> {}",
        base.mean_running_cost,
        heavy.mean_running_cost
    );
}

#[test]
fn latency_and_torque_limits_degrade_the_trot() {
    let (_, base, _) = run_scenario("trot", &["duration=6.0"]);
    let (_, late, _) = run_scenario("trot", &["duration=6.0", "mismatch.latency_ticks=10"]);
    assert_eq!(late.mismatch.latency_ticks, 10);
    // 20 ms of actuation delay is felt: the cost rises (or the robot falls).
    assert!(
        late.mean_running_cost > 1.2 * base.mean_running_cost,
        "{} vs {}",
        late.mean_running_cost,
        base.mean_running_cost
    );
    let (_, weak, _) = run_scenario(
        "stand",
        &["duration=3.0", "mismatch.torque_limit_scale=0.1"],
    );
    // 3.35 N m per joint cannot hold the A1 up: it sinks below the fall height.
    assert_eq!(
        weak.status,
        quadlab::sim::metrics::Status::Fell,
        "{:?}",
        weak.reason
    );
}

#[test]
fn bad_mismatch_values_are_named() {
    let path = format!("{}/scenarios/stand.toml", env!("CARGO_MANIFEST_DIR"));
    let err = quadlab::scenario::Scenario::load(&path, &["mismatch.link_mass_scale=-1".into()])
        .unwrap_err()
        .to_string();
    assert!(
        err.ends_with("`mismatch.link_mass_scale` = -1 is out of range (allowed: > 0)"),
        "{err}"
    );
}
