//! Turning on the spot at 0.6 rad/s for 10 s: the mean yaw rate is within ±20 %.

use crate::common;

use common::run::{assert_completed, run_scenario};

#[test]
fn turns_at_the_commanded_yaw_rate() {
    let (_, summary, sink) = run_scenario("turn", &[]);
    assert_completed(&summary, "turn");
    // After the command starts (t = 0.5 s) and ramps (4 rad/s²).
    let ticks: Vec<_> = sink.ticks.iter().filter(|t| t.time >= 1.0).collect();
    let (first, last) = (ticks[0], ticks[ticks.len() - 1]);
    let rate = (last.x[5] - first.x[5]) / (last.time - first.time);
    assert!(
        (rate - 0.6).abs() < 0.2 * 0.6,
        "mean yaw rate {rate:.3} rad/s"
    );
    // The yaw is unwrapped: it has turned more than π.
    assert!(last.x[5] > std::f64::consts::PI, "yaw {}", last.x[5]);
}
