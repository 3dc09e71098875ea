//! Fuzzing in-process: mutated scenario texts, `--set` overrides, study files and MJCF
//! models, generated from a seeded stream through `arbitrary::Unstructured`. Every input
//! must give `Ok` or an error — never a panic; some valid scenarios are also stepped for a
//! few physics steps. `make test` runs a small count; `make fuzz` runs
//! `QUADLAB_FUZZ_INPUTS` (default 1,000,000) and prints the rate and what it found.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

use arbitrary::Unstructured;
use quadlab::plant::mujoco::MujocoPlant;
use quadlab::scenario::Scenario;
use quadlab::sim::{SimOptions, Simulation};
use quadlab::study::Study;
use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// Values that break naive code.
const NASTY: &[&str] = &[
    "nan",
    "inf",
    "-inf",
    "-1",
    "0",
    "-0.0",
    "1e-9",
    "1e9",
    "1e308",
    "-1e308",
    "9223372036854775807",
    "-9223372036854775808",
    "18446744073709551615",
    "3.5",
    "\"x\"",
    "\"\"",
    "[]",
    "[0.0]",
    "[nan, 0.0, 0.0]",
    "true",
    "{}",
    "[[1]]",
    "0.03",
    "2",
    "10",
];

/// Lines a mutation may insert.
const SNIPPETS: &[&str] = &[
    "[reference]\nmax_lead = @",
    "[[pushes]]\nt = @\nduration = @\nforce = [@, 0.0, 0.0]\npoint = [0.0, @, 0.0]",
    "[randomize.initial]\nposition = [@, 0.0, 0.0]\nyaw = @",
    "[randomize.observation]\neuler = [@, @, @]",
    "[[randomize.pushes]]\ncount = @\nt = [@, 5.0]\nduration = [0.1, @]\nforce = [0.0, @]",
    "[gait]\nname = \"trot\"\nperiod = @\nduty = @\noffsets = [@, 0.5, 0.5, 0.0]",
    "[[commands]]\nt = @\nvx = @\nyaw_rate = @\nheight = @",
    "[[commands]]\nt = @\ngait = \"walk\"",
    "[controller]\nlatency_s = @",
    "[plant]\ncontact_threshold = @",
    "seed = @",
    "duration = @",
    "[controller]\nhorizon = @\ndelta = @\nsqp_tolerance = @",
    "[controller]\nsolver = \"riccati\"\nfriction = \"cone\"\nqp_max_iterations = @\nqp_tolerance = @",
    "[controller]\nsolver = \"clarabel\"\nhorizon = @\nmu = @",
    "[controller.critic]\nbuffer = @\nwarmup = @\ninitial_scale = @\nlearn = @",
    "[controller.critic]\nmodel = \"mlp\"\nhidden = [@, @]\nbatch = @\nlearning_rate = @",
    "[controller.critic]\nmodel = \"full\"\nwarmup = @\nseed = @\nfeatures = \"state_only\"",
    "[mismatch]\npayload_mass = @\nlatency_ticks = @\nfloor_friction = @",
    "[mismatch]\nfloor_friction = @\nfoot_friction = @",
    "[terrain]\nkind = \"rough\"\nrough_amplitude = @\nrough_wavelength = @\nrough_length = @",
    "[terrain]\nkind = \"steps\"\nsteps_height = @\nsteps_count = @\nsteps_depth = @",
    "[footholds]\nfeedback_gain = @\nmax_reach = @",
    "[swing]\nheight = @\nkp = @",
    "[termination]\nmin_height = @\nmax_tilt_deg = @",
    "[output]\nframe_rate = @",
    "[plant]\nkind = \"rigid_body\"\nrigid_body_friction = @",
];

/// Keys an override may name.
const KEYS: &[&str] = &[
    "duration",
    "seed",
    "controller.horizon",
    "controller.delta",
    "controller.kind",
    "controller.solver",
    "controller.friction",
    "controller.mu",
    "controller.gamma",
    "controller.state_weights",
    "controller.critic.buffer",
    "controller.critic.gamma",
    "controller.critic.w_max_relative",
    "controller.critic.w_max",
    "controller.critic.model",
    "terrain.kind",
    "terrain.slope_deg",
    "leg_dynamics.compensate",
    "plant.contact_threshold",
    "gait.contact",
    "swing.lead",
    "controller.latency_s",
    "controller.critic.hidden",
    "controller.critic.batch",
    "gait.name",
    "gait.period",
    "gait.offsets",
    "reference.max_acceleration",
    "swing.touchdown_depth",
    "footholds.max_reach",
    "mismatch.payload_offset",
    "mismatch.torque_limit_scale",
    "mismatch.motor_speed_limit",
    "estimator.kind",
    "estimator.noise.gyro",
    "estimator.kf.trust_window",
    "randomize.command.vx",
    "randomize.pushes",
    "commands",
    "pushes",
    "termination.max_tilt_deg",
    "output.frame_rate",
    "plant.kind",
    "nope.nothing",
    "controller",
    "gait",
];

fn nasty(u: &mut Unstructured) -> String {
    u.choose(NASTY).map(|s| s.to_string()).unwrap_or_default()
}

/// One random text mutation.
fn mutate(text: &str, u: &mut Unstructured) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let n = lines.len().max(1);
    match u.int_in_range(0..=7u8).unwrap_or(0) {
        0 => {
            // A number (or value after `=`) replaced by a nasty one.
            let i = u.choose_index(n).unwrap_or(0);
            if let Some(line) = lines.get_mut(i) {
                if let Some((k, _)) = line.split_once('=') {
                    *line = format!("{k}= {}", nasty(u));
                }
            }
        }
        1 => {
            let i = u.choose_index(n).unwrap_or(0);
            if i < lines.len() {
                lines.remove(i);
            }
        }
        2 => {
            let i = u.choose_index(n).unwrap_or(0);
            if let Some(l) = lines.get(i).cloned() {
                lines.insert(i, l);
            }
        }
        3 => {
            let (i, j) = (
                u.choose_index(n).unwrap_or(0),
                u.choose_index(n).unwrap_or(0),
            );
            if i < lines.len() && j < lines.len() {
                lines.swap(i, j);
            }
        }
        4 => {
            let mut s = u
                .choose(SNIPPETS)
                .map(|s| s.to_string())
                .unwrap_or_default();
            while s.contains('@') {
                s = s.replacen('@', &nasty(u), 1);
            }
            let i = u.choose_index(n + 1).unwrap_or(0).min(lines.len());
            lines.insert(i, s);
        }
        5 => {
            let joined = lines.join("\n");
            let cut = u.choose_index(joined.len().max(1)).unwrap_or(0);
            let cut = (0..=cut)
                .rev()
                .find(|&c| joined.is_char_boundary(c))
                .unwrap_or(0);
            return joined[..cut].to_string();
        }
        6 => {
            let i = u.choose_index(n).unwrap_or(0);
            if let Some(line) = lines.get_mut(i) {
                let c = char::from_u32(u.int_in_range(0..=0x2FFFu32).unwrap_or(0)).unwrap_or('x');
                let at = u.choose_index(line.len() + 1).unwrap_or(0);
                let at = (0..=at.min(line.len()))
                    .rev()
                    .find(|&a| line.is_char_boundary(a))
                    .unwrap_or(0);
                line.insert(at, c);
            }
        }
        _ => {
            let i = u.choose_index(n).unwrap_or(0);
            if let Some(line) = lines.get_mut(i) {
                *line = line.replace('.', "_").replace('"', "");
            }
        }
    }
    lines.join("\n")
}

fn mutated(text: &str, u: &mut Unstructured) -> String {
    let mut t = text.to_string();
    for _ in 0..u.int_in_range(1..=4u8).unwrap_or(1) {
        t = mutate(&t, u);
    }
    t
}

fn overrides(u: &mut Unstructured) -> Vec<String> {
    (0..u.int_in_range(0..=3u8).unwrap_or(0))
        .map(|_| match u.int_in_range(0..=9u8).unwrap_or(0) {
            0 => String::from("=1"),
            1 => String::from("a..b=1"),
            2 => u.choose(KEYS).map(|k| k.to_string()).unwrap_or_default(),
            _ => format!(
                "{}={}",
                u.choose(KEYS).copied().unwrap_or("duration"),
                nasty(u)
            ),
        })
        .collect()
}

/// What a fuzz run did.
#[derive(Debug, Default)]
struct Report {
    inputs: usize,
    accepted: usize,
    simulated: usize,
    mjcf: usize,
    panics: Vec<String>,
}

fn guard(report: &mut Report, what: &str, input: &str, f: impl FnOnce() -> bool) {
    report.inputs += 1;
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(ok) => report.accepted += ok as usize,
        Err(p) => {
            let msg = p
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            if report.panics.len() < 10 {
                report
                    .panics
                    .push(format!("{what}: {msg}\n--- input ---\n{input}"));
            }
        }
    }
}

fn fuzz(inputs: usize, seed: u64) -> Report {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let scenarios: Vec<(PathBuf, String)> = std::fs::read_dir(format!("{ROOT}/scenarios"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .map(|p| {
            let t = std::fs::read_to_string(&p).unwrap();
            (p, t)
        })
        .collect();
    let studies: Vec<(PathBuf, String)> = std::fs::read_dir(format!("{ROOT}/studies"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .map(|p| {
            let t = std::fs::read_to_string(&p).unwrap();
            (p, t)
        })
        .collect();
    let a1 = std::fs::read_to_string(format!("{ROOT}/mjcf/a1.xml")).unwrap();
    let scene = std::fs::read_to_string(format!("{ROOT}/mjcf/scene_flat.xml")).unwrap();
    let dir = std::env::temp_dir().join(format!("quadlab-fuzz-{}-{seed}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("scene.xml"), &scene).unwrap();
    let mjcf = format!("plant.mjcf={ROOT}/mjcf/scene_flat.xml");
    let mut report = Report::default();
    let mut bytes = vec![0u8; 512];
    for k in 0..inputs {
        rng.fill_bytes(&mut bytes);
        let mut u = Unstructured::new(&bytes);
        let (path, text) = &scenarios[k % scenarios.len()];
        match k % 4 {
            0 | 1 => {
                let t = mutated(text, &mut u);
                let run = k % 997 == 0;
                guard(&mut report, "scenario", &t, || {
                    let o = if run { vec![mjcf.clone()] } else { Vec::new() };
                    match Scenario::parse(&t, path, &o) {
                        Ok(s) if run => {
                            if let Ok(mut sim) =
                                Simulation::new(&s, &SimOptions::default(), &mut ())
                            {
                                for _ in 0..30 {
                                    if !matches!(sim.step(), Ok(p) if p.running()) {
                                        break;
                                    }
                                }
                                let _ = sim.finish();
                            }
                            true
                        }
                        r => r.is_ok(),
                    }
                });
                report.simulated += run as usize;
            }
            2 => {
                let o = overrides(&mut u);
                guard(&mut report, "override", &o.join(" "), || {
                    Scenario::parse(text, path, &o).is_ok()
                });
            }
            _ => {
                if (k / 4) % 251 == 0 {
                    // An MJCF mutation: one attribute value of the robot replaced.
                    let spots: Vec<usize> = a1.match_indices("=\"").map(|(i, _)| i + 2).collect();
                    let at = spots[u.choose_index(spots.len()).unwrap_or(0)];
                    let end = at + a1[at..].find('"').unwrap_or(0);
                    let value = match u.int_in_range(0..=3u8).unwrap_or(0) {
                        0 => nasty(&mut u).trim_matches('"').to_string(),
                        1 => String::new(),
                        2 => "-1 1".into(),
                        _ => "0".into(),
                    };
                    let model = format!("{}{value}{}", &a1[..at], &a1[end..]);
                    std::fs::write(dir.join("a1.xml"), &model).unwrap();
                    let file = dir.join("scene.xml");
                    guard(
                        &mut report,
                        "mjcf",
                        &model[at.saturating_sub(80)..(at + 80).min(model.len())],
                        || MujocoPlant::load(&file).is_ok(),
                    );
                    report.mjcf += 1;
                } else {
                    let (spath, stext) = &studies[k % studies.len()];
                    let t = mutated(stext, &mut u);
                    guard(&mut report, "study", &t, || {
                        match Study::parse(&t, Path::new(spath)) {
                            Ok(s) => !s.cases().is_empty(),
                            Err(_) => false,
                        }
                    });
                }
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    report
}

fn check(report: &Report) {
    assert!(
        report.panics.is_empty(),
        "{} panics, first:\n{}",
        report.panics.len(),
        report.panics.join("\n\n")
    );
}

#[test]
fn a_few_thousand_mutated_inputs_never_panic() {
    let report = fuzz(4000, 1);
    check(&report);
    assert_eq!(report.inputs, 4000);
    // The mutations reach both sides: some inputs are accepted, most refused.
    assert!(
        report.accepted > 100 && report.accepted < 3900,
        "{report:?}"
    );
    assert!(report.simulated >= 2 && report.mjcf >= 2, "{report:?}");
}

/// `make fuzz`: `QUADLAB_FUZZ_INPUTS` inputs (default 1,000,000).
#[test]
#[ignore = "long; run by `make fuzz`"]
fn fuzz_many() {
    let n = std::env::var("QUADLAB_FUZZ_INPUTS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1_000_000);
    let start = std::time::Instant::now();
    let report = fuzz(n, 20261213);
    let secs = start.elapsed().as_secs_f64();
    println!(
        "fuzz: {} inputs in {secs:.1} s ({:.0} inputs/s): {} accepted, {} refused, {} simulated, {} MJCF mutations, {} panics",
        report.inputs,
        report.inputs as f64 / secs,
        report.accepted,
        report.inputs - report.accepted - report.panics.len(),
        report.simulated,
        report.mjcf,
        report.panics.len()
    );
    check(&report);
}
