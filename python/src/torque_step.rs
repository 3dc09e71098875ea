//! `Torque-v0`'s step of one simulation, shared by the single env (`lib.rs`) and the
//! vector env's shares (`share.rs`): the action clamped to the motor ranges, one physics
//! step (two when it is the scenario's last, so the final state is judged), and the
//! tracking reward while the run goes on.

use quadlab::plant::NJOINTS;
use quadlab::sim::{RunError, Simulation};

use crate::observe::tracking_reward;

/// What one `Torque-v0` step did.
pub struct TorqueStep {
    /// Whether the run goes on.
    pub running: bool,
    /// The tracking reward (0 once the run has ended).
    pub reward: f64,
    /// The torques applied (the action clamped to the motor ranges).
    pub torques: [f64; NJOINTS],
}

/// Steps `sim` under `action` (12 torques, clamped to the model's motor ranges).
pub fn torque_step(sim: &mut Simulation<'static>, action: &[f64]) -> Result<TorqueStep, RunError> {
    let limits = *sim.torque_limits();
    let torques: [f64; NJOINTS] = std::array::from_fn(|j| {
        let [lo, hi] = limits[j];
        action[j].max(lo).min(hi)
    });
    let mut running = sim.step_torques(&torques)?.running();
    let dt = sim.timestep();
    if running && sim.time() >= sim.duration() - 0.5 * dt {
        running = sim.step_torques(&torques)?.running();
    }
    let reward = if running {
        tracking_reward(sim.estimate(), &sim.command(), dt)
    } else {
        0.0
    };
    Ok(TorqueStep {
        running,
        reward,
        torques,
    })
}
