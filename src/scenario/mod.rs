//! Scenarios: one run described in a TOML file, strictly parsed (an unknown key or a wrong
//! type is an error naming the file, the line and the key), then validated (a value out of
//! range is an error naming the field and the allowed range).
//!
//! `--set key.path=value` overrides are applied to the parsed TOML before it is typed, so
//! any scenario value can be changed from the command line.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::control::critic::CriticSettings;
use crate::control::mpc::MpcSettings;
use crate::locomotion::foothold::FootholdSettings;
use crate::locomotion::gait::{Gait, GaitError, BUILT_IN};
use crate::locomotion::reference::ReferenceSettings;
use crate::locomotion::swing::SwingSettings;
use crate::plant::mismatch::Mismatch;

/// Scenario errors.
#[derive(Debug, Error)]
pub enum ScenarioError {
    /// The file cannot be read.
    #[error("cannot read scenario {path}: {message}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The OS's message.
        message: String,
    },
    /// TOML syntax, an unknown key or a wrong type.
    #[error("scenario {path}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// The parser's message, with line and key.
        message: String,
    },
    /// A `--set` override is malformed.
    #[error("override `{text}`: {message}")]
    Override {
        /// The override as given.
        text: String,
        /// What is wrong.
        message: String,
    },
    /// A section is invalid as a whole.
    #[error("scenario {path}: `{field}`: {message}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// Dotted field name.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// A value is out of range.
    #[error("scenario {path}: `{field}` = {value} is out of range (allowed: {range})")]
    Range {
        /// The file.
        path: PathBuf,
        /// Dotted field name.
        field: String,
        /// The value.
        value: String,
        /// Allowed range.
        range: String,
    },
}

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
}

impl Default for PlantConfig {
    fn default() -> Self {
        Self {
            kind: PlantKind::Mujoco,
            mjcf: PathBuf::from("mjcf/scene_flat.xml"),
            rigid_body_friction: 0.8,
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
}

impl Default for GaitConfig {
    fn default() -> Self {
        Self {
            name: "stand".into(),
            period: None,
            duty: None,
            offsets: None,
            start: 0.3,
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

/// A scenario: everything one run needs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Name (defaults to the file stem).
    #[serde(default)]
    pub name: String,
    /// Simulated duration (s).
    pub duration: f64,
    /// Seed of everything random in the run.
    #[serde(default)]
    pub seed: u64,
    /// The plant.
    #[serde(default)]
    pub plant: PlantConfig,
    /// The force planner.
    #[serde(default)]
    pub controller: ControllerConfig,
    /// The gait.
    #[serde(default)]
    pub gait: GaitConfig,
    /// Command timeline (sorted by `t`); empty = stand still.
    #[serde(default)]
    pub commands: Vec<CommandPoint>,
    /// Pushes on the trunk (`[[pushes]]`, or `[[disturbances]]`).
    #[serde(default, alias = "disturbances")]
    pub pushes: Vec<Push>,
    /// Fall limits.
    #[serde(default)]
    pub termination: Termination,
    /// Body reference filter.
    #[serde(default)]
    pub reference: ReferenceSettings,
    /// Foothold heuristic.
    #[serde(default)]
    pub footholds: FootholdSettings,
    /// Swing legs.
    #[serde(default)]
    pub swing: SwingSettings,
    /// Outputs.
    #[serde(default)]
    pub output: OutputConfig,
    /// Model mismatch (plant changes, actuation latency, controller-side SRB overrides).
    #[serde(default)]
    pub mismatch: Mismatch,
    /// Where the scenario was read from (relative paths inside resolve against the working
    /// directory).
    #[serde(skip)]
    pub source: PathBuf,
}

/// `v ≥ 0` and finite (NaN fails).
fn non_negative(v: f64) -> bool {
    v.is_finite() && v >= 0.0
}

/// `v > 0` and finite (NaN fails).
fn positive(v: f64) -> bool {
    v.is_finite() && v > 0.0
}

/// Splits `key.path=value` and parses the value as a TOML literal (a bare word is a string).
fn parse_override(text: &str) -> Result<(Vec<String>, toml::Value), ScenarioError> {
    let err = |message: &str| ScenarioError::Override {
        text: text.to_string(),
        message: message.to_string(),
    };
    let (key, value) = text
        .split_once('=')
        .ok_or_else(|| err("expected KEY=VALUE"))?;
    let path: Vec<String> = key
        .trim()
        .split('.')
        .map(|s| s.trim().to_string())
        .collect();
    if path.iter().any(String::is_empty) {
        return Err(err("empty key segment"));
    }
    Ok((path, parse_literal(value)))
}

/// Parses `text` as a TOML literal (`4`, `0.5`, `"rql"`, `[0.0, 0.5, 0.5, 0.0]`, `true`);
/// anything that is not one is taken as a bare string (`rql`).
pub fn parse_literal(text: &str) -> toml::Value {
    let text = text.trim();
    toml::from_str::<toml::Table>(&format!("v = {text}"))
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(text.to_string()))
}

fn apply_override(
    table: &mut toml::Table,
    path: &[String],
    value: toml::Value,
    text: &str,
) -> Result<(), ScenarioError> {
    let (last, parents) = path.split_last().expect("override paths are non-empty");
    let mut cursor = table;
    for p in parents {
        let entry = cursor
            .entry(p.clone())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        cursor = match entry {
            toml::Value::Table(t) => t,
            _ => {
                return Err(ScenarioError::Override {
                    text: text.to_string(),
                    message: format!("`{p}` is not a table"),
                })
            }
        };
    }
    cursor.insert(last.clone(), value);
    Ok(())
}

impl Scenario {
    /// Reads and validates `path`, applying `overrides` (`key.path=value`).
    pub fn load(path: impl AsRef<Path>, overrides: &[String]) -> Result<Self, ScenarioError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Read {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        Self::parse(&text, path, overrides)
    }

    /// Parses scenario `text` (from `path`, for messages) with `overrides`.
    pub fn parse(text: &str, path: &Path, overrides: &[String]) -> Result<Self, ScenarioError> {
        let parse_err = |message: String| ScenarioError::Parse {
            path: path.to_path_buf(),
            message: message
                .trim()
                .replace('\n', " ")
                .split_whitespace()
                .collect::<Vec<_>>()
                .join(" "),
        };
        let mut scenario: Scenario = if overrides.is_empty() {
            // Straight from the text, so errors carry line numbers.
            toml::from_str(text).map_err(|e| parse_err(e.to_string()))?
        } else {
            let mut table: toml::Table =
                toml::from_str(text).map_err(|e| parse_err(e.to_string()))?;
            for o in overrides {
                let (key, value) = parse_override(o)?;
                apply_override(&mut table, &key, value, o)?;
            }
            Scenario::deserialize(table)
                .map_err(|e| parse_err(format!("after overrides {overrides:?}: {}", e.message())))?
        };
        scenario.source = path.to_path_buf();
        if scenario.name.is_empty() {
            scenario.name = path
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "scenario".into());
        }
        scenario.validate()?;
        Ok(scenario)
    }

    fn range(&self, field: &str, value: impl ToString, range: &str) -> ScenarioError {
        ScenarioError::Range {
            path: self.source.clone(),
            field: field.to_string(),
            value: value.to_string(),
            range: range.to_string(),
        }
    }

    /// Checks every range the types do not.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        if !(self.duration > 0.0 && self.duration <= 3600.0) {
            return Err(self.range("duration", self.duration, "(0, 3600] s"));
        }
        self.controller.mpc.validate().map_err(|e| match e {
            crate::control::mpc::MpcError::Setting {
                field,
                range,
                value,
            } => self.range(&format!("controller.{field}"), value, range),
            other => ScenarioError::Invalid {
                path: self.source.clone(),
                field: "controller".into(),
                message: other.to_string(),
            },
        })?;
        if let Err((field, range, value)) = self.mismatch.check() {
            return Err(self.range(&format!("mismatch.{field}"), value, range));
        }
        if let Err((field, range, value)) = self.controller.critic.check() {
            return Err(self.range(&format!("controller.{field}"), value, range));
        }
        self.gait.resolve().map_err(|e| ScenarioError::Invalid {
            path: self.source.clone(),
            field: "gait".into(),
            message: e.to_string(),
        })?;
        if !non_negative(self.gait.start) {
            return Err(self.range("gait.start", self.gait.start, ">= 0 s"));
        }
        for (i, c) in self.commands.iter().enumerate() {
            if !non_negative(c.t) {
                return Err(self.range(&format!("commands[{i}].t"), c.t, ">= 0 s"));
            }
            if let Some(h) = c.height {
                if !(0.1..=0.4).contains(&h) {
                    return Err(self.range(&format!("commands[{i}].height"), h, "[0.1, 0.4] m"));
                }
            }
            if i > 0 && c.t < self.commands[i - 1].t {
                return Err(self.range(&format!("commands[{i}].t"), c.t, "sorted by time"));
            }
        }
        for (i, p) in self.pushes.iter().enumerate() {
            if !(non_negative(p.t) && positive(p.duration)) {
                return Err(self.range(
                    &format!("pushes[{i}]"),
                    format!("t = {}, duration = {}", p.t, p.duration),
                    "t >= 0, duration > 0",
                ));
            }
        }
        if !non_negative(self.termination.min_height) {
            return Err(self.range(
                "termination.min_height",
                self.termination.min_height,
                ">= 0 m",
            ));
        }
        if !(self.termination.max_tilt_deg > 0.0 && self.termination.max_tilt_deg <= 180.0) {
            return Err(self.range(
                "termination.max_tilt_deg",
                self.termination.max_tilt_deg,
                "(0, 180]",
            ));
        }
        if ![
            self.swing.height,
            self.swing.kp,
            self.swing.kd,
            self.swing.touchdown_depth,
        ]
        .into_iter()
        .all(non_negative)
        {
            return Err(self.range(
                "swing",
                format!("{:?}", self.swing),
                "height, kp, kd, touchdown_depth >= 0",
            ));
        }
        if !(positive(self.output.frame_rate) && self.output.frame_rate <= 1000.0) {
            return Err(self.range("output.frame_rate", self.output.frame_rate, "(0, 1000] Hz"));
        }
        if !positive(self.plant.rigid_body_friction) {
            return Err(self.range(
                "plant.rigid_body_friction",
                self.plant.rigid_body_friction,
                "> 0",
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str, overrides: &[&str]) -> Result<Scenario, ScenarioError> {
        let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
        Scenario::parse(text, Path::new("test.toml"), &o)
    }

    #[test]
    fn defaults_fill_a_minimal_scenario() {
        let s = parse("duration = 2.0", &[]).unwrap();
        assert_eq!(s.name, "test");
        assert_eq!(s.controller.mpc.horizon, 10);
        assert_eq!(s.gait.resolve().unwrap().name, "stand");
    }

    #[test]
    fn overrides_reach_nested_keys() {
        let s = parse(
            "duration = 2.0\n[controller]\nhorizon = 10\n",
            &["controller.horizon=4", "gait.name=trot", "duration=3"],
        )
        .unwrap();
        assert_eq!(s.controller.mpc.horizon, 4);
        assert_eq!(s.gait.name, "trot");
        assert_eq!(s.duration, 3.0);
    }

    #[test]
    fn disturbances_is_an_alias_of_pushes() {
        let s = parse(
            "duration = 1.0\n[[disturbances]]\nt = 0.2\nduration = 0.1\nforce = [0.0, 10.0, 0.0]\n",
            &[],
        )
        .unwrap();
        assert_eq!(s.pushes.len(), 1);
        assert_eq!(s.pushes[0].force, [0.0, 10.0, 0.0]);
    }

    #[test]
    fn unknown_controller_keys_are_errors() {
        let err = parse("duration = 2.0\n[controller]\nhorizn = 4\n", &[])
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("line 2") && err.contains("unknown field `horizn`"),
            "{err}"
        );
    }
}
