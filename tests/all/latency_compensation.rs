//! Delay compensation (`controller.latency_s`): with 20 ms of actuation latency the trot
//! costs many times the undelayed one; the force planner and the leg stack acting on the
//! robot predicted for when the command acts (src/sim/lookahead.rs) win back nearly all of
//! it, and 30 ms, which the uncompensated trot does not survive, completes.

use crate::common;

use common::run::{assert_completed, run_scenario};

#[test]
fn compensating_a_20_ms_latency_wins_back_its_cost_and_30_ms_completes() {
    let (_, none, _) = run_scenario("trot", &[]);
    let (_, delayed, _) = run_scenario("trot", &["mismatch.latency_ticks=10"]);
    let (_, compensated, _) = run_scenario(
        "trot",
        &["mismatch.latency_ticks=10", "controller.latency_s=0.02"],
    );
    let (_, ten, _) = run_scenario(
        "trot",
        &["mismatch.latency_ticks=5", "controller.latency_s=0.01"],
    );
    let (_, thirty, _) = run_scenario(
        "trot",
        &["mismatch.latency_ticks=15", "controller.latency_s=0.03"],
    );
    for (what, s) in [
        ("no latency", &none),
        ("10 ms compensated", &ten),
        ("20 ms compensated", &compensated),
        ("30 ms compensated", &thirty),
    ] {
        assert_completed(s, what);
    }
    let base = none.mean_running_cost;
    // Uncompensated, 20 ms falls (or, on the gait clock without the swing feed-forward and
    // lead, completes at 7× the cost).
    assert!(
        delayed.status != quadlab::sim::metrics::Status::Completed
            || delayed.mean_running_cost > 3.0 * base,
        "uncompensated {:?} at {} vs {base}",
        delayed.status,
        delayed.mean_running_cost
    );
    // Measured: 0.047 undelayed, a fall at 5.0 s delayed, 0.041 at 10 ms compensated
    // (0.88×; the rule that kept full gains up to 17 ms cost 1.8× there on the randomised
    // trot), 0.086 at 20 ms (1.84×; on the randomised trot's evaluation seeds,
    // `docs/results/latency.md`, the ratio is the study's), 0.449 at 30 ms (9.6×: on this
    // noise-free trot the swing PD's gains lowered for the delay cost more than on the
    // randomised trot's seeds).
    assert!(
        ten.mean_running_cost <= 1.5 * base,
        "10 ms compensated {} vs {base} undelayed",
        ten.mean_running_cost,
    );
    assert!(
        compensated.mean_running_cost <= 2.0 * base,
        "compensated {} vs {base} undelayed",
        compensated.mean_running_cost,
    );
    assert!(
        thirty.mean_running_cost <= 10.0 * base,
        "30 ms compensated {} vs {base}",
        thirty.mean_running_cost
    );
}

/// Measured contact with the swing feed-forward and lead (studies/contact.toml's stack)
/// under 20 ms compensated: a foot predicted on the ground when the command acts counts as
/// landed, so the stance feet are on the ground for all but a few per cent of their
/// scheduled steps (0.9 % measured; 37.7 % for the gait clock under the same delay).
#[test]
fn measured_contact_under_a_compensated_20_ms_latency_keeps_its_feet_on_time() {
    let (_, s, _) = run_scenario(
        "trot",
        &["mismatch.latency_ticks=10", "controller.latency_s=0.02"],
    );
    assert_completed(&s, "measured contact, 20 ms compensated");
    assert!(
        s.stance_without_contact_fraction <= 0.05,
        "stance without contact {}",
        s.stance_without_contact_fraction
    );
    assert!(s.rms_pitch_deg < 1.5, "RMS pitch {}°", s.rms_pitch_deg);
}

/// The same stack at 30 ms: the swing PD at full gains rings with 30 ms of dead time in its
/// loop; with its gains lowered with the delay (`swing.delay_margin`) it completes.
#[test]
fn the_measured_contact_stack_completes_30_ms_with_the_swing_gains_lowered_for_the_delay() {
    let stack = ["mismatch.latency_ticks=15", "controller.latency_s=0.03"];
    let (_, lowered, _) = run_scenario("trot", &stack);
    let full: Vec<&str> = stack
        .iter()
        .copied()
        .chain(["swing.delay_margin=0"])
        .collect();
    let (_, full, _) = run_scenario("trot", &full);
    assert_completed(&lowered, "measured contact, 30 ms, lowered swing gains");
    let (lowered_cost, full_cost) = (lowered.mean_running_cost, full.mean_running_cost);
    assert!(
        full.status != quadlab::sim::metrics::Status::Completed || full_cost > 2.0 * lowered_cost,
        "full gains {:?} at {full_cost} vs lowered {lowered_cost}",
        full.status
    );
}
