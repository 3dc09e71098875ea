//! Measured contact in the plan (`gait.contact = "measured"`): the feet's force sensors
//! decide which feet carry planned force, so a foot still in the air is not counted on.

use crate::common;

use common::run::{assert_completed, run_scenario};

#[test]
fn with_measured_contact_the_plan_puts_no_force_on_feet_in_the_air() {
    let (_, clock, _) = run_scenario("trot", &["gait.contact=\"schedule\""]);
    let (_, measured, _) = run_scenario("trot", &["gait.contact=\"measured\""]);
    assert_completed(&clock, "trot on the schedule");
    assert_completed(&measured, "trot with measured contact");
    // On the clock, a late foot is planned its share of the weight (hundreds of N·s over
    // 15 s); with measured contact only a foot that loses contact mid-stance is.
    assert!(
        clock.force_without_contact_ns > 100.0,
        "{}",
        clock.force_without_contact_ns
    );
    assert!(
        measured.force_without_contact_ns < 0.05 * clock.force_without_contact_ns,
        "{} vs {}",
        measured.force_without_contact_ns,
        clock.force_without_contact_ns
    );
    assert!(
        clock.stance_without_contact_fraction > 0.0 && clock.stance_without_contact_fraction < 1.0
    );
}
