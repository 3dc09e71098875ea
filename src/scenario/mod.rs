//! Scenarios: one run described in a TOML file, strictly parsed (an unknown key or a wrong
//! type is an error naming the file, the line and the key), then validated (a value out of
//! range is an error naming the field and the allowed range).
//!
//! `--set key.path=value` overrides are applied to the parsed TOML before it is typed, so
//! any scenario value can be changed from the command line.

mod error;
pub mod keys;
mod overrides;
pub mod randomize;
mod scaled;
mod sections;
pub mod shipped;
mod validate;

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::locomotion::dynamics::LegDynamicsSettings;
use crate::locomotion::foothold::FootholdSettings;
use crate::locomotion::reference::ReferenceSettings;
use crate::locomotion::swing::SwingSettings;
use crate::plant::mismatch::Mismatch;
use crate::plant::terrain::Terrain;

pub use error::ScenarioError;
pub use overrides::parse_literal;
use overrides::{apply_override, parse_override};
pub use scaled::keys_of;
pub use sections::{
    CommandPoint, ControllerConfig, ControllerKind, GaitConfig, OutputConfig, PlantConfig,
    PlantKind, Push, Termination,
};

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
    /// Leg-dynamics compensation in the leg stack.
    #[serde(default)]
    pub leg_dynamics: LegDynamicsSettings,
    /// The ground (MuJoCo plant only; the rigid-body plant has flat ground).
    #[serde(default)]
    pub terrain: Terrain,
    /// Outputs.
    #[serde(default)]
    pub output: OutputConfig,
    /// Where the controller's state comes from: the truth or a Kalman filter on sensors.
    #[serde(default)]
    pub estimator: crate::estimator::EstimatorSettings,
    /// Model mismatch (plant changes, actuation latency, controller-side SRB overrides).
    #[serde(default)]
    pub mismatch: Mismatch,
    /// What `seed` randomises (off unless turned on).
    #[serde(default)]
    pub randomize: randomize::Randomize,
    /// Where the scenario was read from (relative paths inside resolve against its folder).
    #[serde(skip)]
    pub source: PathBuf,
    /// The dotted keys the file and its overrides set: a robot-scaled key among them keeps
    /// its value on every robot ([`Scenario::scaled_to`]).
    #[serde(skip)]
    pub explicit: std::collections::BTreeSet<String>,
}

impl Scenario {
    /// Finds a scenario by path or by name: an existing file `arg` is read; otherwise `arg`
    /// (with or without `.toml`) names a shipped scenario ([`shipped::SCENARIOS`]).
    pub fn locate(arg: impl AsRef<Path>, overrides: &[String]) -> Result<Self, ScenarioError> {
        let arg = arg.as_ref();
        if arg.is_file() {
            return Self::load(arg, overrides);
        }
        let name = arg.to_str().unwrap_or_default();
        let name = name.strip_prefix(shipped::PREFIX).unwrap_or(name);
        match shipped::text(name) {
            Some(text) if !name.contains('/') => {
                let stem = name.strip_suffix(".toml").unwrap_or(name);
                let path = PathBuf::from(format!("{}{stem}.toml", shipped::PREFIX));
                Self::parse(text, &path, overrides)
            }
            _ => Err(ScenarioError::Read {
                path: arg.to_path_buf(),
                message: format!(
                    "no such file, and no shipped scenario of that name (shipped: {})",
                    shipped::names()
                ),
            }),
        }
    }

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
        let mut table: toml::Table = toml::from_str(text).map_err(|e| parse_err(e.to_string()))?;
        let mut scenario: Scenario = if overrides.is_empty() {
            // Straight from the text, so errors carry line numbers.
            toml::from_str(text).map_err(|e| parse_err(e.to_string()))?
        } else {
            for o in overrides {
                let (key, value) = parse_override(o)?;
                apply_override(&mut table, &key, value, o)?;
            }
            Scenario::deserialize(table.clone())
                .map_err(|e| parse_err(format!("after overrides {overrides:?}: {}", e.message())))?
        };
        scenario.explicit = scaled::keys_of(&table);
        scenario.source = path.to_path_buf();
        scenario.resolve_paths();
        if scenario.name.is_empty() {
            scenario.name = path
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "scenario".into());
        }
        scenario.validate()?;
        Ok(scenario)
    }

    /// Makes the relative paths of the file (model, critic weights, recording) relative to
    /// the file's folder; shipped models (`<shipped>/…`) and paths of a shipped scenario stay.
    fn resolve_paths(&mut self) {
        let Some(dir) = self
            .source
            .parent()
            .filter(|d| !d.as_os_str().is_empty() && !d.starts_with(shipped::PREFIX))
            .map(Path::to_path_buf)
        else {
            return;
        };
        let fix = |p: &mut PathBuf| {
            if p.is_relative() && !p.starts_with(shipped::PREFIX) {
                *p = dir.join(&*p);
            }
        };
        fix(&mut self.plant.mjcf);
        for p in [
            &mut self.controller.critic.load,
            &mut self.controller.critic.save,
            &mut self.output.rrd,
        ]
        .into_iter()
        .flatten()
        {
            fix(p);
        }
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
