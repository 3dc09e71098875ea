//! A [`Simulation`](super::Simulation)'s members by role: the clock that counts its steps,
//! the controller that plans and commands, the drivers that script and perturb the run,
//! what the controller saw, and what reports on it.

use std::time::Instant;

use super::disturbance::Disturbances;
use super::metrics::Metrics;
use super::random::{Draw, Draws, Observer};
use super::simulation::PlannerTick;
use super::sink_slot::SinkSlot;
use super::timeline::CommandTimeline;
use crate::control::delay::DelayCompensator;
use crate::control::ForcePlanner;
use crate::estimator::Perception;
use crate::locomotion::planner::LegPlanner;
use crate::locomotion::planner::{LegPlan, Schedule};
use crate::locomotion::reference::{Command, Reference};
use crate::model::srb::Forces;
use crate::plant::RobotState;
use crate::scenario::Scenario;

/// The steps: physics at `dt`, the planner every `every` of them (δ).
pub(super) struct Clock {
    /// Physics timestep (s).
    pub(super) dt: f64,
    /// Planner period δ (s).
    pub(super) delta: f64,
    /// Planner horizon N (steps of δ).
    pub(super) horizon: usize,
    /// Physics steps per planner tick.
    pub(super) every: usize,
    /// Physics steps of the whole run.
    pub(super) steps: usize,
    /// Physics steps taken.
    pub(super) k: usize,
    /// Simulation time after the last step (s).
    pub(super) sim_time: f64,
}

/// The controller: force planner, delay compensation, leg stack and body reference, and
/// what its latest tick decided.
pub(super) struct Control {
    pub(super) planner: Box<dyn ForcePlanner>,
    pub(super) delay: DelayCompensator,
    pub(super) legs: LegPlanner,
    pub(super) reference: Reference,
    /// The force command in effect.
    pub(super) forces: Forces,
    /// The latest tick (valid once `has_tick`); its vectors are reused tick after tick.
    pub(super) tick: PlannerTick,
    pub(super) has_tick: bool,
    /// The contact schedule and levers of the tick (reused).
    pub(super) schedule: Schedule,
}

/// What drives the run besides the controller: the command timeline, the pushes, the
/// seeded draws and noise.
pub(super) struct Drivers {
    pub(super) commands: CommandTimeline,
    pub(super) disturbances: Disturbances,
    /// The observation noise on what the controller sees.
    pub(super) observer: Observer,
    pub(super) draws: Draws,
    /// The sensors' noise.
    pub(super) sensor_noise: Draw,
    /// The command timeline's command at the latest tick.
    pub(super) target: Command,
}

/// What the controller saw.
pub(super) struct Seen {
    /// The controller's view of the robot: estimator and nominal model.
    pub(super) perception: Perception,
    /// What the controller saw at the latest step (estimate, nominal model, noise).
    pub(super) estimate: RobotState,
    /// The step `estimate` was made at.
    pub(super) perceived: Option<usize>,
    /// Whether the latest step's torques came from outside
    /// ([`Simulation::step_torques`](super::Simulation::step_torques)).
    pub(super) external: bool,
}

/// What reports on the run: the metrics and the sink.
pub(super) struct Reporting<'a> {
    pub(super) metrics: Metrics,
    pub(super) sink: SinkSlot<'a>,
    pub(super) frame_period: Option<f64>,
    /// Whether the sink wants tick records.
    pub(super) ticks_wanted: bool,
    pub(super) next_frame: f64,
    pub(super) wall: Instant,
}

impl Clock {
    /// At step 0 of a run of `duration` s.
    pub(super) fn new(dt: f64, delta: f64, horizon: usize, every: usize, duration: f64) -> Self {
        Self {
            dt,
            delta,
            horizon,
            every,
            steps: (duration / dt).round() as usize,
            k: 0,
            sim_time: 0.0,
        }
    }
}

impl Control {
    /// Before its first tick: no force command, the legs at `leg_plan`.
    pub(super) fn new(
        planner: Box<dyn ForcePlanner>,
        delay: DelayCompensator,
        legs: LegPlanner,
        reference: Reference,
        leg_plan: LegPlan,
    ) -> Self {
        Self {
            planner,
            delay,
            legs,
            reference,
            forces: Forces::zeros(),
            tick: PlannerTick {
                legs: leg_plan,
                ..PlannerTick::default()
            },
            has_tick: false,
            schedule: Schedule::default(),
        }
    }
}

impl Drivers {
    /// `scenario`'s commands (jittered by `draws`) and pushes (its own and the drawn ones),
    /// its observation and sensor noise; `rest` the command before the first.
    pub(super) fn new(scenario: &Scenario, draws: Draws, rest: Command) -> Self {
        let pushes = scenario
            .pushes
            .iter()
            .chain(&draws.pushes)
            .cloned()
            .collect();
        Self {
            commands: CommandTimeline::new(draws.jittered(&scenario.commands), rest),
            disturbances: Disturbances::new(pushes),
            observer: Observer::new(scenario.seed, &scenario.randomize.observation),
            sensor_noise: Draw::sensors(scenario.seed),
            draws,
            target: rest,
        }
    }
}

impl Seen {
    /// Nothing perceived yet; `start` (the plant's start state) until the first step.
    pub(super) fn new(perception: Perception, start: RobotState) -> Self {
        Self {
            perception,
            estimate: start,
            perceived: None,
            external: false,
        }
    }
}

impl<'a> Reporting<'a> {
    /// Metrics for a run of `duration` s; frames at `frame_period` from t = 0.
    pub(super) fn new(
        sink: SinkSlot<'a>,
        frame_period: Option<f64>,
        ticks_wanted: bool,
        duration: f64,
    ) -> Self {
        Self {
            metrics: Metrics::new(duration),
            sink,
            frame_period,
            ticks_wanted,
            next_frame: 0.0,
            wall: Instant::now(),
        }
    }
}
