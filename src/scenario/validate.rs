//! Range checks: every value a type does not constrain, named by its key path with the
//! allowed range.

use super::{PlantKind, Scenario, ScenarioError};
use crate::locomotion::gait::BUILT_IN;
use crate::range::RangeError;

/// `v ≥ 0` and finite (NaN fails).
fn non_negative(v: f64) -> bool {
    v.is_finite() && v >= 0.0
}

/// `v > 0` and finite (NaN fails).
fn positive(v: f64) -> bool {
    v.is_finite() && v > 0.0
}

impl Scenario {
    fn range(&self, field: &str, value: impl ToString, range: &str) -> ScenarioError {
        self.out_of_range(RangeError::new(field, range, value))
    }

    fn out_of_range(&self, error: RangeError) -> ScenarioError {
        ScenarioError::Range {
            path: self.source.clone(),
            error,
        }
    }

    /// Checks every range the types do not.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        super::keys::check(self).map_err(|e| self.out_of_range(e))?;
        self.controller.mpc.validate().map_err(|e| match e {
            crate::control::mpc::MpcError::Setting(e) => self.out_of_range(e.under("controller")),
            other => ScenarioError::Invalid {
                path: self.source.clone(),
                field: "controller".into(),
                message: other.to_string(),
            },
        })?;
        self.mismatch
            .check()
            .map_err(|e| self.out_of_range(e.under("mismatch")))?;
        self.estimator
            .check()
            .map_err(|e| self.out_of_range(e.under("estimator")))?;
        if self.plant.kind == PlantKind::RigidBody
            && self.estimator.kind == crate::estimator::EstimatorKind::Kf
        {
            return Err(ScenarioError::Invalid {
                path: self.source.clone(),
                field: "estimator.kind".into(),
                message: "the kf estimator reads the MuJoCo plant's sensors; the rigid-body plant has none (use plant.kind = \"mujoco\" or estimator.kind = \"ground_truth\")".into(),
            });
        }
        self.randomize
            .check()
            .map_err(|e| self.out_of_range(e.under("randomize")))?;
        if self.plant.kind == PlantKind::RigidBody && !self.terrain.is_flat() {
            return Err(ScenarioError::Invalid {
                path: self.source.clone(),
                field: "terrain.kind".into(),
                message: "the rigid-body plant has flat ground only; uneven terrain needs plant.kind = \"mujoco\"".into(),
            });
        }
        self.controller
            .critic
            .check()
            .map_err(|e| self.out_of_range(e.under("controller")))?;
        self.gait.resolve().map_err(|e| ScenarioError::Invalid {
            path: self.source.clone(),
            field: "gait".into(),
            message: e.to_string(),
        })?;
        // A period shorter than two physics steps cannot be stepped through.
        if let Ok(g) = self.gait.resolve() {
            if !(g.period >= 0.05 && g.period <= 10.0) {
                return Err(self.range("gait.period", g.period, "[0.05, 10] s"));
            }
        }
        self.check_commands()?;
        self.check_pushes()
    }

    /// The command timeline's values and order.
    fn check_commands(&self) -> Result<(), ScenarioError> {
        for (i, c) in self.commands.iter().enumerate() {
            let field = |name: &str| format!("commands[{i}].{name}");
            if !(non_negative(c.t) && c.t <= 3600.0) {
                return Err(self.range(&field("t"), c.t, "[0, 3600] s"));
            }
            for (name, v, limit, unit) in [
                ("vx", c.vx, 5.0, "m/s"),
                ("vy", c.vy, 5.0, "m/s"),
                ("yaw_rate", c.yaw_rate, 5.0, "rad/s"),
            ] {
                if !(v.is_finite() && v.abs() <= limit) {
                    return Err(self.range(
                        &field(name),
                        v,
                        &format!("[-{limit}, {limit}] {unit}"),
                    ));
                }
            }
            if let Some(h) = c.height {
                if !(0.1..=0.4).contains(&h) {
                    return Err(self.range(&field("height"), h, "[0.1, 0.4] m"));
                }
            }
            if let Some(name) = &c.gait {
                if !BUILT_IN.contains(&name.as_str()) {
                    return Err(self.range(
                        &field("gait"),
                        format!("{name:?}"),
                        "one of stand, trot, pace, bound, walk, pronk",
                    ));
                }
            }
            if i > 0 && c.t < self.commands[i - 1].t {
                return Err(self.range(&field("t"), c.t, "sorted by time"));
            }
        }
        Ok(())
    }

    /// The pushes' times, forces and points.
    fn check_pushes(&self) -> Result<(), ScenarioError> {
        for (i, p) in self.pushes.iter().enumerate() {
            if !(non_negative(p.t) && positive(p.duration)) {
                return Err(self.range(
                    &format!("pushes[{i}]"),
                    format!("t = {}, duration = {}", p.t, p.duration),
                    "t >= 0, duration > 0",
                ));
            }
            if !p.force.iter().all(|f| f.is_finite() && f.abs() <= 1e4) {
                return Err(self.range(
                    &format!("pushes[{i}].force"),
                    format!("{:?}", p.force),
                    "each finite, within ±10000 N",
                ));
            }
            if !p.point.iter().all(|x| x.is_finite() && x.abs() <= 1.0) {
                return Err(self.range(
                    &format!("pushes[{i}].point"),
                    format!("{:?}", p.point),
                    "each finite, within ±1 m",
                ));
            }
        }
        Ok(())
    }
}
