//! The run's keys: the top level, `[controller]` (the MPC's own ranges), `[randomize]`,
//! `[terrain]` and `[output]`.

use super::{Key, Value};
use crate::control::mpc::ranges as mpc;
use crate::range::{Bounds, End};

/// In the order of the docs.
pub(super) const KEYS: &[Key] = &[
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
