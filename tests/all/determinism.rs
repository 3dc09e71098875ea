//! Runs are deterministic: the same scenario twice gives identical summaries (wall-clock
//! fields aside) and identical traces.

use crate::common;

use common::run::run_scenario;

#[test]
fn two_runs_give_identical_results() {
    let (_, a, sink_a) = run_scenario("push", &["duration=6.0"]);
    let (_, b, sink_b) = run_scenario("push", &["duration=6.0"]);
    assert_eq!(a.deterministic(), b.deterministic());
    assert_eq!(sink_a.ticks.len(), sink_b.ticks.len());
    for (x, y) in sink_a.ticks.iter().zip(&sink_b.ticks) {
        assert_eq!(x.x, y.x);
        assert_eq!(x.running_cost, y.running_cost);
    }
    assert_eq!(sink_a.events, sink_b.events);
    // And the run did something.
    assert!(a.distance_m > 1.0);
}
