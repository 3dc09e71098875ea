//! Gait changes in one run (`[[commands]] gait = "NAME"`): the shipped `gaits` scenario goes
//! stand → trot → walk → pace → trot → stand in 20 s and completes; every change takes over
//! within one period of the old gait after it was asked for, at an instant with no leg in
//! mid-swing, and the legs then step in the new gait's pattern.

use crate::common;

use common::run::{assert_completed, run_scenario};
use quadlab::locomotion::gait::Gait;
use quadlab::telemetry::Event;

#[test]
fn stand_trot_walk_pace_trot_stand_in_one_run() {
    let (_, summary, sink) = run_scenario("gaits", &[]);
    assert_completed(&summary, "gaits");
    assert!(summary.distance_m > 4.0, "{}", summary.distance_m);
    let changes: Vec<(f64, String, f64)> = sink
        .events
        .iter()
        .filter_map(|(t, e)| match e {
            Event::Gait { name, at } => Some((*t, name.clone(), *at)),
            _ => None,
        })
        .collect();
    let names: Vec<&str> = changes.iter().map(|(_, n, _)| n.as_str()).collect();
    assert_eq!(names, ["trot", "walk", "pace", "trot", "stand"]);
    let mut old = Gait::built_in("stand").unwrap();
    for (asked, name, at) in &changes {
        assert!(
            *at >= *asked - 1e-9 && *at <= asked + old.period + 1e-9,
            "{name}: asked at {asked}, in force at {at}"
        );
        old = Gait::built_in(name).unwrap();
    }
    // Each segment steps in its gait's pattern: count the stance patterns seen (ticks well
    // inside the segment). Walk keeps three feet down, pace pairs the legs of one side,
    // trot the diagonals, stand all four.
    let pattern = |from: f64, to: f64| -> Vec<[bool; 4]> {
        let mut seen: Vec<[bool; 4]> = Vec::new();
        for t in sink.ticks.iter().filter(|t| t.time > from && t.time < to) {
            if !seen.contains(&t.stance) {
                seen.push(t.stance);
            }
        }
        seen
    };
    let walk = pattern(7.0, 10.0);
    assert!(
        walk.iter().all(|s| s.iter().filter(|c| **c).count() >= 3),
        "{walk:?}"
    );
    let pace = pattern(11.0, 14.0);
    assert!(
        pace.contains(&[true, false, true, false]) && pace.contains(&[false, true, false, true]),
        "{pace:?}"
    );
    let trot = pattern(15.0, 18.0);
    assert!(
        trot.contains(&[true, false, false, true]) && trot.contains(&[false, true, true, false]),
        "{trot:?}"
    );
    assert_eq!(pattern(19.0, 20.0), vec![[true; 4]]);
}
