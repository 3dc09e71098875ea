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
        // A period shorter than two physics steps cannot be stepped through.
        if let Ok(g) = self.gait.resolve() {
            if !(g.period >= 0.05 && g.period <= 10.0) {
                return Err(self.range("gait.period", g.period, "[0.05, 10] s"));
            }
        }
        if !(non_negative(self.gait.start) && self.gait.start <= 3600.0) {
            return Err(self.range("gait.start", self.gait.start, "[0, 3600] s"));
        }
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
            if i > 0 && c.t < self.commands[i - 1].t {
                return Err(self.range(&field("t"), c.t, "sorted by time"));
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
        if !(non_negative(self.termination.min_height) && self.termination.min_height <= 1.0) {
            return Err(self.range(
                "termination.min_height",
                self.termination.min_height,
                "[0, 1] m",
            ));
        }
        if !(self.termination.max_tilt_deg > 0.0 && self.termination.max_tilt_deg <= 180.0) {
            return Err(self.range(
                "termination.max_tilt_deg",
                self.termination.max_tilt_deg,
                "(0, 180]",
            ));
        }
        let r = &self.reference;
        for (name, v, range, ok) in [
            (
                "max_acceleration",
                r.max_acceleration,
                "(0, 100] m/s²",
                positive(r.max_acceleration) && r.max_acceleration <= 100.0,
            ),
            (
                "max_yaw_acceleration",
                r.max_yaw_acceleration,
                "(0, 100] rad/s²",
                positive(r.max_yaw_acceleration) && r.max_yaw_acceleration <= 100.0,
            ),
            (
                "max_height_rate",
                r.max_height_rate,
                "(0, 10] m/s",
                positive(r.max_height_rate) && r.max_height_rate <= 10.0,
            ),
            (
                "max_lead",
                r.max_lead,
                "(0, 10] m",
                positive(r.max_lead) && r.max_lead <= 10.0,
            ),
            (
                "max_lateral_lead",
                r.max_lateral_lead,
                "(0, 10] m",
                positive(r.max_lateral_lead) && r.max_lateral_lead <= 10.0,
            ),
            (
                "max_yaw_lead",
                r.max_yaw_lead,
                "(0, π] rad",
                positive(r.max_yaw_lead) && r.max_yaw_lead <= std::f64::consts::PI,
            ),
        ] {
            if !ok {
                return Err(self.range(&format!("reference.{name}"), v, range));
            }
        }
        let f = &self.footholds;
        for (name, v, range, ok) in [
            (
                "feedback_gain",
                f.feedback_gain,
                "[0, 2] s",
                non_negative(f.feedback_gain) && f.feedback_gain <= 2.0,
            ),
            (
                "max_reach",
                f.max_reach,
                "(0, 1] m",
                positive(f.max_reach) && f.max_reach <= 1.0,
            ),
            (
                "ground_height",
                f.ground_height,
                "[-1, 1] m",
                f.ground_height.is_finite() && f.ground_height.abs() <= 1.0,
            ),
            (
                "foot_radius",
                f.foot_radius,
                "[0, 0.1] m",
                non_negative(f.foot_radius) && f.foot_radius <= 0.1,
            ),
        ] {
            if !ok {
                return Err(self.range(&format!("footholds.{name}"), v, range));
            }
        }
        let w = &self.swing;
        for (name, v, range, ok) in [
            (
                "height",
                w.height,
                "[0, 0.3] m",
                non_negative(w.height) && w.height <= 0.3,
            ),
            (
                "kp",
                w.kp,
                "[0, 10000] N/m",
                non_negative(w.kp) && w.kp <= 1e4,
            ),
            (
                "kd",
                w.kd,
                "[0, 1000] N s/m",
                non_negative(w.kd) && w.kd <= 1e3,
            ),
            (
                "touchdown_depth",
                w.touchdown_depth,
                "[0, 0.1] m",
                non_negative(w.touchdown_depth) && w.touchdown_depth <= 0.1,
            ),
        ] {
            if !ok {
                return Err(self.range(&format!("swing.{name}"), v, range));
            }
        }
        if !(positive(self.output.frame_rate) && self.output.frame_rate <= 1000.0) {
            return Err(self.range("output.frame_rate", self.output.frame_rate, "(0, 1000] Hz"));
        }
        if !(positive(self.plant.rigid_body_friction) && self.plant.rigid_body_friction <= 10.0) {
            return Err(self.range(
                "plant.rigid_body_friction",
                self.plant.rigid_body_friction,
                "(0, 10]",
            ));
        }
        Ok(())
    }
}
