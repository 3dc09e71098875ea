//! With a joint-space PD hold at the `stand` pose the A1 stands in MuJoCo: settled height,
//! level trunk, only the four feet touch the floor, and the feet carry the weight.

use quadlab::locomotion::joint_hold::JointHold;
use quadlab::plant::mujoco::MujocoPlant;

const SCENE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/mjcf/scene_flat.xml");

#[test]
fn pd_hold_stands_five_seconds_on_four_feet() {
    let mut plant = MujocoPlant::load(SCENE).unwrap();
    let hold = JointHold::stand(*plant.torque_limits());
    let steps = (5.0 / plant.timestep()).round() as usize;
    let mut heights = Vec::with_capacity(steps);
    for _ in 0..steps {
        let tau = hold.torques(plant.state());
        plant.step_torques(&tau).unwrap();
        heights.push(plant.state().trunk_position.z);
    }
    let s = plant.state();
    assert!((s.time - 5.0).abs() < 1e-9);
    // Settled: the last second's mean height; the final height is within 1 cm of it.
    let last_second = &heights[steps - steps / 5..];
    let settled = last_second.iter().sum::<f64>() / last_second.len() as f64;
    let spread = last_second
        .iter()
        .map(|h| (h - settled).abs())
        .fold(0.0, f64::max);
    assert!(
        (s.trunk_position.z - settled).abs() < 0.01,
        "height {} vs settled {settled}",
        s.trunk_position.z
    );
    assert!(spread < 0.01, "height still moving by {spread} m");
    assert!(settled > 0.15 && settled < 0.30, "settled height {settled}");
    assert!(
        s.euler.x.abs().to_degrees() < 1.0,
        "roll {}°",
        s.euler.x.to_degrees()
    );
    assert!(
        s.euler.y.abs().to_degrees() < 1.0,
        "pitch {}°",
        s.euler.y.to_degrees()
    );

    // Only the feet touch the floor, and all four do.
    let feet = plant.foot_geom_names();
    let pairs = plant.contact_pairs();
    assert!(!pairs.is_empty());
    for (a, b) in &pairs {
        assert!(
            feet.contains(a) || feet.contains(b),
            "non-foot contact {a} – {b}"
        );
    }
    assert!(s.feet.iter().all(|f| f.contact), "all four feet in contact");

    // The feet carry the weight: Σ normal forces = m g within 2 %.
    let weight = plant.srb_params().mass * plant.srb_params().gravity;
    let total: f64 = s.feet.iter().map(|f| f.force.z).sum();
    assert!(
        (total - weight).abs() / weight < 0.02,
        "Σ fz = {total} N vs m g = {weight} N"
    );
    // Roughly a quarter each (the trunk CoM sits near the middle).
    for f in &s.feet {
        assert!(
            (f.force.z - weight / 4.0).abs() < 0.25 * weight / 4.0,
            "foot force {}",
            f.force.z
        );
    }
}
