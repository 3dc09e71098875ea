//! The sections of a scenario file: `[plant]`, `[controller]`, `[gait]`, `[[commands]]`,
//! `[[pushes]]`, `[termination]`, `[output]`.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use crate::control::critic::CriticSettings;
use crate::control::mpc::MpcSettings;
use crate::locomotion::contact::ContactSource;
use crate::locomotion::gait::{Gait, GaitError, BUILT_IN};

/// Which plant simulates the robot.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlantKind {
    /// MuJoCo with full leg dynamics.
    #[default]
    Mujoco,
    /// The SRB model itself (no legs).
    RigidBody,
}

/// `[plant]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlantConfig {
    /// `mujoco` or `rigid_body`.
    pub kind: PlantKind,
    /// The MJCF scene (also the source of the SRB parameters for the rigid-body plant).
    pub mjcf: PathBuf,
    /// Ground friction of the rigid-body plant.
    pub rigid_body_friction: f64,
    /// The feet's contact sensor (N): a foot is in contact while the vertical ground
    /// reaction force on it exceeds this (MuJoCo plant; the rigid-body plant's feet touch
    /// when they are on its flat ground). Default 6 N (× M), three standard deviations of
    /// the 2 N foot-force noise (`noise.foot_force`), so a swinging foot's noise alone seldom
    /// fires it; chosen on design seeds against 15, 10 and 5 N
    /// (`docs/results/contact_threshold.md`): at 15 N a lightly loaded stance foot (the walk's
    /// third foot, a trot foot under 30 ms of delay) read as off the ground.
    pub contact_threshold: f64,
    /// The keyframe the robot starts from (unset: `stand`, else the model's only or first
    /// keyframe; the run's start event names it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub keyframe: Option<String>,
}

impl Default for PlantConfig {
    fn default() -> Self {
        Self {
            kind: PlantKind::Mujoco,
            mjcf: crate::plant::mujoco::shipped::default_scene(),
            rigid_body_friction: 0.8,
            contact_threshold: 6.0,
            keyframe: None,
        }
    }
}

/// Which force planner runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ControllerKind {
    /// The paper's MPC (Algorithm 1).
    #[default]
    Mpc,
    /// Roll-out Q-learning (Algorithm 2): MPC with a learned terminal Q-function.
    Rql,
}

/// `[controller]`: the planner kind, its settings (the keys of [`MpcSettings`]) and, for
/// RQL, `[controller.critic]` ([`CriticSettings`]).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "toml::Table")]
pub struct ControllerConfig {
    /// `mpc`.
    pub kind: ControllerKind,
    /// Horizon, δ, weights, μ, f_max, γ, SQP iterations, QP settings.
    #[serde(flatten)]
    pub mpc: MpcSettings,
    /// The RQL critic.
    pub critic: CriticSettings,
}

impl TryFrom<toml::Table> for ControllerConfig {
    type Error = String;

    fn try_from(mut table: toml::Table) -> Result<Self, String> {
        let kind = match table.remove("kind") {
            Some(v) => ControllerKind::deserialize(v)
                .map_err(|e| format!("controller.kind: {}", e.message()))?,
            None => ControllerKind::default(),
        };
        let critic = match table.remove("critic") {
            Some(v) => CriticSettings::deserialize(v)
                .map_err(|e| format!("controller.critic: {}", e.message()))?,
            None => CriticSettings::default(),
        };
        let mpc =
            MpcSettings::deserialize(table).map_err(|e| format!("controller: {}", e.message()))?;
        Ok(Self { kind, mpc, critic })
    }
}

/// `[gait]`: a built-in gait by name, with optional overrides, or a custom one.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GaitConfig {
    /// Built-in name (`stand`, `trot`, `pace`, `bound`, `walk`, `pronk`) or a custom name
    /// (then `period`, `duty` and `offsets` are required).
    pub name: String,
    /// Period override (s).
    pub period: Option<f64>,
    /// Duty factor override.
    pub duty: Option<f64>,
    /// Phase offsets override (FR, FL, RR, RL).
    pub offsets: Option<[f64; 4]>,
    /// When the gait starts (s); the robot stands before.
    pub start: f64,
    /// Which contacts the force planner plans with: `measured` (default: the schedule
    /// reconciled with the feet's sensors; a swing foot that lands in the second half of its
    /// swing becomes a stance foot, a late one keeps its planned force) or `schedule` (the
    /// gait clock alone).
    pub contact: ContactSource,
}

impl Default for GaitConfig {
    fn default() -> Self {
        Self {
            name: "stand".into(),
            period: None,
            duty: None,
            offsets: None,
            start: 0.3,
            contact: ContactSource::Measured,
        }
    }
}

impl GaitConfig {
    /// The gait this describes.
    pub fn resolve(&self) -> Result<Gait, GaitError> {
        let mut gait = if BUILT_IN.contains(&self.name.as_str()) {
            Gait::built_in(&self.name)?
        } else {
            match (self.period, self.duty, self.offsets) {
                (Some(period), Some(duty), Some(offsets)) => Gait {
                    name: self.name.clone(),
                    period,
                    duty,
                    offsets,
                },
                _ => return Err(GaitError::Unknown(self.name.clone())),
            }
        };
        if let Some(p) = self.period {
            gait.period = p;
        }
        if let Some(d) = self.duty {
            gait.duty = d;
        }
        if let Some(o) = self.offsets {
            gait.offsets = o;
        }
        gait.validate()?;
        Ok(gait)
    }
}

/// One entry of the command timeline: from time `t` on, track this command.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CommandPoint {
    /// Start time (s).
    pub t: f64,
    /// Forward speed (m/s).
    #[serde(default)]
    pub vx: f64,
    /// Lateral speed (m/s).
    #[serde(default)]
    pub vy: f64,
    /// Yaw rate (rad/s).
    #[serde(default)]
    pub yaw_rate: f64,
    /// CoM height (m); unset keeps the height at the start of the run.
    #[serde(default)]
    pub height: Option<f64>,
    /// A built-in gait to change to (`stand`, `trot`, `pace`, `bound`, `walk`, `pronk`);
    /// unset keeps the gait. The change happens at the first instant from `t` on at which no
    /// leg is in mid-swing (`locomotion::gait::switch_time`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gait: Option<String>,
}

/// A push on the trunk.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Push {
    /// Start time (s).
    pub t: f64,
    /// Duration (s).
    pub duration: f64,
    /// Force, world frame (N).
    pub force: [f64; 3],
    /// Application point in the trunk frame (m).
    #[serde(default)]
    pub point: [f64; 3],
    /// Whether `force` is written for a robot of the A1's mass and scales with the loaded
    /// robot's mass (the shipped scenarios' pushes); default false: newtons as written.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub scale_with_mass: bool,
}

/// `[termination]`: when a run counts as fallen.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Termination {
    /// CoM height below which the robot has fallen (m).
    pub min_height: f64,
    /// Roll or pitch beyond which the robot has fallen (degrees).
    pub max_tilt_deg: f64,
}

impl Default for Termination {
    fn default() -> Self {
        Self {
            min_height: 0.12,
            max_tilt_deg: 45.0,
        }
    }
}

/// `[output]`: what a run writes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputConfig {
    /// Write a Rerun recording here (`--rrd` overrides; with `--out DIR` the default is
    /// `DIR/recording.rrd`).
    pub rrd: Option<PathBuf>,
    /// Whether `--out DIR` also writes `DIR/recording.rrd`.
    pub record: bool,
    /// Rate of the 3D robot poses in the recording (Hz); scalars are logged every MPC tick.
    pub frame_rate: f64,
    /// Also record the planner's wall-clock solve times (makes the file irreproducible).
    pub solve_times: bool,
    /// With `--out DIR`, also write `DIR/timeseries.csv` (one row per MPC tick).
    pub timeseries: bool,
}

impl Default for OutputConfig {
    fn default() -> Self {
        Self {
            rrd: None,
            record: true,
            frame_rate: 50.0,
            solve_times: false,
            timeseries: false,
        }
    }
}
