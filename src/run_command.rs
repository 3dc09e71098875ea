//! `quadlab run`: one scenario with its outputs (summary, timeseries, recording), and
//! `--resume`, which keeps a record written for the same scenario.

use std::io::IsTerminal as _;
use std::time::Instant;

use anyhow::{Context, Result};
use quadlab::scenario::Scenario;
use quadlab::sim::metrics::{Status, Summary};
use quadlab::sim::record::RunRecord;
use quadlab::sim::{SimOptions, StopToken};
use quadlab::telemetry::rerun::{RerunOptions, RerunSink, Target};
use quadlab::telemetry::tee::Tee;
use quadlab::telemetry::timeseries::TimeseriesSink;
use quadlab::telemetry::Sink;

use super::progress_bar;

/// `quadlab run --resume`: whether `out`'s record was written for the scenario at `path`
/// with `overrides` (then it is kept, and checked against `require_stable`).
pub(crate) fn kept(
    path: &std::path::Path,
    out: Option<&std::path::Path>,
    overrides: &[String],
    require_stable: bool,
) -> Result<bool> {
    let scenario = Scenario::locate(path, overrides)?;
    let file = out.context("--resume needs --out")?.join("summary.json");
    let Some(fresh) = RunRecord::freshness(&file, &scenario) else {
        return Ok(false);
    };
    if !fresh.current() {
        println!(
            "{} was written for other settings ({}): running again",
            file.display(),
            fresh.changed.join(", ")
        );
        return Ok(false);
    }
    let record = RunRecord::read(&file)?;
    println!(
        "{} was written for this scenario: kept, not run again",
        file.display()
    );
    if fresh.other_build {
        println!("note: it was run by a build of quadlab from other sources (src/, mjcf/ or Cargo.lock changed since)");
    }
    if require_stable && record.summary.status != Status::Completed {
        anyhow::bail!(
            "the kept run did not complete: {}",
            record.summary.reason.as_deref().unwrap_or("unstable")
        );
    }
    Ok(true)
}

pub(crate) fn run_scenario(
    path: &std::path::Path,
    out: Option<&std::path::Path>,
    mjcf: Option<&std::path::Path>,
    overrides: &[String],
    require_stable: bool,
    target: Option<Target>,
    stop: StopToken,
) -> Result<()> {
    let scenario = Scenario::locate(path, overrides)?;
    if let Some(dir) = out {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("cannot create output directory {}", dir.display()))?;
    }
    let target = target
        .or_else(|| scenario.output.rrd.clone().map(Target::File))
        .or_else(|| {
            out.filter(|_| scenario.output.record)
                .map(|dir| Target::File(dir.join("recording.rrd")))
        });
    // Open the recording before simulating, so an unwritable path fails first.
    let mut recorder = target
        .as_ref()
        .map(|t| open_recording(t, &scenario))
        .transpose()?;
    let mut timeseries = match out.filter(|_| scenario.output.timeseries) {
        Some(dir) => Some(TimeseriesSink::create(&dir.join("timeseries.csv"))?),
        None => None,
    };
    let mut none = ();
    let recorder: &mut dyn Sink = match recorder.as_mut() {
        Some(sink) => sink,
        None => &mut none,
    };
    let options = SimOptions {
        mjcf: mjcf.map(std::path::Path::to_path_buf),
        stop,
    };
    let bar = run_progress_bar(scenario.duration);
    let started = Instant::now();
    let mut progress = |t: f64| {
        if let Some(bar) = &bar {
            if bar.is_hidden() && started.elapsed().as_secs_f64() > 2.0 {
                bar.set_draw_target(indicatif::ProgressDrawTarget::stderr());
            }
            bar.set_position((t * 1000.0) as u64);
            bar.set_message(format!("{t:.1} / {} s", scenario.duration));
        }
    };
    let summary = match timeseries.as_mut() {
        Some(ts) => quadlab::sim::run_with_progress(
            &scenario,
            &options,
            &mut Tee(recorder, ts),
            &mut progress,
        ),
        None => quadlab::sim::run_with_progress(&scenario, &options, recorder, &mut progress),
    };
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    let summary = summary?;
    if let Some(Target::File(file)) = &target {
        announce_recording(file);
    }
    print_summary(&scenario, &summary);
    if let Some(dir) = out {
        let file = dir.join("summary.json");
        RunRecord::new(summary.clone(), &scenario).write(&file)?;
        println!("summary written to {}", file.display());
    }
    if require_stable && summary.status != Status::Completed {
        anyhow::bail!(
            "run did not complete: {}",
            summary.reason.as_deref().unwrap_or("unstable")
        );
    }
    Ok(())
}

/// The run's Rerun recording at `target`.
fn open_recording(target: &Target, scenario: &Scenario) -> Result<RerunSink> {
    Ok(RerunSink::create(
        target,
        &RerunOptions {
            frame_rate: scenario.output.frame_rate,
            recording_id: format!("{}-seed{}", scenario.name, scenario.seed),
            solve_times: scenario.output.solve_times,
        },
    )?)
}

/// A progress bar for runs that take more than a moment (it shows after 2 s), on a
/// terminal only.
fn run_progress_bar(duration: f64) -> Option<indicatif::ProgressBar> {
    std::io::stderr().is_terminal().then(|| {
        progress_bar(
            (duration * 1000.0).round() as u64,
            "{bar:40} {msg} simulated, {elapsed} elapsed, ETA {eta}",
            indicatif::ProgressDrawTarget::hidden(),
        )
    })
}

/// Says where the recording went and how to open it.
fn announce_recording(file: &std::path::Path) {
    let size = std::fs::metadata(file).map(|m| m.len()).unwrap_or(0);
    println!(
        "recording written to {} ({:.1} MB); open it with `rerun {}` (viewer: pip install rerun-sdk=={})",
        file.display(),
        size as f64 / 1e6,
        file.display(),
        quadlab::telemetry::rerun::RERUN_VERSION
    );
}

fn print_summary(scenario: &Scenario, s: &Summary) {
    println!(
        "scenario {} ({:?}, N = {}): {:?}",
        scenario.name, scenario.controller.kind, scenario.controller.mpc.horizon, s.status
    );
    if let Some(r) = &s.reason {
        println!("  {r}");
    }
    println!(
        "  sim time          {:.2} s ({:.1}x real time)",
        s.sim_time_s, s.real_time_factor
    );
    println!("  distance          {:.3} m", s.distance_m);
    println!(
        "  mean speed        forward {:.3} m/s, lateral {:.3} m/s, yaw {:.3} rad/s",
        s.mean_forward_speed_mps, s.mean_lateral_speed_mps, s.mean_yaw_rate_rps
    );
    println!(
        "  rms roll, pitch   {:.3}°, {:.3}°",
        s.rms_roll_deg, s.rms_pitch_deg
    );
    println!("  rms height error  {:.4} m", s.rms_height_error_m);
    println!(
        "  running cost      accumulated {:.4}, mean {:.5}",
        s.accumulated_running_cost, s.mean_running_cost
    );
    println!("  MPC solve         mean {:.3} ms, p99 {:.3} ms, max {:.3} ms, {:.1} QP iterations, {} fallbacks, {} Riccati → Clarabel", s.mpc_solve_ms_mean, s.mpc_solve_ms_p99, s.mpc_solve_ms_max, s.qp_iterations_mean, s.solver_fallbacks, s.riccati_fallbacks);
}
