//! Running shipped scenarios in tests.

use quadlab::scenario::Scenario;
use quadlab::sim::metrics::{Status, Summary};
use quadlab::sim::SimOptions;
use quadlab::telemetry::memory::MemorySink;

/// Loads `scenarios/{name}.toml` with `overrides` (and the shipped scene, wherever the test
/// runs from).
pub fn load_scenario(name: &str, overrides: &[&str]) -> Scenario {
    let path = format!("{}/scenarios/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    let mut o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    o.push(format!(
        "plant.mjcf={}/mjcf/scene_flat.xml",
        env!("CARGO_MANIFEST_DIR")
    ));
    Scenario::load(&path, &o).unwrap()
}

/// Loads `scenarios/{name}.toml` with `overrides` and runs it, keeping every tick.
pub fn run_scenario(name: &str, overrides: &[&str]) -> (Scenario, Summary, MemorySink) {
    let scenario = load_scenario(name, overrides);
    let mut sink = MemorySink::default();
    let summary = quadlab::sim::run(&scenario, &SimOptions::default(), &mut sink).unwrap();
    (scenario, summary, sink)
}

/// Asserts the run completed, with its reason otherwise.
pub fn assert_completed(summary: &Summary, what: &str) {
    assert_eq!(
        summary.status,
        Status::Completed,
        "{what}: {:?}",
        summary.reason
    );
}

/// Runs `scenarios/{name}.toml` with `overrides` on the model `mjcf` and returns the error
/// it must end with.
pub fn run_error_on(mjcf: &std::path::Path, name: &str, overrides: &[&str]) -> String {
    let scenario = load_scenario(name, overrides);
    let options = SimOptions {
        mjcf: Some(mjcf.to_path_buf()),
        ..Default::default()
    };
    quadlab::sim::run(&scenario, &options, &mut ())
        .expect_err("the run is refused")
        .to_string()
}
