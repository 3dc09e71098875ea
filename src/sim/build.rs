//! Building a simulation's parts from a scenario — the plant (with seeded start offsets and
//! the latency wrapper), the force planner, the leg stack, the body reference — before
//! anything reports to a sink: building can fail (a bad model, bad settings), starting cannot.

use super::random::Draws;
use super::simulation::{RunError, SimOptions};
use crate::control::delay::DelayCompensator;
use crate::control::mpc::{Mpc, MpcError};
use crate::control::rql::Rql;
use crate::control::ForcePlanner;
use crate::estimator::Perception;
use crate::locomotion::planner::{LegPlan, LegPlanner};
use crate::locomotion::reference::{Command, Reference};
use crate::model::params::SrbParams;
use crate::model::srb::SrbModel;
use crate::plant::latency::Delayed;
use crate::plant::mujoco::{a1_scale, MujocoPlant};
use crate::plant::rigid_body::RigidBodyPlant;
use crate::plant::terrain::Terrain;
use crate::plant::{Plant, RobotState, StartPose};
use crate::scenario::{ControllerKind, PlantKind, Scenario};

/// The scenario's terrain with its rough field sampled (seed: its own, else the scenario's).
pub fn terrain_of(scenario: &Scenario) -> Terrain {
    let mut terrain = scenario.terrain.clone();
    terrain.resolve(scenario.seed);
    terrain
}

/// Motor ranges `[min, max]` per joint, leg-major (N·m).
type TorqueLimits = [[f64; 2]; crate::plant::NJOINTS];

/// What [`build_plant`] gives: the plant, the motor ranges of its model (what the leg stack
/// clamps to), the start pose, the scenario scaled to the robot ([`Scenario::scaled_to`])
/// and the seeded draws of that scaled scenario.
type BuiltPlant = (Box<dyn Plant>, TorqueLimits, StartPose, Scenario, Draws);

/// The plant a scenario names, with `options.mjcf` as its model if given, started from the
/// seeded start offsets.
fn build_plant(
    scenario: &Scenario,
    options: &SimOptions,
    terrain: &Terrain,
) -> Result<BuiltPlant, RunError> {
    let path = options.mjcf.as_ref().unwrap_or(&scenario.plant.mjcf);
    let mut mujoco = MujocoPlant::load_with(
        path,
        &scenario.mismatch,
        terrain,
        scenario.plant.keyframe.as_deref(),
    )?;
    let mut scenario = scenario.scaled_to(&mujoco.robot_scale(), &a1_scale());
    if scenario.plant.kind == PlantKind::RigidBody {
        // No joints to damp: the rigid body reports none.
        scenario.leg_dynamics.joint_damping = 0.0;
    }
    let draws = Draws::new(scenario.seed, &scenario.randomize, &scenario.commands);
    let keyframe = mujoco.start_pose();
    mujoco.set_contact_threshold(scenario.plant.contact_threshold);
    if draws.initial != Default::default() {
        let (p, yaw, v, w) = draws.initial_vectors();
        mujoco.perturb_base(p, yaw, v, w);
    }
    let limits = *mujoco.model_torque_limits();
    let plant: Box<dyn Plant> = match scenario.plant.kind {
        PlantKind::Mujoco => Box::new(mujoco),
        PlantKind::RigidBody => {
            let state = mujoco.state();
            let feet = std::array::from_fn(|i| state.feet[i].position);
            // The rigid body is the changed robot (payload, link masses); the controller
            // still plans with the nominal parameters.
            Box::new(RigidBodyPlant::new(
                mujoco.actual_srb_params(),
                state.srb_state(),
                feet,
                mujoco.timestep(),
                scenario.plant.rigid_body_friction,
            )?)
        }
    };
    Ok((plant, limits, keyframe, scenario, draws))
}

/// Physics steps per planner tick: δ must be a whole multiple of the timestep.
fn steps_per_tick(delta: f64, dt: f64) -> Result<usize, RunError> {
    let ratio = delta / dt;
    let every = ratio.round() as usize;
    if every == 0 || (ratio - every as f64).abs() > 1e-6 {
        return Err(RunError::Timing(format!(
            "controller.delta = {delta} s must be a whole multiple of the plant timestep {dt} s"
        )));
    }
    Ok(every)
}

/// Everything a simulation is built from before it reports to a sink: building can fail
/// (a bad model, bad settings), starting cannot.
pub(super) struct Parts {
    pub(super) scenario: Scenario,
    pub(super) draws: Draws,
    pub(super) plant: Delayed<Box<dyn Plant>>,
    /// The start pose: the keyframe, raised or replaced.
    pub(super) start: StartPose,
    pub(super) perception: Perception,
    pub(super) planner: Box<dyn ForcePlanner>,
    pub(super) delay: DelayCompensator,
    pub(super) legs: LegPlanner,
    /// The legs' plan before the first tick.
    pub(super) leg_plan: LegPlan,
    pub(super) reference: Reference,
    pub(super) rest: Command,
    pub(super) dt: f64,
    pub(super) every: usize,
}

impl Parts {
    pub(super) fn build(scenario: &Scenario, options: &SimOptions) -> Result<Self, RunError> {
        // Sampled once: the scene, the leg stack and the reference share one ground.
        let terrain = terrain_of(scenario);
        let (plant, torque_limits, start, scenario, draws) =
            build_plant(scenario, options, &terrain)?;
        let scenario = &scenario;
        let plant = Delayed::new(plant, scenario.mismatch.latency_ticks);
        let dt = plant.timestep();
        let every = steps_per_tick(scenario.controller.mpc.delta, dt)?;
        if scenario.duration < dt {
            return Err(RunError::Timing(format!(
                "duration = {} s is shorter than one plant timestep ({dt} s)",
                scenario.duration
            )));
        }
        let (planner, delay) = force_planner(scenario, plant.srb_params(), dt)?;
        let mut perception = Perception::new(
            &scenario.estimator,
            &plant,
            terrain.clone(),
            scenario.plant.contact_threshold,
        )?;
        // The leg stack and the reference start from the nominal model at the start pose.
        let state0 = perception.start(plant.state());
        let legs = LegPlanner::new(
            scenario.gait.resolve()?,
            scenario.gait.start,
            scenario.footholds.clone(),
            scenario
                .swing
                .under_delay(scenario.controller.mpc.latency_s),
            scenario.leg_dynamics.clone(),
            torque_limits,
            &state0,
        )
        .on_terrain(terrain.clone())
        .with_contacts(scenario.gait.contact);
        let rest = Command {
            vx: 0.0,
            vy: 0.0,
            yaw_rate: 0.0,
            height: state0.com_position.z,
        };
        let reference = reference_at_start(scenario, &state0, rest, terrain);
        Ok(Self {
            scenario: scenario.clone(),
            draws,
            plant,
            start,
            perception,
            planner,
            delay,
            legs,
            leg_plan: LegPlan::at_rest(&state0),
            reference,
            rest,
            dt,
            every,
        })
    }
}

/// The force planner the scenario asks for on the controller's SRB parameters (the
/// nominal model's, with any `srb_mass` / `srb_inertia_scale` mismatch), and the delay
/// compensator on the same model.
fn force_planner(
    scenario: &Scenario,
    nominal: &SrbParams,
    dt: f64,
) -> Result<(Box<dyn ForcePlanner>, DelayCompensator), RunError> {
    let settings = scenario.controller.mpc.clone();
    let mut params = nominal.clone();
    if let Some(m) = scenario.mismatch.srb_mass {
        params.mass = m;
    }
    params.inertia *= scenario.mismatch.srb_inertia_scale;
    let delay = DelayCompensator::new(
        SrbModel::new(params.clone()).ok_or(MpcError::SingularInertia)?,
        settings.latency_s,
        dt,
    );
    let planner: Box<dyn ForcePlanner> = match scenario.controller.kind {
        ControllerKind::Mpc => Box::new(Mpc::new(params, settings)?),
        ControllerKind::Rql => {
            // The critic's draws follow the scenario's seed unless it has its own.
            let mut critic = scenario.controller.critic.clone();
            critic.seed = critic.seed.or(Some(scenario.seed));
            Box::new(Rql::new(params, settings, critic)?)
        }
    };
    Ok((planner, delay))
}

/// The reference trajectory from the start state `state0`, resting at `rest`, on
/// `terrain` with the feet's footprint at the start pose (relative to the CoM, heading
/// frame).
fn reference_at_start(
    scenario: &Scenario,
    state0: &RobotState,
    rest: Command,
    terrain: Terrain,
) -> Reference {
    let heading = crate::model::rotation::rot_z(state0.euler.z).transpose();
    let footprint = state0.feet.each_ref().map(|f| {
        let r = heading * (f.position - state0.com_position);
        [r.x, r.y]
    });
    Reference::new(scenario.reference.clone(), &state0.srb_state(), rest)
        .on_terrain(terrain, footprint)
}
