//! Run metrics, accumulated per MPC tick, and the summary a run writes.

use crate::model::legs;
use serde::{Deserialize, Serialize};

use crate::locomotion::reference::Command;
use crate::model::rotation::rot_z;
use crate::model::srb::{self, Forces, State, THETA, V};
use crate::sim::histogram::TimeHistogram;

pub use crate::telemetry::Status;

/// Accumulates per-tick quantities.
#[derive(Clone, Debug, Default)]
pub struct Metrics {
    ticks: usize,
    start: Option<State>,
    last: Option<State>,
    sum_forward: f64,
    sum_lateral: f64,
    sum_roll2: f64,
    sum_pitch2: f64,
    sum_height_err2: f64,
    accumulated_cost: f64,
    /// Planner times (constant memory).
    solve_ms: TimeHistogram,
    qp_iterations: u64,
    window: Window,
    /// Leg-ticks scheduled in stance, and those of them whose foot sensed no contact.
    scheduled_stance: usize,
    stance_without_contact: usize,
    /// Σ f_z dt of the commanded stance forces on feet without contact (N·s).
    force_without_contact: f64,
}

/// Sums over the tracking window: the last [`TRACKING_WINDOW`] seconds of the run.
#[derive(Clone, Debug, Default)]
struct Window {
    /// When the window opens (s).
    opens: f64,
    ticks: usize,
    first_yaw: Option<(f64, f64)>,
    last_yaw: (f64, f64),
    measured: [f64; 2],
    commanded: [f64; 3],
}

/// The length of the window over which command tracking is scored (s).
pub const TRACKING_WINDOW: f64 = 5.0;

/// Command tracking over the last [`TRACKING_WINDOW`] seconds of a run (the whole run when
/// it is shorter; absent when the run ended before the window opened).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Tracking {
    /// The window's length (s): the run's last 5 s, or less when the run ended before.
    pub window_s: f64,
    /// Mean commanded (forward, lateral) speed in the heading frame (m/s) and yaw rate
    /// (rad/s) over the window.
    pub commanded: [f64; 3],
    /// Mean measured (forward, lateral) speed in the heading frame (m/s), and the yaw change
    /// over the window's time (rad/s).
    pub measured: [f64; 3],
}

impl Tracking {
    /// `|measured − commanded| / |commanded|` per axis, or `None` for an axis not commanded
    /// (|command| < 1e-6).
    pub fn relative_error(&self) -> [Option<f64>; 3] {
        std::array::from_fn(|i| {
            let c = self.commanded[i];
            (c.abs() >= 1e-6).then(|| (self.measured[i] - c).abs() / c.abs())
        })
    }
}

/// The numbers a run reports (keys fixed: scripts depend on them).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// `completed`, `fell` or `diverged`.
    pub status: Status,
    /// Why it ended early, if it did.
    pub reason: Option<String>,
    /// Simulated time (s).
    pub sim_time_s: f64,
    /// Wall time (s).
    pub wall_time_s: f64,
    /// Simulated over wall time.
    pub real_time_factor: f64,
    /// Horizontal distance between the first and last CoM positions (m).
    pub distance_m: f64,
    /// Mean forward speed in the heading frame (m/s).
    pub mean_forward_speed_mps: f64,
    /// Mean lateral speed in the heading frame (m/s).
    pub mean_lateral_speed_mps: f64,
    /// Mean yaw rate: yaw change over time (rad/s).
    pub mean_yaw_rate_rps: f64,
    /// RMS roll (degrees).
    pub rms_roll_deg: f64,
    /// RMS pitch (degrees).
    pub rms_pitch_deg: f64,
    /// RMS CoM height error against the reference (m).
    pub rms_height_error_m: f64,
    /// Σ r over MPC ticks.
    pub accumulated_running_cost: f64,
    /// Mean r over MPC ticks.
    pub mean_running_cost: f64,
    /// Mean planner time per tick (ms).
    pub mpc_solve_ms_mean: f64,
    /// 99th percentile planner time (ms).
    pub mpc_solve_ms_p99: f64,
    /// Largest planner time (ms).
    pub mpc_solve_ms_max: f64,
    /// Mean QP iterations per tick.
    pub qp_iterations_mean: f64,
    /// Ticks that fell back because the QP did not solve.
    pub solver_fallbacks: usize,
    /// QPs the Riccati solver did not solve, so Clarabel solved them (0 with Clarabel alone).
    #[serde(default)]
    pub riccati_fallbacks: usize,
    /// MPC ticks run.
    pub mpc_ticks: usize,
    /// Final CoM position (m).
    pub final_position: [f64; 3],
    /// Final yaw, unwrapped (rad).
    pub final_yaw_rad: f64,
    /// Command tracking over the run's last 5 s (absent when it ended before them).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tracking: Option<Tracking>,
    /// Planner ticks × legs scheduled in stance whose foot sensed no contact, over those
    /// scheduled in stance.
    #[serde(default)]
    pub stance_without_contact_fraction: f64,
    /// Normal impulse commanded on stance feet whose sensor reported no contact (N·s).
    #[serde(default)]
    pub force_without_contact_ns: f64,
    /// RMS error of the trunk velocity the controller saw, against the truth (m/s; zero
    /// with `estimator.kind = "ground_truth"` and no observation noise).
    #[serde(default)]
    pub estimator_velocity_rms_mps: f64,
    /// Horizontal error of the trunk position the controller saw at the run's end (m).
    #[serde(default)]
    pub estimator_position_drift_m: f64,
    /// RMS error of the trunk height the controller saw (m).
    #[serde(default)]
    pub estimator_height_rms_m: f64,
    /// The RQL critic at the end of the run (absent for MPC).
    pub critic: Option<CriticSummary>,
    /// The model mismatch the run used.
    pub mismatch: crate::plant::mismatch::Mismatch,
    /// What the seed drew (absent when nothing is randomised).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub randomization: Option<crate::sim::random::Draws>,
}

/// The critic's final state in a summary.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CriticSummary {
    /// Final weights (12 state, 3 force).
    pub weights: Vec<f64>,
    /// RMS TD residual over the buffer after the last update.
    pub td_residual: f64,
    /// Transitions in the buffer.
    pub buffer_fill: usize,
    /// Updates run.
    pub updates: usize,
    /// The weights it started from.
    pub initial_weights: Vec<f64>,
    /// How far the parameters moved: `‖θ − θ₀‖ / ‖θ₀‖` (Euclidean; the weights `w` of the
    /// diagonal critic, `[L | h]` of `full` and `mlp`).
    pub weight_change: f64,
    /// RMS TD residual at the initial weights when learning started (NaN if it never did;
    /// written as `null`).
    pub td_residual_first: Option<f64>,
}

impl From<crate::control::critic::CriticReport> for CriticSummary {
    fn from(r: crate::control::critic::CriticReport) -> Self {
        Self {
            weights: r.weights.to_vec(),
            td_residual: r.td_residual,
            buffer_fill: r.buffer_fill,
            updates: r.updates,
            initial_weights: r.initial_weights.to_vec(),
            weight_change: r.parameter_change,
            td_residual_first: Some(r.td_residual_first).filter(|v| v.is_finite()),
        }
    }
}

/// How a run ended and what its parts report, for [`Metrics::summary`].
pub struct RunEnd {
    /// How it ended.
    pub status: Status,
    /// Why it ended early, if it did.
    pub reason: Option<String>,
    /// Simulated time (s).
    pub sim_time: f64,
    /// Wall time (s).
    pub wall_time: f64,
    /// The planner's accounting.
    pub planner: PlannerStats,
    /// The estimator's errors.
    pub estimator: crate::estimator::accuracy::AccuracySummary,
    /// The mismatch the run used.
    pub mismatch: crate::plant::mismatch::Mismatch,
    /// What the seed drew (none when nothing is randomised).
    pub randomization: Option<crate::sim::random::Draws>,
}

/// What the force planner counted over a run.
pub struct PlannerStats {
    /// Ticks that fell back because the QP did not solve.
    pub fallbacks: usize,
    /// QPs the Riccati solver handed to Clarabel.
    pub riccati_fallbacks: usize,
    /// The critic at the end (RQL).
    pub critic: Option<CriticSummary>,
}

impl Summary {
    /// The summary without its wall-clock fields (those differ between identical runs).
    pub fn deterministic(&self) -> Summary {
        Summary {
            wall_time_s: 0.0,
            real_time_factor: 0.0,
            mpc_solve_ms_mean: 0.0,
            mpc_solve_ms_p99: 0.0,
            mpc_solve_ms_max: 0.0,
            ..self.clone()
        }
    }
}

impl Metrics {
    /// Metrics for a run of `duration` s: command tracking is scored over its last
    /// [`TRACKING_WINDOW`] seconds.
    pub fn new(duration: f64) -> Self {
        Self {
            window: Window {
                opens: duration - TRACKING_WINDOW,
                ..Window::default()
            },
            ..Self::default()
        }
    }

    /// Adds the command in force at tick time `t` to the tracking window (call once per tick,
    /// after [`Metrics::tick`]).
    pub fn track(&mut self, t: f64, x: &State, command: &Command) {
        let w = &mut self.window;
        if t + 1e-9 < w.opens {
            return;
        }
        let yaw = (t, x[THETA + 2]);
        w.first_yaw.get_or_insert(yaw);
        w.last_yaw = yaw;
        let heading = rot_z(x[THETA + 2]).transpose() * srb::block(x, V);
        w.ticks += 1;
        w.measured[0] += heading.x;
        w.measured[1] += heading.y;
        w.commanded[0] += command.vx;
        w.commanded[1] += command.vy;
        w.commanded[2] += command.yaw_rate;
    }

    /// Adds one tick: the state (yaw unwrapped), the desired state, its running cost, the
    /// planner time and iterations.
    pub fn tick(
        &mut self,
        x: &State,
        x_des: &State,
        cost: f64,
        solve_time: f64,
        qp_iterations: u32,
    ) {
        self.ticks += 1;
        if self.start.is_none() {
            self.start = Some(*x);
        }
        self.last = Some(*x);
        let heading = rot_z(x[THETA + 2]).transpose() * srb::block(x, V);
        self.sum_forward += heading.x;
        self.sum_lateral += heading.y;
        self.sum_roll2 += x[THETA].powi(2);
        self.sum_pitch2 += x[THETA + 1].powi(2);
        self.sum_height_err2 += (x[2] - x_des[2]).powi(2);
        self.accumulated_cost += cost;
        self.solve_ms.add(solve_time * 1e3);
        self.qp_iterations += qp_iterations as u64;
    }

    /// Adds one planner tick's contact schedule against the feet's sensors.
    pub fn contacts(&mut self, scheduled: &[bool; 4], sensed: &[bool; 4]) {
        for (s, c) in scheduled.iter().zip(sensed) {
            self.scheduled_stance += *s as usize;
            self.stance_without_contact += (*s && !*c) as usize;
        }
    }

    /// Adds one physics step of `dt`: the normal forces commanded on stance feet whose
    /// sensors report no contact.
    pub fn unsupported_force(
        &mut self,
        forces: &Forces,
        stance: &[bool; 4],
        sensed: &[bool; 4],
        dt: f64,
    ) {
        for leg in 0..4 {
            if stance[leg] && !sensed[leg] {
                self.force_without_contact += forces[legs::normal(leg)].max(0.0) * dt;
            }
        }
    }

    fn tracking(&self) -> Option<Tracking> {
        let w = &self.window;
        let (t0, yaw0) = w.first_yaw?;
        let (t1, yaw1) = w.last_yaw;
        let n = w.ticks as f64;
        let span = t1 - t0;
        Some(Tracking {
            window_s: span,
            commanded: w.commanded.map(|c| c / n),
            measured: [
                w.measured[0] / n,
                w.measured[1] / n,
                if span > 0.0 {
                    (yaw1 - yaw0) / span
                } else {
                    0.0
                },
            ],
        })
    }

    /// Planner ticks so far.
    pub fn ticks(&self) -> usize {
        self.ticks
    }

    /// Σ r so far.
    pub fn accumulated_cost(&self) -> f64 {
        self.accumulated_cost
    }

    /// The run's summary, built once from these metrics and what the rest of the run
    /// reports: how it ended, its planner's accounting, its estimator's errors.
    pub fn summary(&self, end: RunEnd) -> Summary {
        let RunEnd {
            status,
            reason,
            sim_time,
            wall_time,
            planner,
            estimator,
            mismatch,
            randomization,
        } = end;
        let n = self.ticks.max(1) as f64;
        let ms = &self.solve_ms;
        let (start, last) = (
            self.start.unwrap_or_default(),
            self.last.unwrap_or_default(),
        );
        let span = sim_time.max(1e-9);
        Summary {
            status,
            reason,
            sim_time_s: sim_time,
            wall_time_s: wall_time,
            real_time_factor: sim_time / wall_time.max(1e-9),
            distance_m: (srb::block(&last, 0) - srb::block(&start, 0)).xy().norm(),
            mean_forward_speed_mps: self.sum_forward / n,
            mean_lateral_speed_mps: self.sum_lateral / n,
            mean_yaw_rate_rps: (last[THETA + 2] - start[THETA + 2]) / span,
            rms_roll_deg: (self.sum_roll2 / n).sqrt().to_degrees(),
            rms_pitch_deg: (self.sum_pitch2 / n).sqrt().to_degrees(),
            rms_height_error_m: (self.sum_height_err2 / n).sqrt(),
            accumulated_running_cost: self.accumulated_cost,
            mean_running_cost: self.accumulated_cost / n,
            mpc_solve_ms_mean: ms.sum() / n,
            mpc_solve_ms_p99: ms.quantile(0.99),
            mpc_solve_ms_max: ms.max(),
            qp_iterations_mean: self.qp_iterations as f64 / n,
            solver_fallbacks: planner.fallbacks,
            riccati_fallbacks: planner.riccati_fallbacks,
            mpc_ticks: self.ticks,
            final_position: [last[0], last[1], last[2]],
            final_yaw_rad: last[THETA + 2],
            tracking: self.tracking(),
            stance_without_contact_fraction: self.stance_without_contact as f64
                / self.scheduled_stance.max(1) as f64,
            force_without_contact_ns: self.force_without_contact,
            estimator_velocity_rms_mps: estimator.velocity_rms_mps,
            estimator_position_drift_m: estimator.position_drift_m,
            estimator_height_rms_m: estimator.height_rms_m,
            critic: planner.critic,
            mismatch,
            randomization,
        }
    }
}
