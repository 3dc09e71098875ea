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
        if !(self.duration > 0.0 && self.duration <= 3600.0) {
            return Err(self.range("duration", self.duration, "(0, 3600] s"));
        }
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
        self.terrain.check().map_err(|e| self.out_of_range(e))?;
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
        let (r, f, w) = (&self.reference, &self.footholds, &self.swing);
        // (key, value, low, high, low excluded, the range as printed); high is included.
        let rows: [(&str, f64, f64, f64, bool, &str); 22] = [
            (
                "reference.max_acceleration",
                r.max_acceleration,
                0.0,
                100.0,
                true,
                "(0, 100] m/s²",
            ),
            (
                "reference.max_yaw_acceleration",
                r.max_yaw_acceleration,
                0.0,
                100.0,
                true,
                "(0, 100] rad/s²",
            ),
            (
                "reference.max_height_rate",
                r.max_height_rate,
                0.0,
                10.0,
                true,
                "(0, 10] m/s",
            ),
            (
                "reference.max_lead",
                r.max_lead,
                0.0,
                10.0,
                true,
                "(0, 10] m",
            ),
            (
                "reference.max_lateral_lead",
                r.max_lateral_lead,
                0.0,
                10.0,
                true,
                "(0, 10] m",
            ),
            (
                "reference.max_yaw_lead",
                r.max_yaw_lead,
                0.0,
                std::f64::consts::PI,
                true,
                "(0, π] rad",
            ),
            (
                "reference.max_velocity_lead",
                r.max_velocity_lead,
                0.0,
                100.0,
                true,
                "(0, 100] m/s",
            ),
            (
                "footholds.feedback_gain",
                f.feedback_gain,
                0.0,
                2.0,
                false,
                "[0, 2] s",
            ),
            (
                "footholds.error_gain",
                f.error_gain,
                0.0,
                2.0,
                false,
                "[0, 2] s",
            ),
            (
                "footholds.error_deadband",
                f.error_deadband,
                0.0,
                10.0,
                false,
                "[0, 10] m/s",
            ),
            (
                "footholds.max_reach",
                f.max_reach,
                0.0,
                1.0,
                true,
                "(0, 1] m",
            ),
            (
                "footholds.ground_height",
                f.ground_height,
                -1.0,
                1.0,
                false,
                "[-1, 1] m",
            ),
            (
                "footholds.foot_radius",
                f.foot_radius,
                0.0,
                0.1,
                false,
                "[0, 0.1] m",
            ),
            ("swing.height", w.height, 0.0, 0.3, false, "[0, 0.3] m"),
            ("swing.kp", w.kp, 0.0, 1e4, false, "[0, 10000] N/m"),
            ("swing.kd", w.kd, 0.0, 1e3, false, "[0, 1000] N s/m"),
            (
                "swing.touchdown_depth",
                w.touchdown_depth,
                0.0,
                0.1,
                false,
                "[0, 0.1] m",
            ),
            ("swing.lead", w.lead, 0.0, 0.1, false, "[0, 0.1] s"),
            (
                "swing.delay_margin",
                w.delay_margin,
                0.0,
                10.0,
                false,
                "[0, 10]",
            ),
            (
                "plant.contact_threshold",
                self.plant.contact_threshold,
                0.0,
                1000.0,
                true,
                "(0, 1000] N",
            ),
            (
                "leg_dynamics.friction_velocity",
                self.leg_dynamics.friction_velocity,
                0.0,
                10.0,
                true,
                "(0, 10] rad/s",
            ),
            (
                "leg_dynamics.joint_damping",
                self.leg_dynamics.joint_damping,
                0.0,
                1000.0,
                false,
                "[0, 1000] N m s/rad",
            ),
        ];
        for (key, v, lo, hi, lo_excluded, range) in rows {
            let above = if lo_excluded { v > lo } else { v >= lo };
            if !(v.is_finite() && above && v <= hi) {
                return Err(self.range(key, v, range));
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
