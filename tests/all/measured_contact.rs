//! Measured contact in the plan (`gait.contact = "measured"`, the default): a swing foot
//! whose sensor fires in the second half of its swing carries planned force from then on;
//! with the swing feed-forward and lead (also the defaults) the feet land on time, cross
//! 12 cm steps and recover from pushes.

use crate::common;

use common::run::{assert_completed, run_scenario};

/// The default stack: measured contact, the swing feed-forward and lead.
const ON_TIME: [&str; 0] = [];

/// Without the swing feed-forward and lead (the defaults before them).
const UNLED: [&str; 2] = ["leg_dynamics.swing=false", "swing.lead=0.0"];

/// A 200 N (40 N·s) sideways push starting when the FR/RL pair is in mid-swing, either way,
/// is survived (studies/push_phase.toml has every phase; the gait clock without the swing
/// feed-forward and lead falls).
#[test]
fn a_200_n_sideways_push_in_mid_swing_is_survived() {
    // The trot's gait starts at 0.3 s with a 0.3 s cycle, FR+RL in stance first: at
    // t = 5.325 s they are halfway through their swing.
    for fy in [200.0_f64, -200.0] {
        let push = format!("pushes=[{{ t = 5.325, duration = 0.2, force = [0.0, {fy}, 0.0] }}]");
        let mut set = ON_TIME.to_vec();
        set.push(&push);
        let (_, s, _) = run_scenario("trot", &set);
        assert_completed(&s, &format!("trot pushed with {fy} N"));
        // Pushed well off its line (measured 2.8 m), it walks on upright.
        assert!(
            s.final_position[1] * fy.signum() > 1.0,
            "y = {}",
            s.final_position[1]
        );
        assert!(s.final_position[0] > 6.0, "x = {}", s.final_position[0]);
        assert!(s.final_position[2] > 0.2, "z = {}", s.final_position[2]);
    }
}

#[test]
fn a_late_foot_keeps_its_planned_force_as_on_the_clock() {
    let (_, clock, _) = run_scenario(
        "trot",
        &[&UNLED[..], &["gait.contact=\"schedule\""]].concat(),
    );
    let (_, measured, _) = run_scenario("trot", &UNLED);
    assert_completed(&clock, "trot on the schedule");
    assert_completed(&measured, "trot with measured contact");
    // A late foot is planned its share of the weight either way (hundreds of N·s over
    // 15 s); an early one carries load from its touchdown only with measured contact.
    for s in [&clock, &measured] {
        assert!(
            s.force_without_contact_ns > 100.0,
            "{}",
            s.force_without_contact_ns
        );
    }
}

#[test]
fn with_the_swing_feedforward_and_lead_the_feet_land_on_time() {
    let (_, s, _) = run_scenario("trot", &ON_TIME);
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
    let (_, late, _) = run_scenario("trot", &UNLED);
    assert!(
        late.stance_without_contact_fraction > 0.15,
        "{}",
        late.stance_without_contact_fraction
    );
    // 12 cm steps with the stairs scenario's swing are crossed.
    let mut steps = ON_TIME.to_vec();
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

/// On every shipped scenario the feet the plan stands on are on the ground: at most 5 % of
/// the scheduled stance steps without a sensed contact (measured at the 6 N default: gaits
/// 4.5 %, push 3.9 %, the rest ≤ 2.4 %; at 15 N gaits read 10.8 %, the walk's lightly
/// loaded third foot).
#[test]
fn every_shipped_scenario_stands_on_sensed_feet() {
    for name in quadlab::scenario::shipped::SCENARIOS
        .iter()
        .map(|(n, _)| n.trim_end_matches(".toml"))
    {
        let (_, s, _) = run_scenario(name, &ON_TIME);
        assert_completed(&s, name);
        assert!(
            s.stance_without_contact_fraction <= 0.05,
            "{name}: stance without contact {}",
            s.stance_without_contact_fraction
        );
    }
}
