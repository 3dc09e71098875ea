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
    // The sample columns: empty at the first tick; then z's force entries are Σ f − m g of
    // the previous row's applied forces (the command that led to this state).
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<&str>> = lines[1..].iter().map(|l| l.split(',').collect()).collect();
    assert_eq!(rows[0][col("sample_fz")], "");
    assert_eq!(rows[0][col("sample_cost")], "");
    let num = |row: &[&str], name: &str| row[col(name)].parse::<f64>().unwrap();
    let (mut weights, mut costly) = (Vec::new(), 0);
    for k in 1..rows.len() {
        let sum = |c: &str| -> f64 {
            ["FR", "FL", "RR", "RL"]
                .iter()
                .map(|leg| num(&rows[k - 1], &format!("{leg}_{c}")))
                .sum()
        };
        assert!(
            (num(&rows[k], "sample_fx") - sum("fx")).abs() < 1e-9,
            "row {k}"
        );
        weights.push(sum("fz") - num(&rows[k], "sample_fz"));
        assert!(
            (num(&rows[k], "sample_vx") - (num(&rows[k], "vx") - num(&rows[k], "vx_des"))).abs()
                < 1e-9
        );
        costly += usize::from(num(&rows[k], "sample_cost") > 0.0);
    }
    // m g of the A1 (12.45 kg), the same at every row.
    assert!(weights
        .iter()
        .all(|w| (w - weights[0]).abs() < 1e-9 && (w - 122.13).abs() < 0.5));
    assert_eq!(costly, rows.len() - 1);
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
        "scenarios/push.toml",
        "--set",
        "pushes=[{t=2.0,duration=0.2,force=[0.0,400.0,0.0]}]",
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
        "scenarios/push.toml",
        "--set",
        "pushes=[{t=2.0,duration=0.2,force=[0.0,400.0,0.0]}]",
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

#[test]
fn a_closed_stdout_ends_the_program_quietly() {
    use std::os::unix::process::ExitStatusExt as _;
    let mut child = Command::new(env!("CARGO_BIN_EXE_quadlab"))
        .current_dir(ROOT)
        .args(["inspect", "mjcf/scene_flat.xml"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.is_empty(), "{stderr}");
    assert!(
        out.status.success() || out.status.signal() == Some(13),
        "{:?}",
        out.status
    );
}

#[test]
fn an_unreachable_viewer_is_an_error_at_once() {
    let out = quadlab(&[
        "run",
        "scenarios/trot.toml",
        "--set",
        "duration=0.5",
        "--connect",
        "rerun+http://127.0.0.1:9/proxy",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.starts_with(
            "error: recording stream: viewer rerun+http://127.0.0.1:9/proxy: no viewer reachable"
        ),
        "{stderr}"
    );
}

#[test]
fn ctrl_c_ends_a_run_with_its_summary_and_a_complete_recording() {
    let dir = temp("sigint");
    let mut child = Command::new(env!("CARGO_BIN_EXE_quadlab"))
        .current_dir(ROOT)
        .args([
            "run",
            "scenarios/trot.toml",
            "--set",
            "duration=600",
            "--out",
        ])
        .arg(&dir)
        .stdout(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let rrd = dir.join("recording.rrd");
    let start = std::time::Instant::now();
    while std::fs::metadata(&rrd).map_or(0, |m| m.len()) < 500_000 {
        assert!(
            start.elapsed().as_secs() < 120,
            "the run never started recording"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    // SAFETY: sending SIGINT to our own child process.
    #[allow(unsafe_code)]
    unsafe {
        libc::kill(child.id() as i32, libc::SIGINT);
    }
    let status = child.wait().unwrap();
    assert!(status.success(), "{status:?}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "interrupted");
    let t = summary["sim_time_s"].as_f64().unwrap();
    assert!(t > 1.0 && t < 600.0, "{t}");
    let rec = quadlab::telemetry::rerun::read_recording(&rrd).unwrap();
    assert_eq!(rec.blueprints, 1, "the blueprint is written at the end");
    assert!(
        rec.events.last().unwrap().1.starts_with("end: Interrupted"),
        "{:?}",
        rec.events.last()
    );
}

#[test]
fn run_resume_keeps_a_record_of_the_same_scenario_and_reruns_another() {
    let dir = temp("resume");
    let weights = temp("resume-weights").with_extension("json");
    let out = dir.to_str().unwrap();
    let save = format!("controller.critic.save={}", weights.display());
    let load = format!("controller.critic.load={}", weights.display());
    let base = [
        "run",
        "stand",
        "--out",
        out,
        "--resume",
        "--set",
        "duration=0.1",
        "--set",
        "controller.kind=rql",
        "--set",
        "output.record=false",
    ];
    let with = |extra: &[&str]| {
        let mut args = base.to_vec();
        for e in extra {
            args.extend(["--set", e]);
        }
        let o = quadlab(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    let kept = format!(
        "{}/summary.json was written for this scenario: kept, not run again\n",
        dir.display()
    );
    let first = with(&[&save]);
    assert!(first.contains("summary written to"), "{first}");
    assert_eq!(with(&[&save]), kept);
    // Another setting runs again, saying why.
    let other = with(&[&save, "controller.horizon=4"]);
    assert!(
        other.starts_with(&format!(
            "{}/summary.json was written for other settings (controller.horizon): running again\n",
            dir.display()
        )) && other.contains("summary written to"),
        "{other}"
    );
    // A loaded critic is compared by its contents: the same file is kept, a changed one
    // runs again.
    assert!(with(&[&load]).contains("summary written to"));
    assert_eq!(with(&[&load]), kept);
    let text = std::fs::read_to_string(&weights).unwrap();
    std::fs::write(&weights, text.replacen('1', "2", 1)).unwrap();
    let changed = with(&[&load]);
    assert!(
        changed.contains("(controller.critic.load (the file's contents)): running again"),
        "{changed}"
    );
    assert_eq!(with(&[&load]), kept);
    // Kept, with a note, when a build from other sources wrote it.
    let file = dir.join("summary.json");
    let mut record: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    record["versions"]["source"] = "fnv1a64:0000000000000000".into();
    std::fs::write(&file, record.to_string()).unwrap();
    assert_eq!(
        with(&[&load]),
        format!("{kept}note: it was run by a build of quadlab from other sources (src/, mjcf/ or Cargo.lock changed since)\n")
    );
    // --resume needs --out.
    let o = quadlab(&["run", "stand", "--resume"]);
    assert!(!o.status.success());
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("--out <DIR>"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}
