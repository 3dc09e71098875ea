//! Every scenario key of the sections below, declared once: its unit, its doc, and either
//! its range and the value it is read from (a real number; the default is the default
//! scenario's, scaled where `scaled.rs` has a rule for it) or its default as written (a
//! value its type checks: a name, a flag, a path; its default is written here by hand). [`check`]
//! checks the ranges;
//! [`tables`] writes the key tables of `scenarios/README.md` (a test fails when that file
//! is stale; `QUADLAB_BLESS=1` rewrites it). The other sections (the critic, estimator,
//! commands, pushes, mismatch) keep their tables and checks by their types. The
//! controller's ranges are the MPC's own ([`crate::control::mpc::ranges`]), which its
//! settings check for callers outside a scenario too.

use super::scaled::rule_of;
use super::Scenario;
use crate::control::mpc::ranges as mpc;
use crate::range::{Bounds, End, RangeError};

/// One scenario key.
pub struct Key {
    /// Its dotted path (`swing.kp`).
    pub path: &'static str,
    /// Its unit (`—`: none).
    pub unit: &'static str,
    /// What it does.
    pub doc: &'static str,
    /// Its value.
    pub value: Value,
}

/// What kind of value a key holds.
pub enum Value {
    /// A real number inside `bounds`, read by `get`; `required` keys have no default.
    Real {
        /// The key's value in a scenario.
        get: fn(&Scenario) -> f64,
        /// Its allowed values.
        bounds: Bounds,
        /// Whether a scenario must set it.
        required: bool,
    },
    /// Three real numbers, each inside `bounds`, read by `get`.
    Real3 {
        /// The key's value in a scenario.
        get: fn(&Scenario) -> [f64; 3],
        /// Each entry's allowed values.
        bounds: Bounds,
    },
    /// A whole number in `min..=max`, read by `get` (its type rejects fractions and NaN).
    Integer {
        /// The key's value in a scenario.
        get: fn(&Scenario) -> u64,
        /// Its smallest allowed value.
        min: u64,
        /// Its largest allowed value.
        max: u64,
    },
    /// A value its type checks; the default as the docs give it.
    Typed {
        /// The default, as written.
        default: &'static str,
    },
}

/// The sections whose keys are declared here, by path prefix (`""`: the top level; its
/// marker in `scenarios/README.md` says `top level`).
pub const SECTIONS: [&str; 12] = [
    "",
    "controller",
    "plant",
    "gait",
    "termination",
    "reference",
    "footholds",
    "swing",
    "leg_dynamics",
    "randomize",
    "terrain",
    "output",
];

/// Every key of [`SECTIONS`], in the order of the docs.
pub const KEYS: &[Key] = &[
    Key {
        path: "duration",
        unit: "s",
        doc: "simulated time",
        value: Value::Real {
            get: |s| s.duration,
            bounds: Bounds::new(0.0, 3600.0, End::Open, End::Closed),
            required: true,
        },
    },
    Key {
        path: "name",
        unit: "—",
        doc: "name in summaries and recordings",
        value: Value::Typed { default: "file stem" },
    },
    Key {
        path: "seed",
        unit: "—",
        doc: "drives everything `[randomize]` turns on (same seed → byte-identical outputs); also in the recording id",
        value: Value::Typed { default: "0" },
    },
    Key {
        path: "plant.kind",
        unit: "—",
        doc: "`\"mujoco\"` (full legs) or `\"rigid_body\"` (the SRB model itself, RK4)",
        value: Value::Typed { default: "`\"mujoco\"`" },
    },
    Key {
        path: "plant.mjcf",
        unit: "path",
        doc: "the MuJoCo scene; also the source of the SRB mass/inertia and start pose for `rigid_body`",
        value: Value::Typed { default: "`\"<shipped>/scene_flat.xml\"`" },
    },
    Key {
        path: "plant.rigid_body_friction",
        unit: "—",
        doc: "ground friction of the rigid-body plant",
        value: Value::Real {
            get: |s| s.plant.rigid_body_friction,
            bounds: Bounds::new(0.0, 10.0, End::Open, End::Closed),
            required: false,
        },
    },
    Key {
        path: "plant.contact_threshold",
        unit: "N",
        doc: "the feet's contact sensor: a MuJoCo foot is in contact while the vertical ground force on it exceeds this",
        value: Value::Real {
            get: |s| s.plant.contact_threshold,
            bounds: Bounds::new(0.0, 1000.0, End::Open, End::Closed),
            required: false,
        },
    },
    Key {
        path: "plant.keyframe",
        unit: "—",
        doc: "the MJCF keyframe the robot starts from; unset: `stand`, else the model's only or first keyframe (the start event names it)",
        value: Value::Typed { default: "unset" },
    },
    Key {
        path: "controller.kind",
        unit: "—",
        doc: "`\"mpc\"` (Algorithm 1) or `\"rql\"` (Algorithm 2)",
        value: Value::Typed { default: "`\"mpc\"`" },
    },
    Key {
        path: "controller.horizon",
        unit: "steps",
        doc: "N (for RQL: N − 1 running steps + the Q step)",
        value: Value::Integer {
            get: |s| s.controller.mpc.horizon as u64,
            min: mpc::HORIZON.0,
            max: mpc::HORIZON.1,
        },
    },
    Key {
        path: "controller.delta",
        unit: "s",
        doc: "prediction step δ = planner period; a whole multiple of the MJCF timestep",
        value: Value::Real {
            get: |s| s.controller.mpc.delta,
            bounds: mpc::DELTA,
            required: false,
        },
    },
    Key {
        path: "controller.mu",
        unit: "—",
        doc: "friction coefficient of the planner's pyramid/cone",
        value: Value::Real {
            get: |s| s.controller.mpc.mu,
            bounds: mpc::MU,
            required: false,
        },
    },
    Key {
        path: "controller.f_max",
        unit: "N",
        doc: "normal force bound per foot (the paper's code used 150)",
        value: Value::Real {
            get: |s| s.controller.mpc.f_max,
            bounds: mpc::F_MAX,
            required: false,
        },
    },
    Key {
        path: "controller.gamma",
        unit: "—",
        doc: "discount of the running costs",
        value: Value::Real {
            get: |s| s.controller.mpc.gamma,
            bounds: mpc::GAMMA,
            required: false,
        },
    },
    Key {
        path: "controller.friction",
        unit: "—",
        doc: "`\"pyramid\"` or `\"cone\"` (second-order cone)",
        value: Value::Typed { default: "`\"pyramid\"`" },
    },
    Key {
        path: "controller.state_weights",
        unit: "—",
        doc: "diag(P_x) in state order x, y, z, roll, pitch, yaw, vx, vy, vz, ωx, ωy, ωz (≥ 0)",
        value: Value::Typed { default: "`[100, 100, 500, 25, 25, 50, 1, 1, 2, 0.5, 0.5, 1]`" },
    },
    Key {
        path: "controller.force_weights",
        unit: "—",
        doc: "diag(P_u) per foot (f_x, f_y, f_z), against u_des = (0, 0, m g / 4) (≥ 0)",
        value: Value::Typed { default: "`[1e-6, 1e-6, 1e-6]`" },
    },
    Key {
        path: "controller.sqp_iterations",
        unit: "—",
        doc: "SQP iterations per tick (1 = real-time iteration)",
        value: Value::Integer {
            get: |s| s.controller.mpc.sqp_iterations as u64,
            min: mpc::SQP_ITERATIONS.0,
            max: mpc::SQP_ITERATIONS.1,
        },
    },
    Key {
        path: "controller.sqp_tolerance",
        unit: "—",
        doc: "stop SQP when the largest step entry is below this",
        value: Value::Real {
            get: |s| s.controller.mpc.sqp_tolerance,
            bounds: mpc::SQP_TOLERANCE,
            required: false,
        },
    },
    Key {
        path: "controller.qp_max_iterations",
        unit: "—",
        doc: "interior-point iteration limit per QP (both solvers)",
        value: Value::Integer {
            get: |s| s.controller.mpc.qp_max_iterations as u64,
            min: mpc::QP_MAX_ITERATIONS.0,
            max: mpc::QP_MAX_ITERATIONS.1,
        },
    },
    Key {
        path: "controller.qp_tolerance",
        unit: "—",
        doc: "QP gap/feasibility tolerance (both solvers)",
        value: Value::Real {
            get: |s| s.controller.mpc.qp_tolerance,
            bounds: mpc::QP_TOLERANCE,
            required: false,
        },
    },
    Key {
        path: "controller.qp_barrier",
        unit: "—",
        doc: "log-barrier weight τ on the force constraints, [0, 1]: the Riccati solver ends on its central path at τ (the minimiser of the cost − τ Σ log slack); `0` = the exact QP; unset = `qp_barrier_per_step × horizon` where the Riccati solver plans, 0 where Clarabel does; τ > 0 needs the Riccati solver (`friction = \"pyramid\"`)",
        value: Value::Typed { default: "unset" },
    },
    Key {
        path: "controller.qp_barrier_per_step",
        unit: "—",
        doc: "the default barrier's weight per horizon step c (τ = c N: 5e-3 at N = 10); chosen on the design seeds (`studies/qp_barrier_scaled.toml`)",
        value: Value::Real {
            get: |s| s.controller.mpc.qp_barrier_per_step,
            bounds: mpc::QP_BARRIER_PER_STEP,
            required: false,
        },
    },
    Key {
        path: "controller.solver",
        unit: "—",
        doc: "QP solver: `\"riccati\"` (structure-exploiting interior point, pyramid only), `\"clarabel\"` (sparse), `\"auto\"` = Riccati with the pyramid, Clarabel with the cone; a tick Riccati does not solve goes to Clarabel",
        value: Value::Typed { default: "`\"auto\"`" },
    },
    Key {
        path: "controller.latency_s",
        unit: "s",
        doc: "the actuation delay the controller compensates: the force planner plans from the state its SRB model predicts that far ahead under the forces already sent, and the leg stack acts on that prediction (joints and airborne feet rolled forward at their speeds)",
        value: Value::Real {
            get: |s| s.controller.mpc.latency_s,
            bounds: mpc::LATENCY_S,
            required: false,
        },
    },
    Key {
        path: "gait.name",
        unit: "—",
        doc: "`stand`, `trot`, `pace`, `bound`, `walk`, `pronk`, or a custom name (then `period`, `duty`, `offsets` are required)",
        value: Value::Typed { default: "`\"stand\"`" },
    },
    Key {
        path: "gait.period",
        unit: "s",
        doc: "cycle period override, [0.05, 10]",
        value: Value::Typed { default: "per gait (trot 0.3)" },
    },
    Key {
        path: "gait.duty",
        unit: "—",
        doc: "stance fraction override, (0, 1]",
        value: Value::Typed { default: "per gait (trot 0.5)" },
    },
    Key {
        path: "gait.offsets",
        unit: "—",
        doc: "phase offsets of FR, FL, RR, RL, each in [0, 1)",
        value: Value::Typed { default: "per gait" },
    },
    Key {
        path: "gait.start",
        unit: "s",
        doc: "the robot stands until then",
        value: Value::Real {
            get: |s| s.gait.start,
            bounds: Bounds::new(0.0, 3600.0, End::Closed, End::Closed),
            required: false,
        },
    },
    Key {
        path: "gait.contact",
        unit: "—",
        doc: "which contacts the planner plans with: `\"measured\"` (the feet's sensors reconciled with the schedule: a foot that lands in the second half of its swing becomes a stance foot; a late one keeps its planned force) or `\"schedule\"` (the clock alone, the default before)",
        value: Value::Typed { default: "`\"measured\"`" },
    },
    Key {
        path: "termination.min_height",
        unit: "m",
        doc: "CoM height below which the run ends as `fell`",
        value: Value::Real {
            get: |s| s.termination.min_height,
            bounds: Bounds::new(0.0, 1.0, End::Closed, End::Closed),
            required: false,
        },
    },
    Key {
        path: "termination.max_tilt_deg",
        unit: "°",
        doc: "roll or pitch beyond which the run ends as `fell`",
        value: Value::Real {
            get: |s| s.termination.max_tilt_deg,
            bounds: Bounds::new(0.0, 180.0, End::Open, End::Closed),
            required: false,
        },
    },
    Key {
        path: "reference.max_acceleration",
        unit: "m/s²",
        doc: "rate limit of the commanded speeds",
        value: Value::Real {
            get: |s| s.reference.max_acceleration,
            bounds: Bounds::new(0.0, 100.0, End::Open, End::Closed),
            required: false,
        },
    },
    Key {
        path: "reference.max_yaw_acceleration",
        unit: "rad/s²",
        doc: "rate limit of the yaw rate",
        value: Value::Real {
            get: |s| s.reference.max_yaw_acceleration,
            bounds: Bounds::new(0.0, 100.0, End::Open, End::Closed),
            required: false,
        },
    },
    Key {
        path: "reference.max_height_rate",
        unit: "m/s",
        doc: "rate limit of the height",
        value: Value::Real {
            get: |s| s.reference.max_height_rate,
            bounds: Bounds::new(0.0, 10.0, End::Open, End::Closed),
            required: false,
        },
    },
    Key {
        path: "reference.max_lead",
        unit: "m",
        doc: "how far the reference pose may lead the CoM along the heading",
        value: Value::Real {
            get: |s| s.reference.max_lead,
            bounds: Bounds::new(0.0, 10.0, End::Open, End::Closed),
            required: false,
        },
    },
    Key {
        path: "reference.max_lateral_lead",
        unit: "m",
        doc: "… across the heading",
        value: Value::Real {
            get: |s| s.reference.max_lateral_lead,
            bounds: Bounds::new(0.0, 10.0, End::Open, End::Closed),
            required: false,
        },
    },
    Key {
        path: "reference.max_yaw_lead",
        unit: "rad",
        doc: "… in yaw",
        value: Value::Real {
            get: |s| s.reference.max_yaw_lead,
            bounds: Bounds::new(0.0, std::f64::consts::PI, End::Open, End::Closed),
            required: false,
        },
    },
    Key {
        path: "reference.max_velocity_lead",
        unit: "m/s",
        doc: "how far the reference velocity may differ from the measured one, per axis of the heading frame: after a push the reference starts near the robot's velocity and returns to the command at `max_acceleration`",
        value: Value::Real {
            get: |s| s.reference.max_velocity_lead,
            bounds: Bounds::new(0.0, 100.0, End::Open, End::Closed),
            required: false,
        },
    },
    Key {
        path: "footholds.feedback_gain",
        unit: "s",
        doc: "Raibert velocity-error gain k (√(h/g))",
        value: Value::Real {
            get: |s| s.footholds.feedback_gain,
            bounds: Bounds::new(0.0, 2.0, End::Closed, End::Closed),
            required: false,
        },
    },
    Key {
        path: "footholds.error_gain",
        unit: "s",
        doc: "extra gain on the velocity error beyond `error_deadband`",
        value: Value::Real {
            get: |s| s.footholds.error_gain,
            bounds: Bounds::new(0.0, 2.0, End::Closed, End::Closed),
            required: false,
        },
    },
    Key {
        path: "footholds.error_deadband",
        unit: "m/s",
        doc: "the dead band of `error_gain`",
        value: Value::Real {
            get: |s| s.footholds.error_deadband,
            bounds: Bounds::new(0.0, 10.0, End::Closed, End::Closed),
            required: false,
        },
    },
    Key {
        path: "footholds.max_reach",
        unit: "m",
        doc: "largest horizontal step from the hip",
        value: Value::Real {
            get: |s| s.footholds.max_reach,
            bounds: Bounds::new(0.0, 1.0, End::Open, End::Closed),
            required: false,
        },
    },
    Key {
        path: "footholds.ground_height",
        unit: "m",
        doc: "ground height",
        value: Value::Real {
            get: |s| s.footholds.ground_height,
            bounds: Bounds::new(-1.0, 1.0, End::Closed, End::Closed),
            required: false,
        },
    },
    Key {
        path: "footholds.foot_radius",
        unit: "m",
        doc: "foot sphere radius (the foot site is its centre)",
        value: Value::Real {
            get: |s| s.footholds.foot_radius,
            bounds: Bounds::new(0.0, 0.1, End::Closed, End::Closed),
            required: false,
        },
    },
    Key {
        path: "swing.height",
        unit: "m",
        doc: "apex above the lift-off–touchdown line",
        value: Value::Real {
            get: |s| s.swing.height,
            bounds: Bounds::new(0.0, 0.3, End::Closed, End::Closed),
            required: false,
        },
    },
    Key {
        path: "swing.kp",
        unit: "N/m",
        doc: "Cartesian stiffness",
        value: Value::Real {
            get: |s| s.swing.kp,
            bounds: Bounds::new(0.0, 10000.0, End::Closed, End::Closed),
            required: false,
        },
    },
    Key {
        path: "swing.kd",
        unit: "N·s/m",
        doc: "Cartesian damping",
        value: Value::Real {
            get: |s| s.swing.kd,
            bounds: Bounds::new(0.0, 1000.0, End::Closed, End::Closed),
            required: false,
        },
    },
    Key {
        path: "swing.touchdown_depth",
        unit: "m",
        doc: "the path ends this far below the foothold",
        value: Value::Real {
            get: |s| s.swing.touchdown_depth,
            bounds: Bounds::new(0.0, 0.1, End::Closed, End::Closed),
            required: false,
        },
    },
    Key {
        path: "swing.foot_velocity",
        unit: "—",
        doc: "the foot velocity the damping acts on: `world` (the state's, which carries the trunk velocity estimate) or `encoders` (`J q̇` plus the reference trunk's motion: no base-velocity estimate in it)",
        value: Value::Typed { default: "`world`" },
    },
    Key {
        path: "swing.lead",
        unit: "s",
        doc: "track the swing path this far ahead of the clock (the PD follows about kd/kp behind)",
        value: Value::Real {
            get: |s| s.swing.lead,
            bounds: Bounds::new(0.0, 0.1, End::Closed, End::Closed),
            required: false,
        },
    },
    Key {
        path: "swing.delay_margin",
        unit: "—",
        doc: "c: under a compensated delay L (`controller.latency_s`) the PD runs at kp·r², kd·r and the lead at lead/r, r = 1 / (1 + L / (c · kd/kp)), so the delay costs the loop a bounded phase; 0 = full gains at any delay",
        value: Value::Real {
            get: |s| s.swing.delay_margin,
            bounds: Bounds::new(0.0, 10.0, End::Closed, End::Closed),
            required: false,
        },
    },
    Key {
        path: "leg_dynamics.compensate",
        unit: "—",
        doc: "stance legs in contact add `C(q, q̇) + D q̇_ref + τ_fl tanh(q̇_ref / ω_fl)` to `−Jᵀ f`: the leg's bias forces and its joints' damping and dry friction at the joint speeds the reference needs (MuJoCo's own model; nothing on the rigid-body plant); a stance leg not yet in contact gets its bias forces only",
        value: Value::Typed { default: "true" },
    },
    Key {
        path: "leg_dynamics.swing",
        unit: "—",
        doc: "with `compensate`, swing legs also get the damping and friction at their path's joint speeds (relative to the reference trunk)",
        value: Value::Typed { default: "true" },
    },
    Key {
        path: "leg_dynamics.friction_velocity",
        unit: "rad/s",
        doc: "`ω_fl`",
        value: Value::Real {
            get: |s| s.leg_dynamics.friction_velocity,
            bounds: Bounds::new(0.0, 10.0, End::Open, End::Closed),
            required: false,
        },
    },
    Key {
        path: "leg_dynamics.joint_damping",
        unit: "N·m·s/rad",
        doc: "`D_min`: a planted leg's joint whose nominal damping is lower gets the difference as damping about its reference speed (the A1's joints have 1: nothing added)",
        value: Value::Real {
            get: |s| s.leg_dynamics.joint_damping,
            bounds: Bounds::new(0.0, 1000.0, End::Closed, End::Closed),
            required: false,
        },
    },
    Key {
        path: "leg_dynamics.max_joint_speed",
        unit: "rad/s",
        doc: "the joint speeds the damping and friction are compensated at are clamped to this: a swing foot chasing a pushed trunk asks for 40–50 rad/s, whose damping alone would take more torque than the motor has (chosen on design seeds: `docs/results/joint_speed_design.md`)",
        value: Value::Real {
            get: |s| s.leg_dynamics.max_joint_speed,
            bounds: Bounds::new(0.0, 1000.0, End::Open, End::Closed),
            required: false,
        },
    },
    Key {
        path: "randomize.initial.position",
        unit: "m",
        doc: "std of the start's CoM shift x, y, z",
        value: Value::Real3 {
            get: |s| s.randomize.initial.position,
            bounds: Bounds::new(0.0, 0.05, End::Closed, End::Closed),
        },
    },
    Key {
        path: "randomize.initial.yaw",
        unit: "rad",
        doc: "std of the start's heading change",
        value: Value::Real {
            get: |s| s.randomize.initial.yaw,
            bounds: Bounds::new(0.0, std::f64::consts::PI, End::Closed, End::Closed),
            required: false,
        },
    },
    Key {
        path: "randomize.initial.velocity",
        unit: "m/s",
        doc: "std of the velocity added to the trunk at the start, world frame",
        value: Value::Real3 {
            get: |s| s.randomize.initial.velocity,
            bounds: Bounds::new(0.0, 1.0, End::Closed, End::Closed),
        },
    },
    Key {
        path: "randomize.initial.angular_velocity",
        unit: "rad/s",
        doc: "std of the body-frame angular velocity added at the start",
        value: Value::Real3 {
            get: |s| s.randomize.initial.angular_velocity,
            bounds: Bounds::new(0.0, 2.0, End::Closed, End::Closed),
        },
    },
    Key {
        path: "randomize.observation.position",
        unit: "m",
        doc: "std of the noise on the CoM position the controller sees, every physics step",
        value: Value::Real3 {
            get: |s| s.randomize.observation.position,
            bounds: Bounds::new(0.0, 0.1, End::Closed, End::Closed),
        },
    },
    Key {
        path: "randomize.observation.euler",
        unit: "rad",
        doc: "same for roll, pitch, yaw",
        value: Value::Real3 {
            get: |s| s.randomize.observation.euler,
            bounds: Bounds::new(0.0, 0.5, End::Closed, End::Closed),
        },
    },
    Key {
        path: "randomize.observation.velocity",
        unit: "m/s",
        doc: "same for the CoM velocity",
        value: Value::Real3 {
            get: |s| s.randomize.observation.velocity,
            bounds: Bounds::new(0.0, 2.0, End::Closed, End::Closed),
        },
    },
    Key {
        path: "randomize.observation.angular_velocity",
        unit: "rad/s",
        doc: "same for ω_B",
        value: Value::Real3 {
            get: |s| s.randomize.observation.angular_velocity,
            bounds: Bounds::new(0.0, 5.0, End::Closed, End::Closed),
        },
    },
    Key {
        path: "randomize.command.vx",
        unit: "m/s",
        doc: "std of one offset per `[[commands]]` entry",
        value: Value::Real {
            get: |s| s.randomize.command.vx,
            bounds: Bounds::new(0.0, 2.0, End::Closed, End::Closed),
            required: false,
        },
    },
    Key {
        path: "randomize.command.vy",
        unit: "m/s",
        doc: "same across",
        value: Value::Real {
            get: |s| s.randomize.command.vy,
            bounds: Bounds::new(0.0, 2.0, End::Closed, End::Closed),
            required: false,
        },
    },
    Key {
        path: "randomize.command.yaw_rate",
        unit: "rad/s",
        doc: "same for the yaw rate",
        value: Value::Real {
            get: |s| s.randomize.command.yaw_rate,
            bounds: Bounds::new(0.0, 3.0, End::Closed, End::Closed),
            required: false,
        },
    },
    Key {
        path: "terrain.kind",
        unit: "—",
        doc: "`flat`, `slope` (ramp up, flat top, ramp down), `steps` (steps up, landing, steps down), `rough` (seeded heightfield)",
        value: Value::Typed { default: "`\"flat\"`" },
    },
    Key {
        path: "terrain.start",
        unit: "m",
        doc: "where the feature starts along x",
        value: Value::Real {
            get: |s| s.terrain.start,
            bounds: Bounds::new(0.0, 100.0, End::Closed, End::Closed),
            required: false,
        },
    },
    Key {
        path: "terrain.half_width",
        unit: "m",
        doc: "half its width across",
        value: Value::Real {
            get: |s| s.terrain.half_width,
            bounds: Bounds::new(0.2, 10.0, End::Closed, End::Closed),
            required: false,
        },
    },
    Key {
        path: "terrain.slope_deg",
        unit: "°",
        doc: "ramp angle",
        value: Value::Real {
            get: |s| s.terrain.slope_deg,
            bounds: Bounds::new(-30.0, 30.0, End::Closed, End::Closed),
            required: false,
        },
    },
    Key {
        path: "terrain.slope_length",
        unit: "m",
        doc: "horizontal length of each ramp",
        value: Value::Real {
            get: |s| s.terrain.slope_length,
            bounds: Bounds::new(0.1, 20.0, End::Closed, End::Closed),
            required: false,
        },
    },
    Key {
        path: "terrain.top_length",
        unit: "m",
        doc: "flat top (slope) or landing (steps)",
        value: Value::Real {
            get: |s| s.terrain.top_length,
            bounds: Bounds::new(0.0, 20.0, End::Closed, End::Closed),
            required: false,
        },
    },
    Key {
        path: "terrain.steps_height",
        unit: "m",
        doc: "height of each step",
        value: Value::Real {
            get: |s| s.terrain.steps_height,
            bounds: Bounds::new(-0.2, 0.2, End::Closed, End::Closed),
            required: false,
        },
    },
    Key {
        path: "terrain.steps_depth",
        unit: "m",
        doc: "depth of each step",
        value: Value::Real {
            get: |s| s.terrain.steps_depth,
            bounds: Bounds::new(0.1, 2.0, End::Closed, End::Closed),
            required: false,
        },
    },
    Key {
        path: "terrain.steps_count",
        unit: "—",
        doc: "steps up (and as many down)",
        value: Value::Integer {
            get: |s| s.terrain.steps_count as u64,
            min: 1,
            max: 20,
        },
    },
    Key {
        path: "terrain.rough_amplitude",
        unit: "m",
        doc: "amplitude about the mean (ground from 0 to 2 × amplitude)",
        value: Value::Real {
            get: |s| s.terrain.rough_amplitude,
            bounds: Bounds::new(0.0, 0.1, End::Closed, End::Closed),
            required: false,
        },
    },
    Key {
        path: "terrain.rough_wavelength",
        unit: "m",
        doc: "wavelength of the field (sampled every wavelength / 8)",
        value: Value::Real {
            get: |s| s.terrain.rough_wavelength,
            bounds: Bounds::new(0.1, 5.0, End::Closed, End::Closed),
            required: false,
        },
    },
    Key {
        path: "terrain.rough_length",
        unit: "m",
        doc: "length of the rough patch (faded in and out over one wavelength)",
        value: Value::Real {
            get: |s| s.terrain.rough_length,
            bounds: Bounds::new(0.5, 20.0, End::Closed, End::Closed),
            required: false,
        },
    },
    Key {
        path: "terrain.rough_seed",
        unit: "—",
        doc: "seed of the field; unset = the scenario's `seed`",
        value: Value::Typed { default: "unset" },
    },
    Key {
        path: "output.rrd",
        unit: "path",
        doc: "write a Rerun recording here (`--rrd` overrides)",
        value: Value::Typed { default: "unset" },
    },
    Key {
        path: "output.record",
        unit: "—",
        doc: "with `--out DIR`, also write `DIR/recording.rrd`",
        value: Value::Typed { default: "true" },
    },
    Key {
        path: "output.frame_rate",
        unit: "Hz",
        doc: "rate of the robot's 3D poses in the recording",
        value: Value::Real {
            get: |s| s.output.frame_rate,
            bounds: Bounds::new(0.0, 1000.0, End::Open, End::Closed),
            required: false,
        },
    },
    Key {
        path: "output.solve_times",
        unit: "—",
        doc: "also record wall-clock solve times (makes the file differ run to run)",
        value: Value::Typed { default: "false" },
    },
    Key {
        path: "output.timeseries",
        unit: "—",
        doc: "with `--out DIR`, also write `DIR/timeseries.csv` (one row per planner tick)",
        value: Value::Typed { default: "false" },
    },
];

/// Checks every real key's range: the first out of its range, as a [`RangeError`].
pub fn check(s: &Scenario) -> Result<(), RangeError> {
    for key in KEYS {
        match &key.value {
            Value::Real { get, bounds, .. } => bounds.check(key.path, key.unit, get(s))?,
            Value::Real3 { get, bounds } => {
                let v = get(s);
                if !v.iter().all(|x| bounds.contains(*x)) {
                    let range = match key.unit {
                        "—" => format!("each in {}", bounds.interval()),
                        unit => format!("each in {} {unit}", bounds.interval()),
                    };
                    return Err(RangeError::new(key.path, range, format!("{v:?}")));
                }
            }
            Value::Integer { get, min, max } => {
                let v = get(s);
                if !(*min..=*max).contains(&v) {
                    return Err(RangeError::new(key.path, format!("{min}..={max}"), v));
                }
            }
            Value::Typed { .. } => {}
        }
    }
    Ok(())
}

/// Sections inside declared ones whose keys are not declared here (their types check them,
/// their tables are written by hand).
pub const UNDECLARED: [&str; 1] = ["controller.critic"];

/// The section of `path` and its name there: the longest of [`SECTIONS`] and [`UNDECLARED`]
/// it lies in (`""`: the top level) and the rest (`randomize.initial.yaw`: `randomize`,
/// `initial.yaw`).
pub fn section_of(path: &str) -> (&'static str, &str) {
    SECTIONS
        .iter()
        .chain(&UNDECLARED)
        .filter(|s| !s.is_empty())
        .filter_map(|s| Some((*s, path.strip_prefix(s)?.strip_prefix('.')?)))
        .max_by_key(|(s, _)| s.len())
        .unwrap_or(("", path))
}

/// `x` as the docs write it: `5e-4` below 0.001, else as Rust prints it (`0.03`, `200`).
fn short(x: f64) -> String {
    if x != 0.0 && x.abs() < 1e-3 {
        format!("{x:e}")
    } else {
        x.to_string()
    }
}

/// The key table of `section` (markdown: key, unit, default, meaning).
pub fn table(section: &str) -> String {
    // Every key but `duration` has a default.
    let defaults: Scenario = toml::from_str("duration = 1.0").expect("the defaults parse");
    let mut out = String::from("| key | unit | default | meaning |\n|---|---|---|---|\n");
    for key in KEYS.iter().filter(|k| section_of(k.path).0 == section) {
        let name = section_of(key.path).1;
        let (default, meaning) = match &key.value {
            Value::Typed { default } => (default.to_string(), key.doc.to_string()),
            Value::Real3 { get, bounds } => {
                let [x, y, z] = get(&defaults);
                (
                    format!("`[{x}, {y}, {z}]`"),
                    format!("{}, each in {}", key.doc, bounds.interval()),
                )
            }
            Value::Integer { get, min, max } => (
                get(&defaults).to_string(),
                format!("{}, {min}..={max}", key.doc),
            ),
            Value::Real {
                get,
                bounds,
                required,
            } => {
                let value = short(get(&defaults));
                let default = match (required, rule_of(key.path)) {
                    (true, _) => "required".to_string(),
                    (false, None) => value.to_string(),
                    (false, Some(rule)) => match rule.factor() {
                        Some(factor) => format!("{value}, scaled {factor}"),
                        None => format!("the model's (A1: {value})"),
                    },
                };
                (default, format!("{}, {}", key.doc, bounds.interval()))
            }
        };
        out += &format!("| `{name}` | {} | {default} | {meaning} |\n", key.unit);
    }
    out
}

/// `readme` with the table right after each `<!-- keys: SECTION -->` marker (its `|` lines)
/// replaced by [`table`] of that section (`top level`: the keys outside any section); an
/// unknown section is an error naming it.
pub fn tables(readme: &str) -> Result<String, String> {
    let mut out = String::new();
    let mut lines = readme.split_inclusive('\n').peekable();
    while let Some(line) = lines.next() {
        out += line;
        let Some(section) = line
            .trim()
            .strip_prefix("<!-- keys: ")
            .and_then(|rest| rest.strip_suffix(" -->"))
        else {
            continue;
        };
        let section = if section == "top level" { "" } else { section };
        if !SECTIONS.contains(&section) {
            return Err(format!("no keys are declared for the section {section:?}"));
        }
        while lines.next_if(|l| l.starts_with('|')).is_some() {}
        out += &table(section);
    }
    Ok(out)
}
