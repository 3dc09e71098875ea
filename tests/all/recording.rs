//! Rerun recordings: a run's .rrd decodes back (Rerun's own decoder) with the expected
//! entities, one scalar row per MPC tick and values that match the summary; identical runs
//! give identical bytes; a fall is the recording's last word; bad paths fail early.

use crate::common;

use std::path::{Path, PathBuf};

use quadlab::sim::metrics::{Status, Summary};
use quadlab::sim::SimOptions;
use quadlab::telemetry::rerun::{read_recording, RerunOptions, RerunSink, Target};

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("quadlab-rrd-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn record(scenario: &str, overrides: &[&str], path: &Path) -> Summary {
    let s = common::run::load_scenario(scenario, overrides);
    let options = RerunOptions {
        frame_rate: s.output.frame_rate,
        recording_id: format!("{}-seed{}", s.name, s.seed),
        solve_times: s.output.solve_times,
    };
    let mut sink = RerunSink::create(&Target::File(path.to_path_buf()), &options).unwrap();
    quadlab::sim::run(&s, &SimOptions::default(), &mut sink).unwrap()
}

#[test]
fn a_recording_decodes_with_the_run_in_it() {
    let path = temp("trot.rrd");
    let summary = record(
        "trot",
        &[
            "duration=3.0",
            "controller.kind=rql",
            "controller.critic.warmup=20",
            "output.solve_times=true",
        ],
        &path,
    );
    assert_eq!(summary.status, Status::Completed);
    let rec = read_recording(&path).unwrap();
    assert_eq!(rec.recordings, 1);
    assert_eq!(rec.blueprints, 1, "the default blueprint is in the file");
    assert_eq!(
        rec.blueprint_active_after,
        Some(0),
        "the blueprint is made active before any data, so a viewer opens in its layout"
    );
    assert!(
        !rec.scalars.keys().any(|k| k.starts_with("plots/estimator")),
        "no estimator plots on the truth"
    );
    let entities: std::collections::BTreeSet<&str> =
        rec.chunks.iter().map(|(e, _)| e.as_str()).collect();
    for e in [
        "world/robot/trunk",
        "world/robot/trunk/trunk",
        "world/robot/FR_calf/FR_foot",
        "world/floor",
        "world/grf/FR",
        "world/grf/RL",
        "world/swing/FL",
        "world/footholds",
        "world/contacts",
        "world/plan/predicted",
        "world/plan/desired",
        "plots/tracking/roll",
        "plots/tracking/vx",
        "plots/cost/running",
        "plots/cost/accumulated",
        "plots/solver/qp_iterations",
        "plots/torques/RR_calf_joint",
        "plots/critic/w03",
        "plots/critic/td_residual",
        "log",
    ] {
        assert!(
            entities.contains(e),
            "missing entity {e}; have {entities:?}"
        );
    }
    // One scalar row per MPC tick, and the last accumulated cost is the summary's.
    let acc = &rec.scalars["plots/cost/accumulated"];
    assert_eq!(acc.len(), summary.mpc_ticks);
    assert_eq!(rec.scalars["plots/tracking/x"].len(), summary.mpc_ticks);
    // Planned normal forces per leg: non-negative, together about m g while standing.
    let fz: Vec<&Vec<(f64, f64)>> = ["FR", "FL", "RR", "RL"]
        .iter()
        .map(|l| &rec.scalars[&format!("plots/forces/{l}")])
        .collect();
    assert!(fz.iter().all(|s| s.len() == summary.mpc_ticks));
    assert!(fz.iter().all(|s| s.iter().all(|(_, f)| *f >= -1e-6)));
    let first: f64 = fz.iter().map(|s| s[0].1).sum();
    assert!(
        (first - 12.45 * 9.81).abs() < 15.0,
        "Σ fz at t = 0: {first:.1} N"
    );
    // The recording's name, for the viewer's source list.
    assert!(
        rec.chunks.iter().any(|(e, _)| e == "__properties"),
        "no recording properties"
    );
    let solve = &rec.scalars["plots/solver/solve_ms"];
    let max = solve.iter().map(|(_, v)| *v).fold(0.0, f64::max);
    assert!(
        (max - summary.mpc_solve_ms_max).abs() < 1e-9,
        "max solve {max} vs {}",
        summary.mpc_solve_ms_max
    );
    assert_eq!(acc.last().unwrap().1, summary.accumulated_running_cost);
    let running: f64 = rec.scalars["plots/cost/running"]
        .iter()
        .map(|(_, v)| v)
        .sum();
    assert!(
        (running - summary.accumulated_running_cost).abs()
            < 1e-9 * summary.accumulated_running_cost.max(1.0)
    );
    // Times are simulation times at the MPC rate.
    assert_eq!(acc[0].0, 0.0);
    assert!((acc[1].0 - 0.03).abs() < 1e-9);
    // The robot's transforms are logged at the frame rate (50 Hz over 3 s).
    let trunk_rows: usize = rec
        .chunks
        .iter()
        .filter(|(e, _)| e == "world/robot/trunk")
        .map(|(_, n)| n)
        .sum();
    assert!(
        (149..=152).contains(&trunk_rows),
        "{trunk_rows} trunk poses"
    );
    // Events: start first, end last.
    assert!(
        rec.events
            .first()
            .unwrap()
            .1
            .starts_with("start: scenario `trot`"),
        "{:?}",
        rec.events.first()
    );
    assert!(
        rec.events.last().unwrap().1.starts_with("end: Completed"),
        "{:?}",
        rec.events.last()
    );
    assert!(rec
        .events
        .iter()
        .any(|(_, e)| e.starts_with("command: vx 0.5")));
}

#[test]
fn identical_runs_write_identical_files() {
    let (a, b) = (temp("a.rrd"), temp("b.rrd"));
    record("push", &["duration=5.5"], &a);
    record("push", &["duration=5.5"], &b);
    let (a, b) = (std::fs::read(a).unwrap(), std::fs::read(b).unwrap());
    assert!(a.len() > 100_000, "{} bytes", a.len());
    assert!(
        a == b,
        "recordings differ ({} vs {} bytes)",
        a.len(),
        b.len()
    );
}

#[test]
fn a_fall_is_the_last_event_and_the_file_decodes_whole() {
    // 400 N sideways for 0.2 s (80 N·s) is beyond any step: the trot falls.
    let path = temp("fall.rrd");
    let summary = record(
        "push",
        &["pushes=[{t=2.0,duration=0.2,force=[0.0,400.0,0.0]}]"],
        &path,
    );
    assert_eq!(summary.status, Status::Fell);
    let rec = read_recording(&path).unwrap();
    assert_eq!(rec.blueprints, 1);
    let n = rec.events.len();
    assert!(
        rec.events[n - 2].1.starts_with("fell at t = "),
        "{:?}",
        rec.events
    );
    assert!(
        rec.events[n - 1].1.starts_with("end: Fell"),
        "{:?}",
        rec.events[n - 1]
    );
    assert_eq!(
        rec.scalars["plots/cost/accumulated"].len(),
        summary.mpc_ticks
    );
}

#[test]
fn an_unwritable_path_fails_before_the_run() {
    let options = RerunOptions {
        frame_rate: 50.0,
        recording_id: "x".into(),
        solve_times: false,
    };
    let err = RerunSink::create(&Target::File("/proc/quadlab/run.rrd".into()), &options)
        .err()
        .unwrap();
    assert!(
        err.to_string()
            .starts_with("cannot write recording /proc/quadlab/run.rrd: "),
        "{err}"
    );
}

#[test]
fn a_killed_run_leaves_a_readable_recording_up_to_its_last_flush() {
    let path = temp("killed.rrd");
    let _ = std::fs::remove_file(&path);
    let root = env!("CARGO_MANIFEST_DIR");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_quadlab"))
        .args([
            "run",
            &format!("{root}/scenarios/trot.toml"),
            "--set",
            &format!("plant.mjcf={root}/mjcf/scene_flat.xml"),
            "--set",
            "duration=600",
            "--rrd",
        ])
        .arg(&path)
        .stdout(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // Wait until the first batch of columns (~2.4 MB) is wholly on disk, then SIGKILL (no
    // chance to finish; the second batch may be half written).
    let start = std::time::Instant::now();
    while std::fs::metadata(&path).map_or(0, |m| m.len()) < 4_000_000 {
        assert!(start.elapsed().as_secs() < 120, "the recording never grew");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let rec = read_recording(&path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(rec.recordings, 1);
    let pitch = &rec.scalars["plots/tracking/pitch"];
    // At least one flush of 1000 ticks (30 s) made it, in time order from t = 0.
    assert!(pitch.len() >= 1000, "{} rows", pitch.len());
    assert_eq!(pitch[0].0, 0.0);
    assert!(pitch.windows(2).all(|w| w[1].0 > w[0].0));
    assert!(rec.events[0].1.starts_with("start: scenario `trot`"));
}

#[test]
fn a_kf_run_records_its_estimate_beside_the_truth() {
    let path = temp("kf.rrd");
    let summary = record("trot", &["duration=3.0", "estimator.kind=\"kf\""], &path);
    assert_eq!(summary.status, Status::Completed);
    let rec = read_recording(&path).unwrap();
    for axis in ["x", "y", "z"] {
        let v = &rec.scalars[&format!("plots/estimator/velocity_error/{axis}")];
        assert_eq!(v.len(), summary.mpc_ticks, "one sample per tick");
        let rms = (v.iter().map(|(_, e)| e * e).sum::<f64>() / v.len() as f64).sqrt();
        assert!(rms > 1e-4 && rms < 0.1, "{axis}: RMS {rms}");
        assert!(rec
            .scalars
            .contains_key(&format!("plots/estimator/position_error/{axis}")));
    }
    let entities: std::collections::BTreeSet<&str> =
        rec.chunks.iter().map(|(e, _)| e.as_str()).collect();
    assert!(
        entities.contains("world/trajectory/true")
            && entities.contains("world/trajectory/estimate")
    );
}
