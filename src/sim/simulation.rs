//! The simulation: one scenario on one plant, driven in lockstep — physics at the plant's
//! timestep, leg control every physics step, the force planner every δ — with no wall clock
//! in the loop, so a run is deterministic for a given scenario.
//!
//! One physics step ([`Simulation::step`]) reads like the tick diagram:
//!
//! ```text
//! state ─▶ telemetry frame ─▶ stop / termination check ─▶ disturbances
//!       ─▶ (every δ) command timeline ─▶ reference + footholds ─▶ force planner
//!       ─▶ leg stack ─▶ telemetry tick ─▶ plant step
//! ```
//!
//! ```no_run
//! use quadlab::scenario::Scenario;
//! use quadlab::sim::{SimOptions, Simulation};
//! let scenario = Scenario::load("scenarios/trot.toml", &[]).unwrap();
//! let mut sink = ();
//! let mut sim = Simulation::new(&scenario, &SimOptions::default(), &mut sink).unwrap();
//! while sim.step().unwrap().running() {
//!     let height = sim.state().com_position.z;
//!     # let _ = height;
//! }
//! let summary = sim.finish().unwrap();
//! # let _ = summary;
//! ```

use std::path::PathBuf;

use nalgebra::{SMatrix, SVector};

use super::build::Parts;
pub use super::error::RunError;
use super::lookahead;
use super::metrics::Status;
use super::planner_tick::Robots;
use super::random::observed;
use super::roles::{Clock, Control, Drivers, Reporting, Seen};
use super::sink_slot::SinkSlot;
use super::stop::StopToken;
use super::termination::FallCheck;
use crate::control::critic::NZ;
use crate::control::mpc::{MpcOutput, Terminal};
use crate::control::Sample;
use crate::locomotion::planner::{LegPlan, LegPlanner};
use crate::model::rotation::unwrap_near;
use crate::model::srb::State;
use crate::plant::latency::Delayed;
use crate::plant::{JointTorques, LegCommand, Plant, PlantError, RobotState, StartPose};
use crate::scenario::{PlantKind, Scenario};
use crate::telemetry::{Event, RunInfo, Sink};

/// How a simulation is built, besides its scenario.
#[derive(Clone, Debug, Default)]
pub struct SimOptions {
    /// Run on this MJCF model instead of the scenario's.
    pub mjcf: Option<PathBuf>,
    /// Ends the run (status `interrupted`) when requested.
    pub stop: StopToken,
}

/// Whether a simulation goes on after a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Progress {
    /// More steps to go.
    Running,
    /// The run has ended (completed, fell, diverged or interrupted); call
    /// [`Simulation::finish`].
    Ended(Status),
}

impl Progress {
    /// Whether the run goes on.
    pub fn running(self) -> bool {
        self == Progress::Running
    }
}

/// The force planner's latest tick, as the telemetry sees it.
#[derive(Clone, Debug, Default)]
pub struct PlannerTick {
    /// Simulation time of the tick (s).
    pub time: f64,
    /// The plan.
    pub plan: MpcOutput,
    /// The desired states over the horizon.
    pub x_des: Vec<State>,
    /// The desired state now.
    pub x_des_now: State,
    /// The tick's running cost.
    pub running_cost: f64,
    /// The legs' plan: what the tick decided for them until the next one, with the
    /// lift-offs the leg command has marked since.
    pub legs: LegPlan,
    /// The sample the planner was shown ([`Sample`]; none at the first tick).
    pub sample: Option<Sample>,
}

/// One scenario running on one plant.
pub struct Simulation<'a> {
    pub(super) scenario: Scenario,
    pub(super) plant: Delayed<Box<dyn Plant>>,
    pub(super) clock: Clock,
    pub(super) control: Control,
    pub(super) drivers: Drivers,
    pub(super) seen: Seen,
    pub(super) report: Reporting<'a>,
    pub(super) fall: FallCheck,
    pub(super) stop: StopToken,
    /// The truth's yaw, unwrapped step to step.
    pub(super) yaw: f64,
    pub(super) ended: Option<(Status, Option<String>)>,
}

impl<'a> Simulation<'a> {
    /// Builds the plant, the planner and the leg stack for `scenario`, reporting to `sink`
    /// (which learns of the start here).
    pub fn new(
        scenario: &Scenario,
        options: &SimOptions,
        sink: &'a mut dyn Sink,
    ) -> Result<Self, RunError> {
        let parts = Parts::build(scenario, options)?;
        Ok(Self::start(parts, options, SinkSlot::Borrowed(sink)))
    }

    /// [`Simulation::new`] writing to a sink it owns (and drops with itself).
    pub fn owning(
        scenario: &Scenario,
        options: &SimOptions,
        sink: Box<dyn Sink>,
    ) -> Result<Simulation<'static>, RunError> {
        let parts = Parts::build(scenario, options)?;
        Ok(Simulation::start(parts, options, SinkSlot::Owned(sink)))
    }

    pub(super) fn start(parts: Parts, options: &SimOptions, mut sink: SinkSlot<'a>) -> Self {
        let Parts {
            scenario,
            draws,
            plant,
            start,
            perception,
            planner,
            delay,
            legs,
            leg_plan,
            reference,
            rest,
            dt,
            every,
        } = parts;
        let (frame_period, ticks_wanted) = announce(&mut sink, &scenario, &plant, &legs, start);
        let mpc = &scenario.controller.mpc;
        Self {
            clock: Clock::new(dt, mpc.delta, mpc.horizon, every, scenario.duration),
            control: Control::new(planner, delay, legs, reference, leg_plan),
            drivers: Drivers::new(&scenario, draws, rest),
            seen: Seen::new(perception, plant.state().clone()),
            report: Reporting::new(sink, frame_period, ticks_wanted, scenario.duration),
            fall: FallCheck::new(&scenario.termination),
            stop: options.stop.clone(),
            yaw: plant.state().euler.z,
            scenario,
            plant,
            ended: None,
        }
    }

    /// Physics steps through the next planner tick: `true` when one ran, `false` once the
    /// run has ended (duration reached, a fall, divergence).
    pub fn tick(&mut self) -> Result<bool, RunError> {
        let last = self.control.has_tick.then_some(self.control.tick.time);
        loop {
            if !self.step()?.running() {
                return Ok(false);
            }
            if self.control.has_tick && Some(self.control.tick.time) != last {
                return Ok(true);
            }
        }
    }

    /// Replaces the planner's terminal cost from the next plan on: `zᵀ M z + gᵀ z` in the
    /// critic's coordinates `z = [x − x_des; Σ f − m g]` (a diagonal `M` with `g = 0` is the
    /// frozen diagonal critic's `Terminal::Q`, so it plans exactly as that critic does).
    /// Plain MPC only; `M` must be symmetric positive semi-definite and everything finite.
    pub fn set_terminal(
        &mut self,
        m: &[[f64; NZ]; NZ],
        g: &[f64; NZ],
    ) -> Result<(), crate::control::mpc::MpcError> {
        let diagonal = (0..NZ).all(|i| (0..NZ).all(|j| i == j || m[i][j] == 0.0));
        let terminal = if diagonal && g.iter().all(|v| *v == 0.0) {
            Terminal::Q(std::array::from_fn(|i| m[i][i]))
        } else {
            Terminal::Quadratic {
                m: SMatrix::from_fn(|i, j| m[i][j]),
                g: SVector::from_fn(|i, _| g[i]),
            }
        };
        self.control.planner.set_terminal(terminal)
    }

    /// One physics step (and, every δ, one planner tick).
    pub fn step(&mut self) -> Result<Progress, RunError> {
        self.advance(None)
    }

    /// One physics step under these joint torques (leg-major, N·m, clamped to the motors'
    /// limits) instead of the controller's: nothing plans, and the estimator trusts every
    /// foot its contact sensor reads in contact (there is no gait schedule to follow). The
    /// fall check, the disturbances, the command timeline and the recording's frames go on
    /// as in [`Simulation::step`]; afterwards [`Simulation::estimate`] is already of the
    /// state these torques led to, to choose the next ones from. [`Simulation::step`] hands
    /// back to the controller at any time. MuJoCo plant only (no joints on the rigid body).
    pub fn step_torques(&mut self, torques: &JointTorques) -> Result<Progress, RunError> {
        if self.scenario.plant.kind != PlantKind::Mujoco {
            return Err(RunError::Mode(
                "step_torques: the rigid-body plant has no joints; joint torques need plant.kind = \"mujoco\"".into(),
            ));
        }
        self.advance(Some(torques))
    }

    fn advance(&mut self, torques: Option<&JointTorques>) -> Result<Progress, RunError> {
        if let Some((status, _)) = &self.ended {
            return Ok(Progress::Ended(*status));
        }
        let t = self.clock.k as f64 * self.clock.dt;
        self.clock.sim_time = t;
        let truth = self.truth();
        if self.clock.k >= self.clock.steps {
            // The last state is drawn and judged like every other.
            self.telemetry_frame(t);
            if let Some(fell) = self.fall.check(t, &truth) {
                return Ok(self.end(Status::Fell, fell));
            }
            self.ended = Some((Status::Completed, None));
            return Ok(Progress::Ended(Status::Completed));
        }
        if torques.is_some() != self.seen.external {
            self.seen.external = torques.is_some();
            let external = self.seen.external;
            self.report.sink.event(t, &Event::Driver { external });
        }
        if self.seen.perceived != Some(self.clock.k) {
            self.perceive(t, &truth, torques.is_some())?;
        }
        let progress = self.act(t, &truth, torques);
        if torques.is_some()
            && matches!(progress, Ok(Progress::Running))
            && self.clock.k < self.clock.steps
        {
            // Whoever sent the torques chooses the next ones from the state they led to.
            let truth = self.truth();
            self.perceive(self.clock.sim_time, &truth, true)?;
        }
        progress
    }

    /// The plant's state with its yaw unwrapped.
    fn truth(&mut self) -> RobotState {
        let mut truth = self.plant.state().clone();
        self.yaw = unwrap_near(truth.euler.z, self.yaw);
        truth.euler.z = self.yaw;
        truth
    }

    /// What the controller sees at step `k`: its estimate completed by its nominal model,
    /// with any observation noise on top. Without a gait (`torque_driven`) the estimator
    /// trusts every foot its sensor reads in contact.
    fn perceive(
        &mut self,
        t: f64,
        truth: &RobotState,
        torque_driven: bool,
    ) -> Result<(), RunError> {
        let noise = &mut self.drivers.sensor_noise;
        let stance = if torque_driven {
            [Some(0.5); 4]
        } else {
            self.control.legs.stance_progress(t)
        };
        let view = self
            .seen
            .perception
            .perceive(&self.plant, truth, &stance, &mut || noise.normal())?;
        match self.drivers.observer.noise() {
            Some(n) => self.seen.estimate = observed(view, &n),
            None => self.seen.estimate.clone_from(view),
        }
        self.seen.perception.score(&self.seen.estimate, truth);
        self.seen.perceived = Some(self.clock.k);
        Ok(())
    }

    /// The rest of a step, from what the controller sees: stop and fall checks,
    /// disturbances, the command (the controller's or `torques`), the plant step.
    fn act(
        &mut self,
        t: f64,
        truth: &RobotState,
        torques: Option<&JointTorques>,
    ) -> Result<Progress, RunError> {
        self.telemetry_frame(t);
        if self.stop.requested() {
            return Ok(self.end(Status::Interrupted, Event::Interrupted { time: t }));
        }
        if let Some(fell) = self.fall.check(t, truth) {
            return Ok(self.end(Status::Fell, fell));
        }
        if let Some(e) = self.drivers.disturbances.apply(t, &mut self.plant) {
            self.report.sink.event(t, &e);
        }
        let planned = self.clock.k.is_multiple_of(self.clock.every);
        let command = match torques {
            Some(torques) => {
                if planned {
                    self.control
                        .follow_commands(&mut self.drivers, &mut self.report, t)?;
                }
                LegCommand {
                    torques: *torques,
                    stance: self.seen.estimate.feet.each_ref().map(|f| f.contact),
                    ..LegCommand::default()
                }
            }
            None => self.controller_command(t, truth, planned)?,
        };
        match self.plant.step(&command) {
            Ok(()) => {
                self.clock.k += 1;
                self.clock.sim_time = t + self.clock.dt;
                Ok(Progress::Running)
            }
            Err(PlantError::Diverged {
                time,
                warning,
                info,
            }) => Ok(self.end(
                Status::Diverged,
                Event::Diverged {
                    time,
                    warning: warning.to_string(),
                    info,
                },
            )),
            Err(e) => Err(e.into()),
        }
    }

    /// The controller's leg command at step `t` (its planner ticking when `planned`), from
    /// what it saw, with its metrics and the tick record.
    fn controller_command(
        &mut self,
        t: f64,
        truth: &RobotState,
        planned: bool,
    ) -> Result<LegCommand, RunError> {
        let state = &self.seen.estimate;
        let sensed = state.feet.each_ref().map(|f| f.contact);
        // Under a known delay the controller acts on the robot its command will meet.
        let lead = self.control.delay.latency();
        let predicted = (lead > 0.0).then(|| self.control.ahead(state, lead));
        let ahead = predicted.as_ref().unwrap_or(state);
        let legs = if planned {
            let robot = Robots {
                seen: state,
                ahead,
                truth,
            };
            self.control
                .planner_tick(&self.clock, &mut self.drivers, &mut self.report, t, robot)?
        } else {
            self.control.legs.sense(ahead, t)
        };
        let command = self.control.legs.command(
            ahead,
            &legs,
            &self.control.forces,
            &mut self.control.tick.legs,
            (t, self.clock.dt),
        );
        self.control.delay.sent(&command.forces);
        self.report.metrics.unsupported_force(
            &command.forces,
            &command.stance,
            &sensed,
            self.clock.dt,
        );
        if planned {
            self.report
                .metrics
                .contacts(&self.control.legs.stance(t), &sensed);
        }
        if planned && self.report.ticks_wanted {
            self.report.telemetry_tick(
                &self.control,
                t,
                truth,
                state,
                &command.stance,
                &command.torques,
            );
        }
        Ok(command)
    }

    /// Steps until the run ends, calling `progress` with the simulation time after every
    /// planner tick.
    pub fn run_to_end(&mut self, progress: &mut dyn FnMut(f64)) -> Result<Status, RunError> {
        loop {
            if let Progress::Ended(status) = self.step()? {
                return Ok(status);
            }
            if self.clock.k.is_multiple_of(self.clock.every) {
                progress(self.clock.sim_time);
            }
        }
    }
}

/// Tells `sink` what runs (the scenario, the controller, the robot's visual) and reports
/// the start event; returns the sink's frame period and whether it wants every tick.
fn announce(
    sink: &mut SinkSlot<'_>,
    scenario: &Scenario,
    plant: &Delayed<Box<dyn Plant>>,
    legs: &LegPlanner,
    start: StartPose,
) -> (Option<f64>, bool) {
    let (delta, horizon) = (
        scenario.controller.mpc.delta,
        scenario.controller.mpc.horizon,
    );
    let visual = plant.visual();
    sink.start(&RunInfo {
        scenario: &scenario.name,
        controller: scenario.controller.kind,
        horizon,
        delta,
        estimator: scenario.estimator.kind,
        visual: &visual,
    });
    let frame_period = sink.frame_period();
    let ticks_wanted = sink.wants_ticks();
    sink.event(
        0.0,
        &Event::Start {
            scenario: scenario.name.clone(),
            controller: scenario.controller.kind,
            plant: scenario.plant.kind,
            horizon,
            delta,
            gait: legs.gait().name.clone(),
            start,
        },
    );
    (frame_period, ticks_wanted)
}

impl Control {
    /// The robot `lead` s ahead of `state` ([`lookahead::ahead`]), for when the command sent
    /// now acts.
    fn ahead(&self, state: &RobotState, lead: f64) -> RobotState {
        let com = state.com_position;
        let levers = state.feet.each_ref().map(|f| f.position - com);
        let x = self.delay.predict(&state.srb_state(), &levers);
        lookahead::ahead(state, &x, lead, |x, y| self.legs.rest_height(x, y))
    }
}
