//! Delay compensation (`controller.latency_s`): with 20 ms of actuation latency the trot
//! costs many times the undelayed one; planning from the state the SRB model predicts for
//! when the command acts brings it back within 2×.

use crate::common;

use common::run::{assert_completed, run_scenario};

#[test]
fn compensating_a_20_ms_latency_keeps_the_trot_within_twice_its_undelayed_cost() {
    let (_, none, _) = run_scenario("trot", &[]);
    let (_, delayed, _) = run_scenario("trot", &["mismatch.latency_ticks=10"]);
    let (_, compensated, _) = run_scenario(
        "trot",
        &["mismatch.latency_ticks=10", "controller.latency_s=0.02"],
    );
    for (what, s) in [
        ("no latency", &none),
        ("20 ms", &delayed),
        ("20 ms compensated", &compensated),
    ] {
        assert_completed(s, what);
    }
    let base = none.mean_running_cost;
    assert!(
        delayed.mean_running_cost > 3.0 * base,
        "uncompensated {} vs {base}",
        delayed.mean_running_cost
    );
    assert!(
        compensated.mean_running_cost <= 2.0 * base,
        "compensated {} vs {base}",
        compensated.mean_running_cost
    );
}
