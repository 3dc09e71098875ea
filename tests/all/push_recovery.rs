//! A 60 N lateral push on the trunk for 0.2 s during a 0.5 m/s trot: the robot does not
//! fall and is back to the commanded speed within 2 s.

use crate::common;

use common::run::{assert_completed, run_scenario};
use quadlab::telemetry::Event;

#[test]
fn recovers_from_a_lateral_push() {
    let (scenario, summary, sink) = run_scenario("push", &[]);
    assert_completed(&summary, "push");
    let push = &scenario.pushes[0];
    assert_eq!(push.force, [0.0, 60.0, 0.0]);
    let end = push.t + push.duration;
    // The push did something: lateral speed peaks well above 0.3 m/s.
    let peak = sink
        .ticks
        .iter()
        .filter(|t| t.time >= push.t)
        .map(|t| t.x[7].abs())
        .fold(0.0, f64::max);
    assert!(peak > 0.3, "peak lateral speed {peak:.3} m/s");
    // Within 2 s of its end the gait is back: over the following second the forward speed
    // is within 15 % of the command and the lateral speed near zero.
    let window: Vec<_> = sink
        .ticks
        .iter()
        .filter(|t| t.time >= end + 2.0 && t.time < end + 3.0)
        .collect();
    assert!(window.len() > 20);
    let n = window.len() as f64;
    let vx = window.iter().map(|t| t.x[6]).sum::<f64>() / n;
    let vy = window.iter().map(|t| t.x[7]).sum::<f64>() / n;
    assert!(
        (vx - 0.5).abs() < 0.075,
        "forward speed {vx:.3} m/s after the push"
    );
    assert!(vy.abs() < 0.1, "lateral speed {vy:.3} m/s after the push");
    assert!(
        sink.events
            .iter()
            .any(|(t, e)| matches!(e, Event::Push { .. }) && (*t - 5.0).abs() < 1e-9),
        "{:?}",
        sink.events
    );
}
