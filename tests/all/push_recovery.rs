//! Pushes on the trunk during the 0.5 m/s trot (scenarios/push.toml): 100 N sideways for
//! 0.2 s, then 200 N forward for 0.2 s. The robot does not fall, and within 2 s of each
//! push the gait is back at the command; the same two pushes are survived from five seeds of
//! the randomised start and observation noise.

use crate::common;

use common::run::{assert_completed, run_scenario};
use quadlab::telemetry::memory::MemorySink;
use quadlab::telemetry::Event;

/// Mean (forward, lateral) velocity over `[from, to)`.
fn mean_velocity(sink: &MemorySink, from: f64, to: f64) -> (f64, f64) {
    let window: Vec<_> = sink
        .ticks
        .iter()
        .filter(|t| t.time >= from && t.time < to)
        .collect();
    assert!(window.len() > 20);
    let n = window.len() as f64;
    (
        window.iter().map(|t| t.x[6]).sum::<f64>() / n,
        window.iter().map(|t| t.x[7]).sum::<f64>() / n,
    )
}

/// Largest |velocity| along `axis` (6 forward, 7 lateral) in `[from, to)`.
fn peak(sink: &MemorySink, axis: usize, from: f64, to: f64) -> f64 {
    sink.ticks
        .iter()
        .filter(|t| t.time >= from && t.time < to)
        .map(|t| t.x[axis].abs())
        .fold(0.0, f64::max)
}

#[test]
fn recovers_from_a_lateral_and_a_forward_push() {
    let (scenario, summary, sink) = run_scenario("push", &[]);
    assert_completed(&summary, "push");
    let [side, ahead] = [&scenario.pushes[0], &scenario.pushes[1]];
    assert_eq!((side.force, side.duration), ([0.0, 100.0, 0.0], 0.2));
    assert_eq!((ahead.force, ahead.duration), ([200.0, 0.0, 0.0], 0.2));
    // The pushes did something: 20 N·s sideways and 40 N·s forward on 12.45 kg.
    let lateral = peak(&sink, 7, side.t, side.t + 1.0);
    assert!(lateral > 0.8, "peak lateral speed {lateral:.3} m/s");
    let forward = peak(&sink, 6, ahead.t, ahead.t + 1.0);
    assert!(forward > 1.5, "peak forward speed {forward:.3} m/s");
    // Within 2 s of each push's end, over the following second, the forward speed is within
    // 15 % of the command and the lateral speed near zero.
    for push in [side, ahead] {
        let end = push.t + push.duration;
        let (vx, vy) = mean_velocity(&sink, end + 2.0, end + 3.0);
        assert!(
            (vx - 0.5).abs() < 0.075,
            "forward speed {vx:.3} m/s after {:?}",
            push.force
        );
        assert!(
            vy.abs() < 0.1,
            "lateral speed {vy:.3} m/s after {:?}",
            push.force
        );
    }
    let pushes: Vec<f64> = sink
        .events
        .iter()
        .filter(|(_, e)| matches!(e, Event::Push { .. }))
        .map(|(t, _)| *t)
        .collect();
    assert_eq!(pushes, [4.0, 8.0]);
}

#[test]
fn both_pushes_are_survived_from_five_seeds() {
    for seed in 0..5 {
        for force in ["[0.0,100.0,0.0]", "[200.0,0.0,0.0]"] {
            let seed_set = format!("seed={seed}");
            let push = format!("pushes=[{{t=5.0,duration=0.2,force={force}}}]");
            let (_, summary, _) = run_scenario(
                "trot_randomized",
                &[
                    seed_set.as_str(),
                    push.as_str(),
                    "randomize.pushes=[]",
                    "randomize.command={}",
                    "duration=10.0",
                ],
            );
            assert_completed(&summary, &format!("seed {seed}, push {force} N"));
        }
    }
}

/// A 300 N (60 N·s) forward push throws the trunk to about 4 m/s; the swing feet chasing it
/// ask for 40–50 rad/s, and with the damping compensated at that speed the legs' torque
/// went to the damping instead of the step (this seed fell). The damping is compensated at
/// no more than `leg_dynamics.max_joint_speed`: the robot catches itself, slows back to
/// the command and walks on.
#[test]
fn a_300_n_forward_push_in_stance_is_survived() {
    let push = "pushes=[{ t = 5.1375, duration = 0.2, force = [300.0, 0.0, 0.0] }]";
    let set = [
        "seed=112",
        "randomize.pushes=[]",
        "randomize.command={}",
        push,
    ];
    let (_, s, sink) = run_scenario("trot_randomized", &set);
    assert_completed(&s, "trot_randomized pushed with 300 N forward");
    assert!(
        peak(&sink, 6, 5.1, 6.0) > 3.0,
        "the push throws the trunk forward"
    );
    let (vx, _) = mean_velocity(&sink, 10.0, 15.0);
    assert!((vx - 0.5).abs() < 0.1, "back at the command: vx = {vx}");
}
