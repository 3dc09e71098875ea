//! Delay compensation (`controller.latency_s`): with 20 ms of actuation latency the trot
//! costs many times the undelayed one; planning from the state the SRB model predicts for
//! when the command acts wins back most of that.

use crate::common;

use common::run::{assert_completed, run_scenario};

#[test]
fn compensating_a_20_ms_latency_wins_back_most_of_its_cost() {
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
    // Measured: 0.084 undelayed, 0.594 delayed, 0.193 compensated: 79 % of the delay's cost
    // won back (0.106, 1.022, 0.176 and 92 % with the exact QP).
    let (lost, left) = (
        delayed.mean_running_cost - base,
        compensated.mean_running_cost - base,
    );
    assert!(
        left <= 0.5 * lost,
        "compensated {} vs {base} undelayed, {} delayed",
        compensated.mean_running_cost,
        delayed.mean_running_cost
    );
}
