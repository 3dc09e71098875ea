//! The `quadlab` command line.

use std::io::IsTerminal as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
use quadlab::locomotion::joint_hold::JointHold;
use quadlab::plant::mujoco::MujocoPlant;
use quadlab::scenario::Scenario;
use quadlab::sim::StopToken;
use quadlab::telemetry::rerun::Target;

mod run_command;

use run_command::{kept, run_scenario};

const DEFAULT_SCENE: &str = "<shipped>/scene_flat.xml";

#[derive(Parser)]
#[command(
    name = "quadlab",
    version,
    about = "Quadruped locomotion control harness: SRB MPC and RQL against MuJoCo"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Print a model's facts: bodies, masses, composite inertia, joints, actuators, feet.
    Inspect {
        /// The MJCF file (a scene or the robot alone); default: the shipped A1 scene.
        #[arg(default_value = DEFAULT_SCENE)]
        mjcf: PathBuf,
    },
    /// List the shipped scenarios (`quadlab run NAME` runs one from any directory).
    Scenarios,
    /// Run a scenario and print its summary.
    Run {
        /// A scenario file (TOML), or the name of a shipped scenario (`quadlab scenarios`).
        scenario: PathBuf,
        /// Write DIR/summary.json.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Run on another MJCF model (Unitree naming; motor, position or velocity actuators).
        #[arg(long)]
        mjcf: Option<PathBuf>,
        /// Override a scenario value, e.g. `--set controller.horizon=4` (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        overrides: Vec<String>,
        /// Exit with an error when the robot falls or the simulation diverges.
        #[arg(long)]
        require_stable: bool,
        /// Keep DIR/summary.json instead of running when it was written for this very
        /// scenario (defaults, base file and overrides resolved); run when it is missing or
        /// was written for other settings.
        #[arg(long, requires = "out")]
        resume: bool,
        /// Write a Rerun recording to this file.
        #[arg(long, value_name = "FILE")]
        rrd: Option<PathBuf>,
        /// Spawn a Rerun viewer (needs `rerun` on the PATH) and stream the run to it.
        #[arg(long, conflicts_with_all = ["rrd", "connect"])]
        spawn: bool,
        /// Stream the run to a running Rerun viewer (optionally at this gRPC URL).
        #[arg(long, value_name = "URL", num_args = 0..=1, default_missing_value = "", conflicts_with = "rrd")]
        connect: Option<String>,
    },
    /// Run a study: a grid of scenario overrides × seeds, in parallel, resumable.
    Study {
        /// The study file (TOML).
        study: PathBuf,
        /// Runs at a time (default: the number of cores).
        #[arg(long)]
        jobs: Option<usize>,
        /// Run only shard i of n (`--shard 1/2`); results gather every finished case. Without
        /// it, a Slurm array task or a Kubernetes Indexed Job picks its shard from the
        /// environment (SLURM_ARRAY_TASK_ID…, JOB_COMPLETION_INDEX).
        #[arg(long, value_name = "i/n")]
        shard: Option<String>,
        /// The number of shards for JOB_COMPLETION_INDEX (or QUADLAB_SHARD_COUNT).
        #[arg(long, value_name = "N")]
        shard_count: Option<usize>,
        /// Run nothing: write the tables from the cases finished in the output folder.
        #[arg(long)]
        gather: bool,
        /// Output folder (default: the study's `out`, else runs/studies/<name>).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Hold the stand pose with a joint-space PD controller and report how the robot settles.
    Stand {
        /// The MJCF scene.
        #[arg(long, default_value = DEFAULT_SCENE)]
        mjcf: PathBuf,
        /// Simulated duration (s).
        #[arg(long, default_value_t = 5.0)]
        duration: f64,
    },
    /// Measure the raw MuJoCo step rate and the closed-loop rate with the MPC at N = 5, 10, 20, 40.
    Bench {
        /// The MJCF scene.
        #[arg(long, default_value = DEFAULT_SCENE)]
        mjcf: PathBuf,
        /// The scenario run closed-loop (its horizon is overridden): a file or a shipped name.
        #[arg(long, default_value = "trot")]
        scenario: PathBuf,
        /// Simulated seconds per closed-loop measurement.
        #[arg(long, default_value_t = 10.0)]
        duration: f64,
        /// Raw physics steps to time.
        #[arg(long, default_value_t = 50_000)]
        steps: usize,
        /// Override a value of the closed-loop scenario, e.g. `--set controller.qp_barrier=0.01`
        /// (repeatable; the horizon is the table's).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        overrides: Vec<String>,
    },
}

fn main() {
    // A closed stdout (`quadlab inspect … | head -1`) ends the program quietly, as for any
    // Unix tool, instead of panicking in `println!`.
    // SAFETY: restoring a signal's default disposition before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    // Ctrl-C ends the run at its next step; summary and recording are still written.
    let stop = StopToken::new();
    let on_signal = stop.clone();
    let _ = ctrlc::set_handler(move || on_signal.request());
    if let Err(e) = run(Cli::parse(), stop) {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}

fn run(cli: Cli, stop: StopToken) -> Result<()> {
    match cli.command {
        Command::Inspect { mjcf } => inspect(&mjcf),
        Command::Scenarios => {
            for (name, text) in quadlab::scenario::shipped::SCENARIOS {
                println!(
                    "{name:<16} {}",
                    quadlab::scenario::shipped::description(text)
                );
            }
            Ok(())
        }
        Command::Run {
            scenario,
            out,
            mjcf,
            overrides,
            require_stable,
            resume,
            rrd,
            spawn,
            connect,
        } => {
            let target = if spawn {
                Some(Target::Spawn)
            } else if let Some(url) = connect {
                Some(Target::Connect(Some(url).filter(|u| !u.is_empty())))
            } else {
                rrd.map(Target::File)
            };
            if resume && kept(&scenario, out.as_deref(), &overrides, require_stable)? {
                return Ok(());
            }
            run_scenario(
                &scenario,
                out.as_deref(),
                mjcf.as_deref(),
                &overrides,
                require_stable,
                target,
                stop,
            )
        }
        Command::Study {
            study,
            jobs,
            shard,
            shard_count,
            gather,
            out,
        } => run_study(
            &study,
            jobs,
            shard.as_deref(),
            shard_count,
            gather,
            out,
            &stop,
        ),
        Command::Stand { mjcf, duration } => stand(&mjcf, duration, &stop),
        Command::Bench {
            mjcf,
            scenario,
            duration,
            steps,
            overrides,
        } => bench(&mjcf, &scenario, duration, steps, &overrides, &stop),
    }
}

/// `quadlab study`: runs (or with `gather`, only gathers) the study file at `path`, `jobs`
/// at a time, one shard of it when asked or when a batch system's environment says so.
fn run_study(
    path: &std::path::Path,
    jobs: Option<usize>,
    shard: Option<&str>,
    shard_count: Option<usize>,
    gather: bool,
    out: Option<PathBuf>,
    stop: &StopToken,
) -> Result<()> {
    let mut study = quadlab::study::Study::load(path)?;
    if let Some(out) = out {
        study.out = out;
    }
    if gather {
        let all = study.cases();
        let done = quadlab::study::gather(&study, &all)?;
        println!(
            "gathered {done} of {} cases of study `{}` into {}/results.csv, results.json and aggregate.csv",
            all.len(),
            study.name,
            study.out.display()
        );
        return Ok(());
    }
    let shard = resolve_shard(shard, shard_count)?;
    let jobs = jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    anyhow::ensure!(
        (1..=1024).contains(&jobs),
        "--jobs must be in 1..=1024, got {jobs}"
    );
    let n = study.cases().len();
    println!(
        "study `{}`: {n} cases into {}",
        study.name,
        study.out.display()
    );
    // On a terminal: one bar with ETA; piped: one plain line per finished case.
    let bar = std::io::stdout().is_terminal().then(|| {
        let todo = shard.map_or(n, |(i, k)| {
            quadlab::study::shard(&study.cases(), i, k).len()
        });
        progress_bar(
            todo as u64,
            "{bar:40} {pos}/{len} cases, {elapsed} elapsed, ETA {eta}  {msg}",
            indicatif::ProgressDrawTarget::stderr(),
        )
    });
    let report = quadlab::study::run(&study, jobs, shard, stop, &|line| match &bar {
        Some(bar) => {
            bar.inc(1);
            bar.set_message(line.split_once("] ").map_or(line, |(_, l)| l).to_string());
        }
        None => println!("{line}"),
    });
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    let report = report?;
    print_study_report(&report, &study);
    anyhow::ensure!(
        report.interrupted == 0,
        "interrupted: {} cases not run (run the same command again to resume)",
        report.interrupted
    );
    Ok(())
}

/// The shard to run: `--shard i/n`, else one a batch system's environment gives (printed).
fn resolve_shard(
    shard: Option<&str>,
    shard_count: Option<usize>,
) -> Result<Option<(usize, usize)>> {
    Ok(match shard {
        Some(text) => Some(quadlab::study::parse_shard(text)?),
        None => {
            let env = quadlab::study::from_env(&|k| std::env::var(k).ok(), shard_count)?;
            env.map(|s| {
                println!("shard {}/{} (from {})", s.index, s.count, s.why);
                (s.index, s.count)
            })
        }
    })
}

/// What a study run did, and a warning when skipped cases came from other sources.
fn print_study_report(report: &quadlab::study::StudyReport, study: &quadlab::study::Study) {
    println!(
        "ran {} ({} replacing records of other settings), skipped {} (done before with the same settings); results of {} cases in {}/results.csv and results.json",
        report.ran,
        report.stale,
        report.skipped,
        report.gathered,
        study.out.display()
    );
    if report.other_build > 0 {
        println!(
            "note: {} of the skipped cases were run by a build of quadlab from other sources (src/, mjcf/ or Cargo.lock changed since); if the change can alter results, clear {} and run again",
            report.other_build,
            study.out.display()
        );
    }
}

fn inspect(path: &PathBuf) -> Result<()> {
    let mut plant = MujocoPlant::load(path)?;
    let info = plant.info()?;
    println!("model      {}", info.path.display());
    println!("timestep   {} s", info.timestep);
    println!("bodies     {}", info.bodies.len());
    for (name, mass) in &info.bodies {
        println!("  {name:<12} {mass:>8.4} kg");
    }
    println!("total mass {:.4} kg", info.srb.mass);
    println!("composite inertia about the CoM, trunk frame, stand pose (kg m^2):");
    for r in 0..3 {
        let row = info.srb.inertia.row(r);
        println!("  [{:>9.5} {:>9.5} {:>9.5}]", row[0], row[1], row[2]);
    }
    println!("joints     {}", info.joints.len());
    for (name, [lo, hi]) in &info.joints {
        println!("  {name:<16} [{lo:>8.4}, {hi:>8.4}] rad");
    }
    println!("actuators  {}", info.actuators.len());
    for (name, joint, kind, [lo, hi]) in &info.actuators {
        println!("  {name:<12} -> {joint:<16} {kind:<15} torque [{lo:>6.1}, {hi:>6.1}] N m");
    }
    println!("keyframe   {}", info.keyframe);
    println!("feet (start pose, world; the rule that found each)");
    for foot in &info.feet {
        let p = foot.position;
        let found = format!("{} ({})", foot.point, foot.rule.for_leg(foot.leg));
        println!(
            "  {:<3} ({:>7.4}, {:>7.4}, {:>7.4}) m  {found}",
            foot.leg, p.x, p.y, p.z
        );
    }
    println!("trunk height at start: {:.4} m", info.stand_height);
    if plant.keyframe_lift() > 0.0 {
        println!(
            "  (keyframe `{}` raised {:.1} cm so that its lowest foot rests on the floor)",
            info.keyframe,
            plant.keyframe_lift() * 100.0
        );
    }
    let (scale, a1) = (plant.robot_scale(), quadlab::plant::mujoco::a1_scale());
    let r = scale.ratios(&a1);
    println!(
        "scale to the A1: mass {:.3} kg (M = {:.3}), leg {:.4} m (L = {:.3}), standing CoM {:.4} m (H = {:.3}), foot radius {:.4} m",
        scale.mass, r.mass, scale.leg_length, r.length, scale.stand_height, r.height, scale.foot_radius
    );
    println!("robot-scaled defaults (src/model/scale.rs; a scenario that sets a key keeps it)");
    let defaults = Scenario::parse("duration = 1.0", Path::new("defaults.toml"), &[])?;
    for (key, rule, value) in defaults.scaled_to(&scale, &a1).scaled_values() {
        println!("  {key:<28} {value:>10.4}   ({rule:?})");
    }
    Ok(())
}

fn stand(path: &PathBuf, duration: f64, stop: &StopToken) -> Result<()> {
    anyhow::ensure!(
        duration > 0.0 && duration <= 3600.0,
        "--duration must be in (0, 3600] s, got {duration}"
    );
    let mut plant = MujocoPlant::load(path)?;
    let scale = plant.robot_scale();
    let ratios = scale.ratios(&quadlab::plant::mujoco::a1_scale());
    let hold = JointHold::about(
        plant.state().joint_positions,
        &ratios,
        &scale,
        *plant.torque_limits(),
    );
    let steps = (duration / plant.timestep()).round() as usize;
    let start = Instant::now();
    for _ in 0..steps {
        anyhow::ensure!(!stop.requested(), "interrupted");
        let tau = hold.torques(plant.state());
        plant
            .step_torques(&tau)
            .context("standing with the joint PD hold")?;
    }
    let wall = start.elapsed().as_secs_f64();
    let s = plant.state();
    let weight = plant.srb_params().mg();
    let support: f64 = s.feet.iter().map(|f| f.force.z).sum();
    println!("joint-space PD hold on {} for {duration} s", path.display());
    println!("  trunk height      {:.4} m", s.trunk_position.z);
    println!(
        "  roll, pitch       {:.3}°, {:.3}°",
        s.euler.x.to_degrees(),
        s.euler.y.to_degrees()
    );
    println!(
        "  feet in contact   {}",
        s.feet.iter().filter(|f| f.contact).count()
    );
    println!("  Σ foot fz / m g   {:.4}", support / weight);
    println!("  real-time factor  {:.1}x", duration / wall);
    Ok(())
}

fn bench(
    mjcf: &std::path::Path,
    scenario: &std::path::Path,
    duration: f64,
    steps: usize,
    overrides: &[String],
    stop: &StopToken,
) -> Result<()> {
    anyhow::ensure!(
        (1..=100_000_000).contains(&steps),
        "--steps must be in 1..=100000000, got {steps}"
    );
    let mut overrides = overrides.to_vec();
    overrides.push(format!("duration={duration}"));
    let scenario = Scenario::locate(scenario, &overrides)?;
    let report = quadlab::sim::bench::bench(mjcf, steps, &scenario, &[5, 10, 20, 40], stop)?;
    let table = quadlab::sim::bench_table::table(&report, mjcf, &scenario.name, duration);
    print!("{table}");
    Ok(())
}

/// A progress bar of `len` steps drawn with `template` to `target`.
fn progress_bar(
    len: u64,
    template: &str,
    target: indicatif::ProgressDrawTarget,
) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::with_draw_target(Some(len), target);
    bar.set_style(
        indicatif::ProgressStyle::with_template(template)
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar
}
