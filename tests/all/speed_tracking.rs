//! Command tracking across the locomotion envelope on MuJoCo (MPC, N = 10, the default
//! trot): over the last 5 s of a 15 s run every commanded axis is within 10 % of its
//! command, up to 2.0 m/s forward, 1.0 m/s backward, 0.5 m/s sideways, 1.5 rad/s of yaw
//! rate and forward speed with turning combined; the summary's tracking window agrees with
//! the ticks; the stride grows with speed as `v T` (fixed period, Raibert step).

use crate::common;

use common::run::{assert_completed, run_scenario};
use quadlab::sim::metrics::TRACKING_WINDOW;
use quadlab::telemetry::memory::MemorySink;

/// Walks 1 s in place, then takes the command `(vx, vy, yaw rate)`.
fn run_command(vx: f64, vy: f64, yaw_rate: f64) -> (quadlab::sim::metrics::Summary, MemorySink) {
    let commands =
        format!("commands=[{{t=0.0,vx=0.0}},{{t=1.0,vx={vx:?},vy={vy:?},yaw_rate={yaw_rate:?}}}]");
    let (_, summary, sink) = run_scenario("trot", &[commands.as_str(), "duration=15.0"]);
    (summary, sink)
}

#[test]
fn commands_across_the_envelope_are_tracked_within_ten_percent() {
    let cases = [
        (2.0, 0.0, 0.0),
        (1.5, 0.0, 0.0),
        (-1.0, 0.0, 0.0),
        (0.0, 0.5, 0.0),
        (0.0, -0.5, 0.0),
        (0.0, 0.0, 1.5),
        (0.0, 0.0, -1.5),
        (0.5, 0.0, 1.5),
        (1.0, 0.0, 1.0),
        (2.0, 0.0, -1.0),
        (1.0, 0.5, 0.0),
    ];
    for (vx, vy, yaw_rate) in cases {
        let what = format!("command ({vx}, {vy}, {yaw_rate})");
        let (summary, _) = run_command(vx, vy, yaw_rate);
        assert_completed(&summary, &what);
        let tracking = summary.tracking.as_ref().expect("a 15 s run has a window");
        assert!(
            (tracking.window_s - TRACKING_WINDOW).abs() < 0.05,
            "{what}: {tracking:?}"
        );
        assert_eq!(tracking.commanded, [vx, vy, yaw_rate], "{what}");
        for (axis, error) in tracking.relative_error().iter().enumerate() {
            if let Some(e) = error {
                assert!(
                    *e <= 0.10,
                    "{what}: axis {axis} off by {:.1} % ({tracking:?})",
                    e * 100.0
                );
            }
        }
        // Uncommanded axes stay near zero: under 0.1 m/s, 0.1 rad/s.
        for axis in 0..3 {
            if tracking.commanded[axis] == 0.0 {
                assert!(tracking.measured[axis].abs() < 0.1, "{what}: {tracking:?}");
            }
        }
    }
}

#[test]
fn the_tracking_window_is_the_last_five_seconds_of_ticks() {
    let (summary, sink) = run_command(1.0, 0.2, 0.5);
    let tracking = summary.tracking.unwrap();
    let window: Vec<_> = sink
        .ticks
        .iter()
        .filter(|t| t.time + 1e-9 >= 15.0 - TRACKING_WINDOW)
        .collect();
    let n = window.len() as f64;
    // Ticks every 30 ms: 10.02 s (334 δ) to 14.97 s.
    assert_eq!(window.len(), 166);
    assert!((tracking.window_s - 4.95).abs() < 1e-9, "{tracking:?}");
    let heading = |t: &&quadlab::telemetry::memory::TickScalars| {
        let (s, c) = t.x[5].sin_cos();
        (c * t.x[6] + s * t.x[7], -s * t.x[6] + c * t.x[7])
    };
    let vx = window.iter().map(|t| heading(t).0).sum::<f64>() / n;
    let vy = window.iter().map(|t| heading(t).1).sum::<f64>() / n;
    let (first, last) = (window[0], window[window.len() - 1]);
    let yaw_rate = (last.x[5] - first.x[5]) / (last.time - first.time);
    assert!(
        (tracking.measured[0] - vx).abs() < 1e-9,
        "{tracking:?} vs {vx}"
    );
    assert!(
        (tracking.measured[1] - vy).abs() < 1e-9,
        "{tracking:?} vs {vy}"
    );
    assert!(
        (tracking.measured[2] - yaw_rate).abs() < 1e-9,
        "{tracking:?} vs {yaw_rate}"
    );
    // A run that falls before the window opens has none.
    let (_, fell, _) = run_scenario(
        "push",
        &["pushes=[{t=2.0,duration=0.2,force=[0.0,400.0,0.0]}]"],
    );
    assert_eq!(fell.status, quadlab::sim::metrics::Status::Fell);
    assert!(fell.tracking.is_none());
}

/// Mean distance between successive touchdowns of each foot over the last 5 s (m).
fn mean_stride(sink: &MemorySink) -> f64 {
    let mut strides = Vec::new();
    for leg in 0..4 {
        let mut last: Option<[f64; 3]> = None;
        for pair in sink.ticks.windows(2) {
            if !pair[0].stance[leg] && pair[1].stance[leg] {
                // Touchdown: where the foot is one tick later, once planted.
                let here = pair[1].feet[leg];
                if let Some(p) = last {
                    if pair[1].time >= 10.0 {
                        strides.push(((here[0] - p[0]).powi(2) + (here[1] - p[1]).powi(2)).sqrt());
                    }
                }
                last = Some(here);
            }
        }
    }
    strides.iter().sum::<f64>() / strides.len() as f64
}

#[test]
fn the_stride_grows_with_speed_at_a_fixed_period() {
    // Trot period 0.3 s: a foot steps v T per cycle.
    for v in [0.5, 1.0, 2.0] {
        let (summary, sink) = run_command(v, 0.0, 0.0);
        assert_completed(&summary, &format!("{v} m/s"));
        let stride = mean_stride(&sink);
        assert!(
            (stride - v * 0.3).abs() < 0.1 * v * 0.3,
            "{v} m/s: stride {stride:.3} m, expected {:.3}",
            v * 0.3
        );
    }
}
