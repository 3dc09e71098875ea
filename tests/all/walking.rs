//! Trotting in MuJoCo with the MPC (N = 10): in place, forward at 0.5 and 1.0 m/s, and the
//! same trot on the rigid-body plant; pace and bound walk 10 s without falling.

use crate::common;

use common::run::{assert_completed, run_scenario};
use quadlab::telemetry::memory::TickScalars;

fn mean_forward_speed(ticks: &[TickScalars], from: f64) -> f64 {
    let v: Vec<f64> = ticks
        .iter()
        .filter(|t| t.time >= from)
        .map(|t| t.x[6] * t.x[5].cos() + t.x[7] * t.x[5].sin())
        .collect();
    v.iter().sum::<f64>() / v.len() as f64
}

#[test]
fn trot_in_place_stays_put() {
    let (_, summary, sink) = run_scenario("trot_in_place", &[]);
    assert_completed(&summary, "trot in place");
    let start = &sink.ticks[0].x;
    for t in &sink.ticks {
        let drift = ((t.x[0] - start[0]).powi(2) + (t.x[1] - start[1]).powi(2)).sqrt();
        assert!(drift < 0.2, "t = {:.2}: drifted {drift:.3} m", t.time);
    }
}

fn trot_forward(speed: f64) {
    let cmd = format!("commands=[{{t = 0.0}}, {{t = 1.0, vx = {speed}}}]");
    let (_, summary, sink) = run_scenario("trot", &[&cmd]);
    assert_completed(&summary, &format!("trot at {speed} m/s"));
    assert!((summary.sim_time_s - 15.0).abs() < 1e-6);
    // After the command ramp (2 m/s² from t = 1 s).
    let v = mean_forward_speed(&sink.ticks, 2.0);
    assert!(
        (v - speed).abs() < 0.15 * speed,
        "mean forward speed {v:.3} m/s vs {speed}"
    );
    let last = &sink.ticks.last().unwrap().x;
    let start = &sink.ticks[0].x;
    assert!(
        (last[1] - start[1]).abs() < 0.3,
        "lateral drift {:.3} m",
        last[1] - start[1]
    );
    let heading = sink.ticks.iter().map(|t| t.x[5].abs()).fold(0.0, f64::max);
    assert!(
        heading.to_degrees() < 10.0,
        "heading error up to {:.2}°",
        heading.to_degrees()
    );
    assert!(
        summary.distance_m > 0.8 * speed * 13.0,
        "distance {}",
        summary.distance_m
    );
}

#[test]
fn trot_forward_at_half_a_metre_per_second() {
    trot_forward(0.5);
}

#[test]
fn trot_forward_at_one_metre_per_second() {
    trot_forward(1.0);
}

#[test]
fn the_same_trot_runs_on_the_rigid_body_plant() {
    let (_, summary, sink) = run_scenario("trot", &["plant.kind=rigid_body"]);
    assert_completed(&summary, "trot on the rigid-body plant");
    let v = mean_forward_speed(&sink.ticks, 2.0);
    assert!((v - 0.5).abs() < 0.075, "mean forward speed {v:.3} m/s");
    // The plant is the planner's own model: tracking is tight.
    assert!(
        summary.rms_roll_deg < 1.0 && summary.rms_pitch_deg < 2.0,
        "{summary:?}"
    );
}

#[test]
fn pace_and_bound_walk_ten_seconds() {
    for gait in ["pace", "bound"] {
        let (_, summary, sink) = run_scenario(gait, &[]);
        assert_completed(&summary, gait);
        assert!((summary.sim_time_s - 10.0).abs() < 1e-6, "{gait}");
        // They do step: feet left the ground (the contact schedule alternates) and the
        // body moved forward.
        assert!(
            summary.distance_m > 0.5,
            "{gait}: distance {:.3} m",
            summary.distance_m
        );
        assert!(sink.ticks.len() > 300);
    }
}
