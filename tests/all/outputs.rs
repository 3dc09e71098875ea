//! Per-run outputs and the command line's exit codes: summary.json (metrics, resolved
//! scenario, versions), timeseries.csv, recording.rrd; a fall is a result (exit 0) unless
//! --require-stable; errors exit 1 with one line.

use crate::common;

use std::process::Command;

use quadlab::sim::SimOptions;
use quadlab::telemetry::memory::MemorySink;
use quadlab::telemetry::tee::Tee;
use quadlab::telemetry::timeseries::TimeseriesSink;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn quadlab(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_quadlab"))
        .current_dir(ROOT)
        .args(args)
        .output()
        .unwrap()
}

fn temp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("quadlab-out-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn timeseries_rows_match_the_run() {
    let s = common::run::load_scenario("trot", &["duration=2.0"]);
    let path = temp("ts").with_extension("csv");
    let mut memory = MemorySink::default();
    let mut ts = TimeseriesSink::create(&path).unwrap();
    let summary =
        quadlab::sim::run(&s, &SimOptions::default(), &mut Tee(&mut memory, &mut ts)).unwrap();
    let csv = std::fs::read_to_string(&path).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), summary.mpc_ticks + 1);
    assert!(
        lines[0].starts_with("t,x,y,z,roll,pitch,yaw,vx"),
        "{}",
        lines[0]
    );
    let last: Vec<&str> = lines.last().unwrap().split(',').collect();
    let header: Vec<&str> = lines[0].split(',').collect();
    let acc = header
        .iter()
        .position(|h| *h == "accumulated_cost")
        .unwrap();
    assert_eq!(
        last[acc].parse::<f64>().unwrap(),
        summary.accumulated_running_cost
    );
    assert_eq!(memory.ticks.len(), summary.mpc_ticks);
    assert!(memory.finished);
}

#[test]
fn run_writes_its_outputs_and_exit_codes_follow_the_status() {
    let dir = temp("cli");
    let out = quadlab(&[
        "run",
        "scenarios/stand.toml",
        "--set",
        "duration=1.0",
        "--set",
        "output.timeseries=true",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "completed");
    assert_eq!(
        summary["scenario"]["controller"]["horizon"], 10,
        "the resolved scenario with defaults"
    );
    assert_eq!(summary["versions"]["mujoco"], "3.17.0");
    assert!(dir.join("timeseries.csv").is_file() && dir.join("recording.rrd").is_file());

    // A fall is a result: exit 0, status in the summary…
    let fall = quadlab(&[
        "run",
        "scenarios/pace.toml",
        "--set",
        "controller.mu=0.3",
        "--set",
        "output.record=false",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(fall.status.success());
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "fell");
    // …unless --require-stable.
    let strict = quadlab(&[
        "run",
        "scenarios/pace.toml",
        "--set",
        "controller.mu=0.3",
        "--require-stable",
    ]);
    assert_eq!(strict.status.code(), Some(1));
    let err = String::from_utf8_lossy(&strict.stderr);
    assert!(
        err.starts_with("error: run did not complete: fell at t = "),
        "{err}"
    );

    // Errors: exit 1, one line.
    let bad = quadlab(&[
        "run",
        "scenarios/stand.toml",
        "--set",
        "controller.horizon=0",
    ]);
    assert_eq!(bad.status.code(), Some(1));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(
        err.contains("`controller.horizon` = 0 is out of range"),
        "{err}"
    );
}
