//! The scenario keys whose defaults are robot numbers, each with its scale rule
//! ([`crate::model::scale`]): a key the scenario leaves unset takes its default (the A1's
//! value) scaled to the loaded robot; a key it sets keeps the value written.

use std::collections::BTreeSet;

use super::Scenario;
use crate::model::scale::{RobotScale, Rule};

/// One robot-scaled key: its dotted name, its rule and the field it fills.
struct ScaledKey {
    key: &'static str,
    rule: Rule,
    field: fn(&mut Scenario) -> &mut f64,
}

/// Every robot-scaled key (the table in [`crate::model::scale`]'s docs).
const KEYS: &[ScaledKey] = &[
    ScaledKey {
        key: "controller.f_max",
        rule: Rule::Force,
        field: |s| &mut s.controller.mpc.f_max,
    },
    ScaledKey {
        key: "plant.contact_threshold",
        rule: Rule::Force,
        field: |s| &mut s.plant.contact_threshold,
    },
    ScaledKey {
        key: "swing.height",
        rule: Rule::Length,
        field: |s| &mut s.swing.height,
    },
    ScaledKey {
        key: "swing.touchdown_depth",
        rule: Rule::Length,
        field: |s| &mut s.swing.touchdown_depth,
    },
    ScaledKey {
        key: "swing.kp",
        rule: Rule::Stiffness,
        field: |s| &mut s.swing.kp,
    },
    ScaledKey {
        key: "swing.kd",
        rule: Rule::Damping,
        field: |s| &mut s.swing.kd,
    },
    ScaledKey {
        key: "swing.lead",
        rule: Rule::LegTime,
        field: |s| &mut s.swing.lead,
    },
    ScaledKey {
        key: "footholds.max_reach",
        rule: Rule::Length,
        field: |s| &mut s.footholds.max_reach,
    },
    ScaledKey {
        key: "footholds.feedback_gain",
        rule: Rule::FallTime,
        field: |s| &mut s.footholds.feedback_gain,
    },
    ScaledKey {
        key: "footholds.error_gain",
        rule: Rule::FallTime,
        field: |s| &mut s.footholds.error_gain,
    },
    ScaledKey {
        key: "footholds.error_deadband",
        rule: Rule::Speed,
        field: |s| &mut s.footholds.error_deadband,
    },
    ScaledKey {
        key: "footholds.foot_radius",
        rule: Rule::FootRadius,
        field: |s| &mut s.footholds.foot_radius,
    },
    ScaledKey {
        key: "reference.max_lead",
        rule: Rule::Length,
        field: |s| &mut s.reference.max_lead,
    },
    ScaledKey {
        key: "reference.max_lateral_lead",
        rule: Rule::Length,
        field: |s| &mut s.reference.max_lateral_lead,
    },
    ScaledKey {
        key: "leg_dynamics.joint_damping",
        rule: Rule::JointDamping,
        field: |s| &mut s.leg_dynamics.joint_damping,
    },
    ScaledKey {
        key: "leg_dynamics.max_joint_speed",
        rule: Rule::JointSpeed,
        field: |s| &mut s.leg_dynamics.max_joint_speed,
    },
    ScaledKey {
        key: "termination.min_height",
        rule: Rule::Height,
        field: |s| &mut s.termination.min_height,
    },
];

/// The scale rule of the key `path`, if its default is a robot number.
pub(super) fn rule_of(path: &str) -> Option<Rule> {
    KEYS.iter().find(|k| k.key == path).map(|k| k.rule)
}

/// The dotted names of every leaf value in `table` (`controller.f_max`, …; arrays and
/// arrays of tables count as one leaf each).
pub fn keys_of(table: &toml::Table) -> BTreeSet<String> {
    fn walk(prefix: &str, table: &toml::Table, out: &mut BTreeSet<String>) {
        for (k, v) in table {
            let key = if prefix.is_empty() {
                k.clone()
            } else {
                format!("{prefix}.{k}")
            };
            match v {
                toml::Value::Table(t) => walk(&key, t, out),
                _ => {
                    out.insert(key);
                }
            }
        }
    }
    let mut out = BTreeSet::new();
    walk("", table, &mut out);
    out
}

impl Scenario {
    /// This scenario for a robot of `scale` (the A1 being `a1`): every robot-scaled key the
    /// scenario did not set takes its rule's value, and each push (fixed or drawn) marked
    /// `scale_with_mass` has its force multiplied by the mass ratio. On the A1 it is the scenario itself.
    pub fn scaled_to(&self, scale: &RobotScale, a1: &RobotScale) -> Scenario {
        let ratios = scale.ratios(a1);
        let mut out = self.clone();
        for k in KEYS {
            if !self.explicit.contains(k.key) {
                let field = (k.field)(&mut out);
                *field = k.rule.apply(*field, &ratios, scale);
            }
        }
        for push in out.pushes.iter_mut().filter(|p| p.scale_with_mass) {
            push.force = push.force.map(|f| Rule::Force.apply(f, &ratios, scale));
        }
        for push in out
            .randomize
            .pushes
            .iter_mut()
            .filter(|p| p.scale_with_mass)
        {
            push.force = push.force.map(|f| Rule::Force.apply(f, &ratios, scale));
        }
        out
    }

    /// Each robot-scaled key with its rule and its value in this scenario (for `quadlab
    /// inspect`).
    pub fn scaled_values(&self) -> Vec<(&'static str, Rule, f64)> {
        let mut s = self.clone();
        KEYS.iter()
            .map(|k| (k.key, k.rule, *(k.field)(&mut s)))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn scale(mass: f64, leg_length: f64, stand_height: f64) -> RobotScale {
        RobotScale {
            mass,
            leg_length,
            stand_height,
            foot_radius: 0.03,
        }
    }

    #[test]
    fn unset_keys_scale_and_set_keys_stay() {
        let text = "duration = 1.0\n[controller]\nf_max = 120.0\n[[pushes]]\nt = 0.5\nduration = 0.1\nforce = [0.0, 100.0, 0.0]\nscale_with_mass = true\n[[pushes]]\nt = 0.8\nduration = 0.1\nforce = [50.0, 0.0, 0.0]\n";
        let s = Scenario::parse(text, Path::new("t.toml"), &["swing.kp=500".into()]).unwrap();
        let a1 = RobotScale {
            foot_radius: 0.02,
            ..scale(12.0, 0.4, 0.27)
        };
        let big = s.scaled_to(&scale(48.0, 0.8, 0.54), &a1);
        assert_eq!(big.controller.mpc.f_max, 120.0, "set in the file");
        assert_eq!(big.swing.kp, 500.0, "set by an override");
        assert_eq!(big.swing.height, 0.16);
        assert_eq!(big.swing.kd, 16.0 * 4.0 / 2f64.sqrt());
        assert_eq!(big.plant.contact_threshold, 24.0);
        assert_eq!(big.termination.min_height, 0.24);
        assert_eq!(big.footholds.foot_radius, 0.03);
        assert_eq!(
            big.pushes[0].force,
            [0.0, 400.0, 0.0],
            "scaled with the mass"
        );
        assert_eq!(big.pushes[1].force, [50.0, 0.0, 0.0], "newtons as written");
        // On the reference robot nothing moves.
        let same = s.scaled_to(&a1, &a1);
        assert_eq!(same, s);
    }
}
