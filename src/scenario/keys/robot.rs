//! The robot stack's keys: `[plant]`, `[gait]`, `[termination]`, `[reference]`,
//! `[footholds]`, `[swing]` and `[leg_dynamics]`.

use super::{Key, Value};
use crate::range::{Bounds, End};

/// In the order of the docs.
pub(super) const KEYS: &[Key] = &[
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
];
