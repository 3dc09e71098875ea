//! Range checks: every value a type does not constrain, named by its key path with the
//! allowed range.

use super::{Scenario, ScenarioError};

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
        if let Err((field, range, value)) = self.randomize.check() {
            return Err(self.range(&format!("randomize.{field}"), value, range));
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
