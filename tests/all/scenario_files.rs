//! Every shipped scenario loads and runs briefly; malformed scenarios give the documented,
//! one-line errors naming the file, the line or field, and the allowed range.

use std::path::Path;

use quadlab::scenario::Scenario;
use quadlab::sim::metrics::Status;
use quadlab::sim::SimOptions;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

#[test]
fn every_shipped_scenario_loads_and_runs_one_second() {
    let mut names = Vec::new();
    for entry in std::fs::read_dir(format!("{ROOT}/scenarios")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            continue;
        }
        let s = Scenario::load(
            &path,
            &[
                "duration=1.0".into(),
                format!("plant.mjcf={ROOT}/mjcf/scene_flat.xml"),
            ],
        )
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let summary = quadlab::sim::run(&s, &SimOptions::default(), &mut ())
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert_eq!(
            summary.status,
            Status::Completed,
            "{}: {:?}",
            path.display(),
            summary.reason
        );
        assert!((summary.sim_time_s - 1.0).abs() < 1e-9);
        names.push(s.name);
    }
    names.sort();
    assert_eq!(
        names,
        [
            "bound",
            "gaits",
            "pace",
            "push",
            "rough",
            "slope",
            "stairs",
            "stand",
            "trot",
            "trot_in_place",
            "trot_randomized",
            "turn"
        ]
    );
}

fn error_of(text: &str) -> String {
    Scenario::parse(text, Path::new("bad.toml"), &[])
        .unwrap_err()
        .to_string()
}

#[test]
fn malformed_scenarios_are_clear_errors() {
    let e = error_of("duration = 2.0\nhorizn = 3\n");
    assert!(
        e.starts_with("scenario bad.toml: TOML parse error at line 2, column 1"),
        "{e}"
    );
    assert!(e.contains("unknown field `horizn`"), "{e}");

    let e = error_of("duration = \"long\"\n");
    assert!(
        e.starts_with("scenario bad.toml: TOML parse error at line 1, column 12"),
        "{e}"
    );
    assert!(
        e.contains("invalid type: string \"long\", expected f64"),
        "{e}"
    );

    assert_eq!(
        error_of("duration = -1.0\n"),
        "scenario bad.toml: `duration` = -1 is out of range (allowed: (0, 3600] s)"
    );
    assert_eq!(
        error_of("duration = 2.0\n[controller]\nhorizon = 0\n"),
        "scenario bad.toml: `controller.horizon` = 0 is out of range (allowed: 1..=200)"
    );
    let e = error_of("duration = 2.0\n[controller]\nhorizon = 4\nmystery = 1\n");
    assert!(
        e.contains("line 2") && e.contains("unknown field `mystery`"),
        "{e}"
    );
    assert_eq!(
        error_of("duration = 2.0\n[controller.critic]\ngamma = 1.5\n"),
        "scenario bad.toml: `controller.critic.gamma` = 1.5 is out of range (allowed: (0, 1])"
    );
    assert_eq!(
        error_of("duration = 2.0\n[gait]\nname = \"gallop\"\n"),
        "scenario bad.toml: `gait`: unknown gait `gallop` (built in: stand, trot, pace, bound, walk, pronk)"
    );
    // Missing file and a missing MJCF.
    let e = Scenario::load("/nonexistent/s.toml", &[])
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("cannot read scenario /nonexistent/s.toml: "),
        "{e}"
    );
    let s = Scenario::parse(
        "duration = 1.0\n[plant]\nmjcf = \"nope/robot.xml\"\n",
        Path::new("m.toml"),
        &[],
    )
    .unwrap();
    let e = quadlab::sim::run(&s, &SimOptions::default(), &mut ())
        .unwrap_err()
        .to_string();
    assert_eq!(e, "MJCF file nope/robot.xml not found");
    // A bad override names itself.
    let e = Scenario::parse(
        "duration = 1.0\n",
        Path::new("o.toml"),
        &["controller.horizon".into()],
    )
    .unwrap_err()
    .to_string();
    assert_eq!(e, "override `controller.horizon`: expected KEY=VALUE");
}
