//! Studies: grid expansion in a stable order, a two-case study end to end with its tables,
//! resuming skips finished cases and reruns those recorded for other settings, and shards
//! cover the grid exactly once.

use std::path::PathBuf;

use quadlab::sim::StopToken;
use quadlab::study::{parse_shard, run, shard, Study, StudyReport};

fn study_file(name: &str, grid: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("quadlab-study-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let root = env!("CARGO_MANIFEST_DIR");
    let text = format!(
        "name = \"{name}\"\nbase = \"{root}/scenarios/stand.toml\"\nout = \"{}\"\nseeds = [0, 1]\n[grid]\n{grid}",
        dir.join("out").display()
    );
    let path = dir.join("study.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// Runs `s`, `jobs` cases at a time: its report and its progress lines.
fn run_logged(s: &Study, jobs: usize) -> (StudyReport, Vec<String>) {
    let lines = std::sync::Mutex::new(Vec::new());
    let report = run(s, jobs, None, &StopToken::new(), &|l: &str| {
        lines.lock().unwrap().push(l.to_string())
    })
    .unwrap();
    (report, lines.into_inner().unwrap())
}

fn read_json(path: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn the_grid_expands_in_a_stable_order() {
    let s = Study::load(&study_file(
        "order",
        "\"controller.kind\" = [\"mpc\", \"rql\"]\n\"controller.horizon\" = [4, 6, 8]\n",
    ))
    .unwrap();
    let cases = s.cases();
    assert_eq!(cases.len(), 2 * 3 * 2);
    // Keys in sorted order (controller.horizon before controller.kind), seeds innermost.
    assert_eq!(cases[0].id, "0000_horizon=4_kind=mpc_seed=0");
    assert_eq!(
        cases[1].overrides(),
        ["controller.horizon=4", "controller.kind=\"mpc\"", "seed=1"]
    );
    assert_eq!(
        cases[2].overrides(),
        ["controller.horizon=4", "controller.kind=\"rql\"", "seed=0"]
    );
    assert_eq!(
        cases[11].overrides(),
        ["controller.horizon=8", "controller.kind=\"rql\"", "seed=1"]
    );
    assert_eq!(
        Study::load(&study_file(
            "order2",
            "\"controller.kind\" = [\"mpc\", \"rql\"]\n\"controller.horizon\" = [4, 6, 8]\n"
        ))
        .unwrap()
        .cases()
        .iter()
        .map(|c| c.id.clone())
        .collect::<Vec<_>>(),
        cases.iter().map(|c| c.id.clone()).collect::<Vec<_>>()
    );
    let ids: std::collections::BTreeSet<_> = cases.iter().map(|c| &c.id).collect();
    assert_eq!(ids.len(), cases.len(), "ids are unique");
}

#[test]
fn shards_cover_the_grid_exactly_once() {
    let s = Study::load(&study_file(
        "shards",
        "\"controller.horizon\" = [2, 3, 4, 5, 6]\n",
    ))
    .unwrap();
    let cases = s.cases();
    let (a, b) = (shard(&cases, 1, 2), shard(&cases, 2, 2));
    assert_eq!(a.len() + b.len(), cases.len());
    let mut all: Vec<usize> = a.iter().chain(&b).map(|c| c.index).collect();
    all.sort();
    assert_eq!(all, (0..cases.len()).collect::<Vec<_>>());
    assert_eq!(parse_shard("2/3").unwrap(), (2, 3));
    assert_eq!(
        parse_shard("0/3").unwrap_err().to_string(),
        "--shard 0/3: expected i/n with 1 <= i <= n"
    );
}

#[test]
fn a_two_case_study_runs_writes_its_tables_and_resumes() {
    let path = study_file(
        "e2e",
        "\"duration\" = [0.5]\n\"controller.horizon\" = [4, 6]\n",
    );
    let mut s = Study::load(&path).unwrap();
    s.seeds = vec![0];
    let _ = std::fs::remove_dir_all(&s.out);
    let (report, lines) = run_logged(&s, 2);
    assert_eq!((report.ran, report.skipped, report.gathered), (2, 0, 2));
    assert_eq!(lines.len(), 2);
    let csv = std::fs::read_to_string(s.out.join("results.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows.len(), 3, "{csv}");
    assert!(
        rows[0].starts_with("case,controller.horizon,duration,seed,status,sim_time_s"),
        "{}",
        rows[0]
    );
    assert!(
        rows[1].starts_with("0000_horizon=4_duration=0.5_seed=0,4,0.5,0,completed,0.5"),
        "{}",
        rows[1]
    );
    assert!(
        rows[2].starts_with("0001_horizon=6_duration=0.5_seed=0,6,0.5,0,completed,0.5"),
        "{}",
        rows[2]
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(s.out.join("results.json")).unwrap())
            .unwrap();
    assert_eq!(json["cases"].as_array().unwrap().len(), 2);
    assert_eq!(json["cases"][1]["controller.horizon"], 6);
    assert_eq!(json["cases"][1]["status"], "completed");
    // Each case's summary holds the resolved scenario with the case's values.
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(
            s.out
                .join("cases/0001_horizon=6_duration=0.5_seed=0/summary.json"),
        )
        .unwrap(),
    )
    .unwrap();
    assert_eq!(summary["scenario"]["controller"]["horizon"], 6);
    assert_eq!(
        summary["accumulated_running_cost"],
        json["cases"][1]["accumulated_running_cost"]
    );
    // No figures: those are scripts/plot_study.py's, drawn from aggregate.csv.
    assert!(!s.out.join("accumulated_running_cost.png").exists());
    // Running again skips both.
    let again = run(&s, 2, None, &StopToken::new(), &|_| {}).unwrap();
    assert_eq!((again.ran, again.skipped, again.gathered), (0, 2, 2));
    // A bad key fails before anything runs, naming the case.
    let bad = Study::load(&study_file("bad", "\"controller.horizn\" = [4]\n")).unwrap();
    let err = run(&bad, 1, None, &StopToken::new(), &|_| {})
        .unwrap_err()
        .to_string();
    assert!(
        err.starts_with("study case `0000_horizn=4_seed=0`: scenario ") && err.contains("horizn"),
        "{err}"
    );
}

#[test]
fn a_record_written_for_other_settings_is_run_again() {
    let path = study_file("stale", "\"duration\" = [0.3]\n");
    let mut s = Study::load(&path).unwrap();
    s.seeds = vec![0, 1];
    let _ = std::fs::remove_dir_all(&s.out);
    let first = run(&s, 2, None, &StopToken::new(), &|_| {}).unwrap();
    assert_eq!((first.ran, first.stale, first.skipped), (2, 0, 0));
    // Every case's settings change (as when a default or the base file changes): both
    // records are stale, both cases run again, and the progress line says why.
    s.set.push("controller.qp_tolerance=1e-5".into());
    let (changed, lines) = run_logged(&s, 2);
    assert_eq!((changed.ran, changed.stale, changed.skipped), (2, 2, 0));
    for line in &lines {
        assert!(
            line.ends_with("(rerun: its old record differs in controller.qp_tolerance)"),
            "{line}"
        );
    }
    let case = s.out.join("cases/0000_duration=0.3_seed=0/summary.json");
    let record = read_json(&case);
    assert_eq!(record["scenario"]["controller"]["qp_tolerance"], 1e-5);
    // A setting the stored record lacks (written before the setting existed) counts as
    // changed, and so does an unreadable record; the untouched case is skipped.
    let mut old = record.clone();
    old["scenario"]["controller"]
        .as_object_mut()
        .unwrap()
        .remove("qp_barrier_per_step");
    std::fs::write(&case, old.to_string()).unwrap();
    let other = s.out.join("cases/0001_duration=0.3_seed=1/summary.json");
    let (again, lines) = run_logged(&s, 1);
    assert_eq!((again.ran, again.stale, again.skipped), (1, 1, 1));
    let lines = lines.join("\n");
    assert!(
        lines.contains("(rerun: its old record differs in controller.qp_barrier_per_step)"),
        "{lines}"
    );
    std::fs::write(&other, "{ not json").unwrap();
    let unreadable = run(&s, 1, None, &StopToken::new(), &|_| {}).unwrap();
    assert_eq!(
        (unreadable.ran, unreadable.stale, unreadable.skipped),
        (1, 1, 1)
    );
    // A record of the same scenario by a build from other sources is kept, and counted.
    let mut elsewhere = read_json(&case);
    assert!(elsewhere["versions"]["source"]
        .as_str()
        .unwrap()
        .starts_with("fnv1a64:"));
    elsewhere["versions"]["source"] = "fnv1a64:0000000000000000".into();
    std::fs::write(&case, elsewhere.to_string()).unwrap();
    // … and so is one older than the digest (none stored).
    let mut older = read_json(&other);
    older["versions"].as_object_mut().unwrap().remove("source");
    std::fs::write(&other, older.to_string()).unwrap();
    let (kept, lines) = run_logged(&s, 1);
    assert_eq!((kept.ran, kept.skipped, kept.other_build), (0, 2, 2));
    let lines = lines.join("\n");
    assert!(
        lines.contains("0000_duration=0.3_seed=0: skipped (done, by a build from other sources)")
            && lines.contains(
                "0001_duration=0.3_seed=1: skipped (done, by a build from other sources)"
            ),
        "{lines}"
    );
}
#[test]
fn array_valued_grid_keys_and_seeds_give_well_formed_tables() {
    let path = study_file(
        "csv",
        "\"duration\" = [0.3]\n\"gait.name\" = [\"trot\"]\n\"gait.offsets\" = [[0.0, 0.5, 0.5, 0.0], [0.0, 0.5, 0.0, 0.5]]\n",
    );
    let s = Study::load(&path).unwrap();
    let _ = std::fs::remove_dir_all(&s.out);
    let report = run(&s, 2, None, &StopToken::new(), &|_| {}).unwrap();
    assert_eq!(report.gathered, 4);
    let mut csv = csv::Reader::from_path(s.out.join("results.csv")).unwrap();
    let header = csv.headers().unwrap().clone();
    let rows: Vec<csv::StringRecord> = csv.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 4);
    for r in &rows {
        assert_eq!(r.len(), header.len());
    }
    let col = header.iter().position(|h| h == "gait.offsets").unwrap();
    assert_eq!(&rows[0][col], "[0.0, 0.5, 0.5, 0.0]");
    // One aggregate row per grid cell, two seeds each, with mean/std/ci95 per metric.
    let mut agg = csv::Reader::from_path(s.out.join("aggregate.csv")).unwrap();
    let header = agg.headers().unwrap().clone();
    let cells: Vec<csv::StringRecord> = agg.records().map(Result::unwrap).collect();
    assert_eq!(cells.len(), 2);
    let at = |name: &str| header.iter().position(|h| h == name).unwrap();
    for c in &cells {
        assert_eq!(c.len(), header.len());
        assert_eq!(&c[at("n")], "2");
        assert_eq!(&c[at("completed_fraction")], "1.0");
        // Without randomisation both seeds are the same run: zero spread.
        assert_eq!(&c[at("accumulated_running_cost_std")], "0.0");
        assert_eq!(&c[at("accumulated_running_cost_ci95")], "0.0");
    }
    assert!(header.iter().any(|h| h == "rms_pitch_deg_mean"));
    assert!(!header.iter().any(|h| h == "seed"));
}

#[test]
fn a_plotted_metric_that_does_not_exist_is_an_error_at_load() {
    let path = study_file(
        "badplot",
        "\"duration\" = [0.3]\n[plot]\ny = [\"acumulated_cost\"]\n",
    );
    let err = Study::load(&path).unwrap_err().to_string();
    assert!(
        err.contains("[plot] y: unknown metric `acumulated_cost` (known: status, sim_time_s"),
        "{err}"
    );
}

#[test]
fn a_plotted_variant_that_does_not_exist_is_an_error_at_load() {
    let path = study_file(
        "badplotvariant",
        "\"duration\" = [0.3]\n[[variants]]\nname = \"mpc\"\nset = { \"controller.kind\" = \"mpc\" }\n[plot]\nvariants = [\"mpc\", \"rql\"]\n",
    );
    let err = Study::load(&path).unwrap_err().to_string();
    assert!(err.contains("[plot] variants: no variant `rql`"), "{err}");
}

#[test]
fn a_sharded_study_gathers_the_same_results_as_a_local_run() {
    let path = study_file(
        "shards",
        "\"duration\" = [0.4]\n\"controller.horizon\" = [4, 6, 8]\n",
    );
    let local = Study::load(&path).unwrap();
    let mut sharded = local.clone();
    sharded.out = local.out.with_file_name("sharded");
    let _ = std::fs::remove_dir_all(&local.out);
    let _ = std::fs::remove_dir_all(&sharded.out);
    run(&local, 2, None, &StopToken::new(), &|_| {}).unwrap();
    for i in 1..=3 {
        let r = run(&sharded, 1, Some((i, 3)), &StopToken::new(), &|_| {}).unwrap();
        assert_eq!(r.ran, 2, "shard {i}/3 runs 2 of the 6 cases");
    }
    let table = |dir: &std::path::Path| -> Vec<Vec<String>> {
        let mut csv = csv::Reader::from_path(dir.join("results.csv")).unwrap();
        let header = csv.headers().unwrap().clone();
        let keep: Vec<usize> = (0..header.len())
            .filter(|&i| !["wall_time_s", "mpc_solve_ms_mean"].contains(&&header[i]))
            .collect();
        csv.records()
            .map(|r| {
                let r = r.unwrap();
                keep.iter().map(|&i| r[i].to_string()).collect()
            })
            .collect()
    };
    let (a, b) = (table(&local.out), table(&sharded.out));
    assert_eq!(a.len(), 6);
    assert_eq!(a, b);
}

/// Every shipped study loads and every one of its cases builds a valid scenario (a typo in a
/// variant's key or value would otherwise surface only when that case runs).
#[test]
fn every_shipped_study_expands_into_valid_scenarios() {
    let root = env!("CARGO_MANIFEST_DIR");
    let mut checked = 0;
    for entry in std::fs::read_dir(format!("{root}/studies")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            continue;
        }
        let study = Study::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        for case in study.cases() {
            quadlab::scenario::Scenario::load(&study.base, &case.overrides())
                .unwrap_or_else(|e| panic!("{} case {}: {e}", path.display(), case.id));
            checked += 1;
        }
    }
    assert!(checked >= 800, "only {checked} cases checked");
}
