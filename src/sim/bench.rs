//! `quadlab bench`: the raw MuJoCo step rate beside the closed-loop rate with the MPC at
//! several horizons, and RQL's learning tick beside its frozen one, measured in one
//! process so the ratios are comparable.

use std::path::Path;
use std::time::Instant;

use super::critic_bench::{time_critic_ticks, CriticTickTime};
use super::metrics::Status;
use super::run::run;
use super::simulation::{RunError, SimOptions};
use super::stop::StopToken;
use crate::estimator::EstimatorKind;
use crate::locomotion::joint_hold::JointHold;
use crate::plant::mujoco::MujocoPlant;
use crate::plant::PlantError;
use crate::scenario::Scenario;
use crate::telemetry::rerun::{RerunOptions, RerunSink, Target};

/// One closed-loop measurement.
#[derive(Clone, Debug)]
pub struct LoopRate {
    /// Horizon N.
    pub horizon: usize,
    /// What the controller sees (the row's label): "truth" or "kf".
    pub estimator: &'static str,
    /// Physics steps per wall second.
    pub steps_per_s: f64,
    /// Simulated seconds per wall second.
    pub real_time_factor: f64,
    /// Mean MPC tick (ms).
    pub mpc_ms: f64,
    /// Share of the wall time spent in the MPC.
    pub mpc_share: f64,
    /// Interior-point iterations per tick.
    pub qp_iterations: f64,
}

/// Closed loop with the Rerun sink on beside off.
#[derive(Clone, Debug)]
pub struct RecordingCost {
    /// Horizon N.
    pub horizon: usize,
    /// Wall time without telemetry (s).
    pub off_s: f64,
    /// Wall time with the Rerun sink writing a file at the default rates (s).
    pub on_s: f64,
    /// Size of the recording (bytes).
    pub bytes: u64,
}

/// A bench report.
#[derive(Clone, Debug)]
pub struct BenchReport {
    /// Raw physics steps per wall second (PD hold, state extraction included).
    pub raw_steps_per_s: f64,
    /// Plant timestep (s).
    pub timestep: f64,
    /// Closed-loop rates.
    pub loops: Vec<LoopRate>,
    /// Recording overhead at N = 10.
    pub recording: Option<RecordingCost>,
    /// RQL's tick outside the loop, each critic model learning against frozen, at N = 5
    /// and 10.
    pub critic_ticks: Vec<CriticTickTime>,
}

/// Times `raw_steps` raw steps of `mjcf`, then `scenario` for each horizon.
pub fn bench(
    mjcf: &Path,
    raw_steps: usize,
    scenario: &Scenario,
    horizons: &[usize],
    stop: &StopToken,
) -> Result<BenchReport, RunError> {
    let interrupted = || RunError::Interrupted;
    let mut plant = MujocoPlant::load(mjcf)?;
    let hold = JointHold::stand(*plant.torque_limits());
    // A warm-up, then the fastest of three timed thirds: the raw rate is the baseline of
    // every ratio, so one slow stretch (a cold cache, a clock ramping up) must not inflate
    // the ratios.
    let mut step = |n: usize| -> Result<f64, RunError> {
        let start = Instant::now();
        for _ in 0..n {
            if stop.requested() {
                return Err(interrupted());
            }
            let tau = hold.torques(plant.state());
            plant
                .step_torques(&tau)
                .map_err(|e: PlantError| RunError::Plant(e))?;
        }
        Ok(start.elapsed().as_secs_f64())
    };
    step(raw_steps / 10)?;
    let third = (raw_steps / 3).max(1);
    let mut fastest = f64::INFINITY;
    for _ in 0..3 {
        fastest = fastest.min(step(third)?);
    }
    let raw_steps_per_s = third as f64 / fastest;
    let timestep = plant.timestep();
    let options = SimOptions {
        mjcf: Some(mjcf.to_path_buf()),
        stop: stop.clone(),
    };
    let mut loops = Vec::new();
    for &n in horizons {
        let mut s = scenario.clone();
        s.controller.mpc.horizon = n;
        loops.push(loop_rate(&s, &options, timestep, "truth")?);
    }
    // The Kalman filter's cost: N = 10 with the controller on the filter's estimate.
    let mut s = scenario.clone();
    s.controller.mpc.horizon = 10;
    s.estimator.kind = EstimatorKind::Kf;
    loops.push(loop_rate(&s, &options, timestep, "kf")?);
    let recording = recording_cost(scenario, &options)?;
    let mut critic_ticks = Vec::new();
    for n in [5, 10] {
        critic_ticks.extend(time_critic_ticks(
            n,
            CRITIC_BLOCKS,
            CRITIC_BLOCK_TICKS,
            stop,
        )?);
    }
    Ok(BenchReport {
        raw_steps_per_s,
        timestep,
        loops,
        recording: Some(recording),
        critic_ticks,
    })
}

/// The fastest of three runs of `s` (runs are deterministic: the three differ only in wall
/// time, so one slow stretch does not count), as a closed-loop rate labelled `estimator`.
fn loop_rate(
    s: &Scenario,
    options: &SimOptions,
    timestep: f64,
    estimator: &'static str,
) -> Result<LoopRate, RunError> {
    let mut summary = run(s, options, &mut ())?;
    for _ in 0..2 {
        if summary.status == Status::Interrupted {
            break;
        }
        let again = run(s, options, &mut ())?;
        if again.wall_time_s < summary.wall_time_s {
            summary = again;
        }
    }
    if summary.status == Status::Interrupted {
        return Err(RunError::Interrupted);
    }
    let steps = summary.sim_time_s / timestep;
    Ok(LoopRate {
        horizon: s.controller.mpc.horizon,
        estimator,
        steps_per_s: steps / summary.wall_time_s,
        real_time_factor: summary.real_time_factor,
        mpc_ms: summary.mpc_solve_ms_mean,
        mpc_share: summary.mpc_solve_ms_mean * 1e-3 * summary.mpc_ticks as f64
            / summary.wall_time_s,
        qp_iterations: summary.qp_iterations_mean,
    })
}

/// `scenario` at N = 10 with the Rerun sink writing a file beside telemetry off.
fn recording_cost(scenario: &Scenario, options: &SimOptions) -> Result<RecordingCost, RunError> {
    let mut s = scenario.clone();
    s.controller.mpc.horizon = 10;
    let path = std::env::temp_dir().join(format!("quadlab-bench-{}.rrd", std::process::id()));
    let recording = RerunOptions {
        frame_rate: s.output.frame_rate,
        recording_id: "bench".into(),
        solve_times: false,
    };
    // Like with like: both timed around the whole run (the plant's build included, and
    // for the recording the sink's creation and the file's completion), fastest of three.
    let mut off_s = f64::INFINITY;
    let mut on_s = f64::INFINITY;
    for _ in 0..3 {
        let start = Instant::now();
        run(&s, options, &mut ())?;
        off_s = off_s.min(start.elapsed().as_secs_f64());
        let start = Instant::now();
        let mut sink = RerunSink::create(&Target::File(path.clone()), &recording)?;
        run(&s, options, &mut sink)?;
        on_s = on_s.min(start.elapsed().as_secs_f64());
    }
    let bytes = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
    let _ = std::fs::remove_file(&path);
    Ok(RecordingCost {
        horizon: 10,
        off_s,
        on_s,
        bytes,
    })
}

/// Pairs of blocks (frozen, learning) per critic model and horizon, and ticks per block.
const CRITIC_BLOCKS: usize = 301;
const CRITIC_BLOCK_TICKS: usize = 20;
