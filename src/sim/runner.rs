//! The lockstep runner: physics at the plant's timestep, leg control every physics step,
//! the force planner every δ — no wall clock anywhere in the loop, so a run is
//! deterministic for a given scenario.

use std::path::Path;
use std::time::Instant;

use thiserror::Error;

use super::metrics::{Metrics, Status, Summary};
use crate::control::mpc::{Mpc, MpcError, MpcInput, MpcOutput, Outcome};
use crate::control::rql::Rql;
use crate::control::ForcePlanner;
use crate::locomotion::gait::GaitError;
use crate::locomotion::planner::LegPlanner;
use crate::locomotion::reference::{Command, Reference};
use crate::model::rotation::unwrap_near;
use crate::model::srb::Forces;
use crate::plant::mujoco::MujocoPlant;
use crate::plant::rigid_body::RigidBodyPlant;
use crate::plant::{Plant, PlantError};
use crate::scenario::{ControllerKind, PlantKind, Scenario};
use crate::telemetry::{FrameRecord, RunInfo, Sink, SwingInfo, TickRecord};

static STOP: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Asks running loops to stop at their next physics step (e.g. from a Ctrl-C handler); the
/// run ends with status `interrupted` and its sink is finished normally.
pub fn request_stop() {
    STOP.store(true, std::sync::atomic::Ordering::SeqCst);
}

fn stop_requested() -> bool {
    STOP.load(std::sync::atomic::Ordering::SeqCst)
}

/// The A1's motor torque limit used by the leg stack (N·m); the plant clamps to its own.
pub const TORQUE_LIMIT: f64 = 33.5;

/// Errors that stop a run (a fall or a divergence is a result, not an error).
#[derive(Debug, Error)]
pub enum RunError {
    /// The plant could not be built or stepped.
    #[error(transparent)]
    Plant(#[from] PlantError),
    /// The planner rejected its settings or inputs.
    #[error(transparent)]
    Controller(#[from] MpcError),
    /// The gait is invalid.
    #[error(transparent)]
    Gait(#[from] GaitError),
    /// The timing does not fit together.
    #[error("{0}")]
    Timing(String),
    /// The recording could not be written.
    #[error(transparent)]
    Telemetry(#[from] crate::telemetry::rerun::TelemetryError),
}

/// Runs `scenario` on the plant it names (`mjcf` overrides its model file), reporting to
/// `sink`. The sink is finished whatever happens.
pub fn run(
    scenario: &Scenario,
    mjcf: Option<&Path>,
    sink: &mut dyn Sink,
) -> Result<Summary, RunError> {
    let result = build_and_run(scenario, mjcf, sink);
    if let Err(e) = &result {
        sink.event(0.0, &format!("error: {e}"));
    }
    let finished = sink.finish();
    let summary = result?;
    finished?;
    Ok(summary)
}

fn build_and_run(
    scenario: &Scenario,
    mjcf: Option<&Path>,
    sink: &mut dyn Sink,
) -> Result<Summary, RunError> {
    let path = mjcf.unwrap_or(&scenario.plant.mjcf);
    let mut mujoco = MujocoPlant::load_with(path, &scenario.mismatch)?;
    match scenario.plant.kind {
        PlantKind::Mujoco => run_loop(&mut mujoco, scenario, sink),
        PlantKind::RigidBody => {
            let state = mujoco.state();
            let feet = std::array::from_fn(|i| state.feet[i].position);
            // The rigid body is the changed robot (payload, link masses); the controller
            // still plans with the nominal parameters.
            let mut plant = RigidBodyPlant::new(
                mujoco.actual_srb_params(),
                state.srb_state(),
                feet,
                mujoco.timestep(),
                scenario.plant.rigid_body_friction,
            )?;
            run_loop(&mut plant, scenario, sink)
        }
    }
}

/// The loop itself, for any plant.
pub fn run_loop<P: Plant>(
    plant: &mut P,
    scenario: &Scenario,
    sink: &mut dyn Sink,
) -> Result<Summary, RunError> {
    let wall = Instant::now();
    let dt = plant.timestep();
    let settings = scenario.controller.mpc.clone();
    let delta = settings.delta;
    let horizon = settings.horizon;
    let ratio = delta / dt;
    let every = ratio.round() as usize;
    if every == 0 || (ratio - every as f64).abs() > 1e-6 {
        return Err(RunError::Timing(format!(
            "controller.delta = {delta} s must be a whole multiple of the plant timestep {dt} s"
        )));
    }
    let mut params = plant.srb_params().clone();
    if let Some(m) = scenario.mismatch.srb_mass {
        params.mass = m;
    }
    params.inertia *= scenario.mismatch.srb_inertia_scale;
    let mut pending: std::collections::VecDeque<crate::plant::LegCommand> =
        std::collections::VecDeque::new();
    let mut planner_box: Box<dyn ForcePlanner> = match scenario.controller.kind {
        ControllerKind::Mpc => Box::new(Mpc::new(params, settings)?),
        ControllerKind::Rql => Box::new(Rql::new(
            params,
            settings,
            scenario.controller.critic.clone(),
        )?),
    };
    let mpc = planner_box.as_mut();
    let gait = scenario.gait.resolve()?;
    let state0 = plant.state().clone();
    let start_height = state0.com_position.z;
    let mut planner = LegPlanner::new(
        gait,
        scenario.gait.start,
        scenario.footholds.clone(),
        scenario.swing.clone(),
        TORQUE_LIMIT,
        &state0,
    );
    let rest = Command {
        vx: 0.0,
        vy: 0.0,
        yaw_rate: 0.0,
        height: start_height,
    };
    let mut reference = Reference::new(scenario.reference.clone(), &state0.srb_state(), rest);
    let mut metrics = Metrics::default();
    let mut yaw = state0.euler.z;
    let steps = (scenario.duration / dt).round() as usize;
    let mut forces = Forces::zeros();
    let mut status = Status::Completed;
    let mut reason = None;
    let mut command_index: Option<usize> = None;
    let mut push_active: Option<usize> = None;
    let max_tilt = scenario.termination.max_tilt_deg.to_radians();
    let visual = plant.visual();
    sink.start(&RunInfo {
        scenario: &scenario.name,
        controller: match scenario.controller.kind {
            ControllerKind::Mpc => "mpc",
            ControllerKind::Rql => "rql",
        },
        horizon,
        delta,
        visual: &visual,
    });
    let frame_period = sink.frame_period();
    let mut next_frame = 0.0;
    sink.event(
        0.0,
        &format!(
            "start: scenario `{}`, {:?} on {:?}, N = {}, δ = {} s, gait {}",
            scenario.name,
            scenario.controller.kind,
            scenario.plant.kind,
            horizon,
            delta,
            planner.gait().name
        ),
    );
    let mut sim_time = 0.0;
    for k in 0..steps {
        let t = k as f64 * dt;
        sim_time = t;
        let mut state = plant.state().clone();
        yaw = unwrap_near(state.euler.z, yaw);
        state.euler.z = yaw;

        if let Some(period) = frame_period {
            if t >= next_frame - 1e-9 {
                let bodies = plant.body_poses();
                sink.frame(&FrameRecord {
                    time: t,
                    bodies: &bodies,
                });
                next_frame += period;
            }
        }
        if stop_requested() {
            status = Status::Interrupted;
            let why = format!("interrupted at t = {t:.3} s");
            sink.event(t, &why);
            reason = Some(why);
            break;
        }

        let (roll, pitch) = (state.euler.x, state.euler.y);
        if state.com_position.z < scenario.termination.min_height
            || roll.abs() > max_tilt
            || pitch.abs() > max_tilt
        {
            status = Status::Fell;
            let why = format!(
                "fell at t = {t:.3} s: CoM height {:.3} m, roll {:.1}°, pitch {:.1}°",
                state.com_position.z,
                roll.to_degrees(),
                pitch.to_degrees()
            );
            sink.event(t, &why);
            reason = Some(why);
            break;
        }

        let push = scenario
            .pushes
            .iter()
            .position(|p| t >= p.t - 1e-12 && t < p.t + p.duration - 1e-12);
        if push != push_active {
            match push {
                Some(i) => {
                    let p = &scenario.pushes[i];
                    plant.set_external_force(p.force.into(), p.point.into());
                    sink.event(
                        t,
                        &format!(
                            "push: {:?} N at {:?} m for {} s",
                            p.force, p.point, p.duration
                        ),
                    );
                }
                None => {
                    plant
                        .set_external_force(nalgebra::Vector3::zeros(), nalgebra::Vector3::zeros());
                    sink.event(t, "push ends");
                }
            }
            push_active = push;
        }

        let mut tick: Option<(
            MpcOutput,
            Vec<crate::model::srb::State>,
            crate::model::srb::State,
            f64,
        )> = None;
        if k % every == 0 {
            let index = scenario.commands.iter().rposition(|c| c.t <= t + 1e-12);
            let target = match index.map(|i| &scenario.commands[i]) {
                Some(c) => Command {
                    vx: c.vx,
                    vy: c.vy,
                    yaw_rate: c.yaw_rate,
                    height: c.height.unwrap_or(start_height),
                },
                None => rest,
            };
            if index != command_index {
                sink.event(
                    t,
                    &format!(
                        "command: vx {} m/s, vy {} m/s, yaw rate {} rad/s, height {:.3} m",
                        target.vx, target.vy, target.yaw_rate, target.height
                    ),
                );
                command_index = index;
            }
            let x = state.srb_state();
            let x_des_now = reference.current();
            let x_des = reference.horizon(delta, horizon);
            let (contacts, levers) = planner.horizon(&state, &x_des_now, &x_des, t, delta);
            let plan = mpc.plan(&MpcInput {
                x0: &x,
                x_des: &x_des,
                levers: &levers,
                contacts: &contacts,
            })?;
            forces = plan.forces[0];
            let cost = mpc.cost().eval(&x, &x_des_now, &forces);
            mpc.learn(&x, &x_des_now, &forces, cost);
            let fallback = matches!(
                plan.outcome,
                Outcome::FallbackShifted | Outcome::FallbackStatic
            );
            metrics.tick(
                &x,
                &x_des_now,
                cost,
                plan.solve_time,
                plan.qp_iterations,
                fallback,
            );
            if fallback {
                sink.event(
                    t,
                    &format!(
                        "solver fallback ({:?}): QP status {:?}",
                        plan.outcome, plan.status
                    ),
                );
            }
            reference.advance(&target, &x, delta);
            tick = Some((plan, x_des, x_des_now, cost));
        }

        let command = planner.command(&state, &forces, t, dt);
        if let Some((plan, x_des, x_des_now, cost)) = &tick {
            let progress = planner.swing_progress(t);
            let swing = std::array::from_fn(|leg| SwingInfo {
                liftoff: planner.liftoff_positions()[leg],
                touchdown: planner.touchdown_targets()[leg],
                progress: progress[leg],
            });
            sink.tick(&TickRecord {
                time: t,
                state: &state,
                x_des: x_des_now,
                x_des_horizon: x_des,
                plan,
                stance: command.stance,
                footholds: planner.touchdown_targets(),
                running_cost: *cost,
                accumulated_cost: metrics.accumulated_cost(),
                torques: &command.torques,
                swing,
                swing_height: planner.swing_settings().height,
                critic: mpc.critic(),
            });
        }
        // Actuation latency: the command computed now is applied `latency_ticks` steps later
        // (until then the last applied one, or nothing at the start).
        let applied = if scenario.mismatch.latency_ticks == 0 {
            command
        } else {
            pending.push_back(command);
            if pending.len() > scenario.mismatch.latency_ticks {
                pending.pop_front().expect("queue is not empty")
            } else {
                crate::plant::LegCommand {
                    stance: [true; 4],
                    ..Default::default()
                }
            }
        };
        match plant.step(&applied) {
            Ok(()) => sim_time = t + dt,
            Err(PlantError::Diverged {
                time,
                warning,
                info,
            }) => {
                status = Status::Diverged;
                let why = format!("diverged at t = {time:.4} s: {warning} (info {info})");
                sink.event(t, &why);
                reason = Some(why);
                break;
            }
            Err(e) => return Err(e.into()),
        }
    }
    let mut summary = metrics.summary(status, reason, sim_time, wall.elapsed().as_secs_f64());
    summary.critic = mpc.critic().map(|c| c.into());
    summary.mismatch = scenario.mismatch.clone();
    mpc.finish()?;
    sink.event(
        sim_time,
        &format!(
            "end: {:?} after {:.3} s, accumulated running cost {:.4}",
            summary.status, summary.sim_time_s, summary.accumulated_running_cost
        ),
    );
    Ok(summary)
}
