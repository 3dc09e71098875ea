//! Leg-dynamics compensation (`leg_dynamics.compensate`, on by default): on MuJoCo it removes
//! most of the trot's pitch bias, which comes from the joints' damping and friction the
//! planner does not model; the swing feed-forward (`leg_dynamics.swing`, on by default)
//! lowers what is left; on the rigid-body plant (no legs) neither changes anything.

use crate::common;

use common::run::{assert_completed, run_scenario};

fn mean_speed(sink: &quadlab::telemetry::memory::MemorySink) -> f64 {
    let after: Vec<_> = sink.ticks.iter().filter(|t| t.time >= 2.0).collect();
    after.iter().map(|t| t.x[6]).sum::<f64>() / after.len() as f64
}

#[test]
fn compensation_removes_most_of_the_trot_pitch() {
    let (_, off, _) = run_scenario("trot", &["leg_dynamics.compensate=false"]);
    let (_, on, sink) = run_scenario("trot", &["leg_dynamics.compensate=true"]);
    assert_completed(&off, "trot without compensation");
    assert_completed(&on, "trot with compensation");
    // Measured: 4.75° off, 1.63° on (4.53° and 1.37° with the exact QP).
    assert!(
        off.rms_pitch_deg > 3.0,
        "the bias it removes: {:.2}°",
        off.rms_pitch_deg
    );
    assert!(
        on.rms_pitch_deg <= 0.4 * off.rms_pitch_deg && on.rms_pitch_deg <= 2.0,
        "RMS pitch {:.2}° (off: {:.2}°)",
        on.rms_pitch_deg,
        off.rms_pitch_deg
    );
    assert!(on.rms_roll_deg < 1.5, "RMS roll {:.2}°", on.rms_roll_deg);
    assert!(on.mean_running_cost < off.mean_running_cost);
    let v = mean_speed(&sink);
    assert!((v - 0.5).abs() < 0.1, "mean speed {v:.3}");
}

#[test]
fn the_swing_feedforward_lowers_the_pitch_further() {
    // On the clock and without the lead, so that the feed-forward alone differs.
    let base = ["gait.contact=\"schedule\"", "swing.lead=0.0"];
    let (_, stance, _) = run_scenario("trot", &[&base[..], &["leg_dynamics.swing=false"]].concat());
    let (_, swing, _) = run_scenario("trot", &base);
    assert_completed(&swing, "trot with the swing feed-forward");
    // Measured: 1.34° stance only, 0.72° with the swing legs too.
    assert!(
        swing.rms_pitch_deg < 0.75 * stance.rms_pitch_deg,
        "{:.2}° vs {:.2}°",
        swing.rms_pitch_deg,
        stance.rms_pitch_deg
    );
    // Without the compensation the swing switch does nothing.
    let (_, off, _) = run_scenario(
        "trot",
        &["leg_dynamics.compensate=false", "leg_dynamics.swing=false"],
    );
    let (_, off_swing, _) = run_scenario("trot", &["leg_dynamics.compensate=false"]);
    assert_eq!(
        off.accumulated_running_cost,
        off_swing.accumulated_running_cost
    );
}

#[test]
fn the_rigid_body_plant_is_unchanged_by_the_switch() {
    let rigid = "plant.kind=\"rigid_body\"";
    let (_, off, _) = run_scenario("trot", &[rigid, "leg_dynamics.compensate=false"]);
    let (_, on, _) = run_scenario(
        "trot",
        &[
            rigid,
            "leg_dynamics.compensate=true",
            "leg_dynamics.swing=true",
        ],
    );
    assert_eq!(off.final_position, on.final_position);
    assert_eq!(off.accumulated_running_cost, on.accumulated_running_cost);
}
