//! Scenarios by name from anywhere: the shipped scenarios and the A1 model are compiled in;
//! paths inside a scenario file resolve against the file's folder.

use std::process::Command;

use quadlab::scenario::shipped::SCENARIOS;
use quadlab::scenario::Scenario;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

#[test]
fn every_file_in_scenarios_is_shipped_with_the_same_text() {
    let mut files: Vec<String> = std::fs::read_dir(format!("{ROOT}/scenarios"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    files.sort();
    let shipped: Vec<&str> = SCENARIOS.iter().map(|(n, _)| *n).collect();
    assert_eq!(
        files, shipped,
        "add new scenarios to src/scenario/shipped.rs"
    );
    for (name, text) in SCENARIOS {
        let on_disk = std::fs::read_to_string(format!("{ROOT}/scenarios/{name}.toml")).unwrap();
        assert_eq!(on_disk, text);
    }
}

#[test]
fn a_shipped_scenario_runs_by_name_from_another_directory() {
    let elsewhere = std::env::temp_dir().join(format!("quadlab-elsewhere-{}", std::process::id()));
    std::fs::create_dir_all(&elsewhere).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_quadlab"))
        .current_dir(&elsewhere)
        .args(["run", "push", "--set", "duration=0.5", "--out", "o"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(elsewhere.join("o/summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["status"], "completed");
    assert_eq!(
        summary["scenario"]["plant"]["mjcf"],
        "<shipped>/scene_flat.xml"
    );
    let list = Command::new(env!("CARGO_BIN_EXE_quadlab"))
        .current_dir(&elsewhere)
        .arg("scenarios")
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&list.stdout);
    assert_eq!(text.lines().count(), SCENARIOS.len(), "{text}");
    assert!(
        text.lines()
            .any(|l| l.starts_with("push ") && l.contains("two 0.2 s pushes on the trunk")),
        "{text}"
    );
}

#[test]
fn paths_inside_a_scenario_file_resolve_against_its_folder() {
    let dir = std::env::temp_dir().join(format!("quadlab-rel-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("models")).unwrap();
    for f in ["a1.xml", "scene_flat.xml"] {
        std::fs::copy(format!("{ROOT}/mjcf/{f}"), dir.join("models").join(f)).unwrap();
    }
    let file = dir.join("mine.toml");
    std::fs::write(
        &file,
        "duration = 0.2\n[plant]\nmjcf = \"models/scene_flat.xml\"\n[output]\nrrd = \"out/run.rrd\"\n",
    )
    .unwrap();
    let s = Scenario::locate(&file, &[]).unwrap();
    assert_eq!(s.plant.mjcf, dir.join("models/scene_flat.xml"));
    assert_eq!(s.output.rrd, Some(dir.join("out/run.rrd")));
    let summary = quadlab::sim::run(&s, &Default::default(), &mut ()).unwrap();
    assert!((summary.sim_time_s - 0.2).abs() < 1e-9);
    let err = Scenario::locate("no_such_scenario", &[])
        .unwrap_err()
        .to_string();
    assert!(
        err.starts_with("cannot read scenario no_such_scenario: no such file, and no shipped scenario of that name (shipped: bound, gaits, pace"),
        "{err}"
    );
}
