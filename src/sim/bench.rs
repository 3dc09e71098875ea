//! `quadlab bench`: the raw MuJoCo step rate beside the closed-loop rate with the MPC at
//! several horizons, measured in one process so the ratios are comparable.

use std::path::Path;
use std::time::Instant;

use super::runner::{self, RunError};
use crate::locomotion::joint_hold::JointHold;
use crate::plant::mujoco::MujocoPlant;
use crate::plant::PlantError;
use crate::scenario::Scenario;

/// One closed-loop measurement.
#[derive(Clone, Debug)]
pub struct LoopRate {
    /// Horizon N.
    pub horizon: usize,
    /// Physics steps per wall second.
    pub steps_per_s: f64,
    /// Simulated seconds per wall second.
    pub real_time_factor: f64,
    /// Mean MPC tick (ms).
    pub mpc_ms: f64,
    /// Share of the wall time spent in the MPC.
    pub mpc_share: f64,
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
}

/// Times `raw_steps` raw steps of `mjcf`, then `scenario` for each horizon.
pub fn bench(
    mjcf: &Path,
    raw_steps: usize,
    scenario: &Scenario,
    horizons: &[usize],
) -> Result<BenchReport, RunError> {
    let mut plant = MujocoPlant::load(mjcf)?;
    let hold = JointHold::default();
    let start = Instant::now();
    for _ in 0..raw_steps {
        let tau = hold.torques(plant.state());
        plant
            .step_torques(&tau)
            .map_err(|e: PlantError| RunError::Plant(e))?;
    }
    let raw_steps_per_s = raw_steps as f64 / start.elapsed().as_secs_f64();
    let timestep = plant.timestep();
    let mut loops = Vec::new();
    for &n in horizons {
        let mut s = scenario.clone();
        s.controller.mpc.horizon = n;
        let summary = runner::run(&s, Some(mjcf), &mut ())?;
        let steps = summary.sim_time_s / timestep;
        loops.push(LoopRate {
            horizon: n,
            steps_per_s: steps / summary.wall_time_s,
            real_time_factor: summary.real_time_factor,
            mpc_ms: summary.mpc_solve_ms_mean,
            mpc_share: summary.mpc_solve_ms_mean * 1e-3 * summary.mpc_ticks as f64
                / summary.wall_time_s,
        });
    }
    Ok(BenchReport {
        raw_steps_per_s,
        timestep,
        loops,
    })
}
