//! What a running [`Simulation`] shows of itself: the robot's true state, what the
//! controller saw, the command, the gait, the latest plan and the metrics so far.

use super::metrics::{Metrics, Status};
use super::simulation::{PlannerTick, Simulation};
use crate::control::critic::CriticReport;
use crate::locomotion::reference::Command;
use crate::model::srb::NLEGS;
use crate::plant::{Plant, RobotState, NJOINTS};

impl Simulation<'_> {
    /// The robot's state now.
    pub fn state(&self) -> &RobotState {
        self.plant.state()
    }

    /// What the controller saw at the latest step: its estimate completed by its nominal
    /// model, with any observation noise (the initial state before the first step).
    pub fn estimate(&self) -> &RobotState {
        &self.seen.estimate
    }

    /// The command timeline's command (heading frame) as of the latest planner tick.
    pub fn command(&self) -> Command {
        self.drivers.target
    }

    /// Each leg's phase in its gait cycle, in [0, 1) (stance while below the duty), at the
    /// latest step's instant: the controller's clock, as [`Simulation::estimate`].
    pub fn gait_phase(&self) -> [f64; NLEGS] {
        let k = self.seen.perceived.unwrap_or(0);
        self.control.legs.phase(k as f64 * self.clock.dt)
    }

    /// The motor ranges of the controller's model, `[min, max]` per joint (N·m).
    pub fn torque_limits(&self) -> &[[f64; 2]; NJOINTS] {
        self.control.legs.torque_limits()
    }

    /// Physics timestep (s).
    pub fn timestep(&self) -> f64 {
        self.clock.dt
    }

    /// Simulation time (s).
    pub fn time(&self) -> f64 {
        self.clock.sim_time
    }

    /// The scenario's duration (s).
    pub fn duration(&self) -> f64 {
        self.scenario.duration
    }

    /// How the run ended, once it has (`None` while it runs).
    pub fn status(&self) -> Option<Status> {
        self.ended.as_ref().map(|(status, _)| *status)
    }

    /// The contact schedule the latest plan was made with, one entry per horizon step.
    pub fn contact_schedule(&self) -> &[[bool; 4]] {
        &self.control.schedule.contacts
    }

    /// The force planner's latest tick.
    pub fn plan(&self) -> Option<&PlannerTick> {
        self.control.has_tick.then_some(&self.control.tick)
    }

    /// The critic's state, for planners that have one.
    pub fn critic(&self) -> Option<CriticReport> {
        self.control.planner.critic()
    }

    /// The metrics so far.
    pub fn metrics(&self) -> &Metrics {
        &self.report.metrics
    }
}
