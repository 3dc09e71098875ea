//! Leg-dynamics compensation (`leg_dynamics.compensate`): on MuJoCo it removes most of the
//! trot's pitch bias, which comes from the joints' damping and friction the planner does not
//! model; on the rigid-body plant (no legs) it changes nothing.

use crate::common;

use common::run::{assert_completed, run_scenario};

fn mean_speed(sink: &quadlab::telemetry::memory::MemorySink) -> f64 {
    let after: Vec<_> = sink.ticks.iter().filter(|t| t.time >= 2.0).collect();
    after.iter().map(|t| t.x[6]).sum::<f64>() / after.len() as f64
}

#[test]
fn compensation_takes_the_trot_pitch_below_one_and_a_half_degrees() {
    let (_, off, _) = run_scenario("trot", &["leg_dynamics.compensate=false"]);
    let (_, on, sink) = run_scenario("trot", &["leg_dynamics.compensate=true"]);
    assert_completed(&off, "trot without compensation");
    assert_completed(&on, "trot with compensation");
    // Measured: 4.43° off, 1.21° on.
    assert!(
        off.rms_pitch_deg > 3.0,
        "the bias it removes: {:.2}°",
        off.rms_pitch_deg
    );
    assert!(
        on.rms_pitch_deg <= 1.5,
        "RMS pitch {:.2}°",
        on.rms_pitch_deg
    );
    assert!(on.rms_roll_deg < 1.5, "RMS roll {:.2}°", on.rms_roll_deg);
    assert!(on.mean_running_cost < off.mean_running_cost);
    let v = mean_speed(&sink);
    assert!((v - 0.5).abs() < 0.1, "mean speed {v:.3}");
}

#[test]
fn the_rigid_body_plant_is_unchanged_by_the_switch() {
    let rigid = "plant.kind=\"rigid_body\"";
    let (_, off, _) = run_scenario("trot", &[rigid, "leg_dynamics.compensate=false"]);
    let (_, on, _) = run_scenario("trot", &[rigid, "leg_dynamics.compensate=true"]);
    assert_eq!(off.final_position, on.final_position);
    assert_eq!(off.accumulated_running_cost, on.accumulated_running_cost);
}
