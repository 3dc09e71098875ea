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

#[test]
fn with_the_swing_feedforward_and_lead_the_feet_land_on_time() {
    let on_time = [
        "gait.contact=\"measured\"",
        "leg_dynamics.swing=true",
        "swing.lead=0.027",
    ];
    let (_, s, _) = run_scenario("trot", &on_time);
    assert_completed(
        &s,
        "trot, measured contact with swing feed-forward and lead",
    );
    assert!(
        s.stance_without_contact_fraction <= 0.05,
        "stance without contact {}",
        s.stance_without_contact_fraction
    );
    // Without the feed-forward and the lead the feet land a fifth of a stance late.
    let (_, late, _) = run_scenario("trot", &["gait.contact=\"measured\""]);
    assert!(
        late.stance_without_contact_fraction > 0.15,
        "{}",
        late.stance_without_contact_fraction
    );
    // 12 cm steps with the stairs scenario's swing are crossed.
    let mut steps = on_time.to_vec();
    steps.extend([
        "terrain.kind=\"steps\"",
        "terrain.steps_height=0.12",
        "swing.kp=1000.0",
        "swing.kd=20.0",
        "swing.height=0.1",
    ]);
    let (_, s, _) = run_scenario("trot", &steps);
    assert_completed(&s, "12 cm steps");
    assert!(s.final_position[0] > 5.5, "x = {}", s.final_position[0]);
}
