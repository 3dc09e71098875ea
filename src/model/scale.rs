//! The scale rules: every controller default that is a robot number is the A1's value
//! scaled to the loaded robot, here and nowhere else.
//!
//! The A1 is the reference. For a robot of mass `m`, leg length `l` (hip to knee plus knee
//! to foot centre) and standing CoM height `h` (above the feet's soles, at the start pose),
//! with the A1's `m₀`, `l₀`, `h₀`, the ratios are `M = m/m₀`, `L = l/l₀`, `H = h/h₀`, and
//! dynamic similarity (equal Froude number: forces ∝ m g, lengths ∝ l, times ∝ √(l/g))
//! gives:
//!
//! | key | A1 value | rule |
//! |---|---|---|
//! | `controller.f_max` | 200 N | × M (force) |
//! | `plant.contact_threshold` | 6 N | × M (force) |
//! | `swing.height` | 0.08 m | × L (length) |
//! | `swing.touchdown_depth` | 0.01 m | × L |
//! | `swing.kp` | 600 N/m | × M / L (force / length) |
//! | `swing.kd` | 16 N·s/m | × M / √L (force / speed) |
//! | `swing.lead` | 0.027 s | × √L (time; as `kd / kp`) |
//! | `footholds.max_reach` | 0.4 m | × L |
//! | `footholds.feedback_gain` | 0.16 s | × √H (the capture-point time √(h/g)) |
//! | `footholds.error_gain` | 0 s | × √H |
//! | `footholds.error_deadband` | 0.3 m/s | × √H (a speed: √(g h)) |
//! | `leg_dynamics.joint_damping` | 1 N·m·s/rad | × M·L·√L (torque / angular speed) |
//! | `leg_dynamics.max_joint_speed` | 30 rad/s | × 1/√L (an angular speed of the legs) |
//! | `footholds.foot_radius` | 0.02 m | the model's foot radius |
//! | `reference.max_lead`, `reference.max_lateral_lead` | 0.05 m | × L (the leash) |
//! | `termination.min_height` | 0.12 m | × H |
//! | `[[pushes]] force` with `scale_with_mass = true` | as written | × M |
//! | `quadlab stand`'s joint PD hold | 80 N·m/rad, 3 N·m·s/rad | × M·L, × M·L·√L, about the start pose |
//!
//! The A1's `m₀`, `l₀`, `h₀` are read from the shipped A1 model itself ([`RobotScale::a1`]),
//! so on the A1 every ratio is exactly 1 and every rule returns the A1's value to the bit.
//! A scenario that sets a key keeps its value: the rule only fills what the scenario left
//! unset.

use std::sync::OnceLock;

/// What the scale rules read off a robot model at its start pose.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobotScale {
    /// Total mass (kg).
    pub mass: f64,
    /// Mean leg length: hip (thigh joint) to knee plus knee to foot centre (m).
    pub leg_length: f64,
    /// CoM height above the feet's soles at the start pose (m).
    pub stand_height: f64,
    /// The largest foot radius (m).
    pub foot_radius: f64,
}

static A1: OnceLock<RobotScale> = OnceLock::new();

impl RobotScale {
    /// The reference: the shipped A1's own numbers, measured once per process by `measure`
    /// (the caller loads the shipped A1; see `plant::mujoco::shipped::a1_scale`).
    pub fn a1_with(measure: impl FnOnce() -> RobotScale) -> RobotScale {
        *A1.get_or_init(measure)
    }

    /// The ratios `(M, L, H)` of this robot to `reference`.
    pub fn ratios(&self, reference: &RobotScale) -> Ratios {
        Ratios {
            mass: self.mass / reference.mass,
            length: self.leg_length / reference.leg_length,
            height: self.stand_height / reference.stand_height,
        }
    }
}

/// The ratios of a robot to the A1: mass `M`, leg length `L`, standing height `H`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ratios {
    /// `M = m / m₀`.
    pub mass: f64,
    /// `L = l / l₀`.
    pub length: f64,
    /// `H = h / h₀`.
    pub height: f64,
}

/// How a key's A1 value scales.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rule {
    /// × M.
    Force,
    /// × L.
    Length,
    /// × M / L.
    Stiffness,
    /// × M / √L.
    Damping,
    /// × √H.
    FallTime,
    /// × √H (a speed of the body: √(g h)).
    Speed,
    /// × √L (a time of the legs' motion: `kd / kp` scales so).
    LegTime,
    /// × 1/√L (an angular speed of the legs: the inverse of a leg time).
    JointSpeed,
    /// × M·L·√L (a joint damping: torque ∝ m g l over angular speed ∝ √(g/l)).
    JointDamping,
    /// × M·L (a joint stiffness: torque ∝ m g l per radian).
    JointStiffness,
    /// × H.
    Height,
    /// The model's foot radius.
    FootRadius,
}

impl Rule {
    /// The rule as the scenario docs print it (`× M/√L`); `None` for the model's own value.
    pub fn factor(self) -> Option<&'static str> {
        Some(match self {
            Rule::Force => "× M",
            Rule::Length => "× L",
            Rule::Stiffness => "× M/L",
            Rule::Damping => "× M/√L",
            Rule::FallTime | Rule::Speed => "× √H",
            Rule::LegTime => "× √L",
            Rule::JointSpeed => "× 1/√L",
            Rule::JointDamping => "× M·L·√L",
            Rule::JointStiffness => "× M·L",
            Rule::Height => "× H",
            Rule::FootRadius => return None,
        })
    }

    /// The value for a robot with `ratios` and `scale`, from the A1's `a1_value`.
    pub fn apply(self, a1_value: f64, ratios: &Ratios, scale: &RobotScale) -> f64 {
        // On the A1 every ratio is exactly 1, and `x · 1 / √1 = x` in floating point.
        match self {
            Rule::Force => a1_value * ratios.mass,
            Rule::Length => a1_value * ratios.length,
            Rule::Stiffness => a1_value * ratios.mass / ratios.length,
            Rule::Damping => a1_value * ratios.mass / ratios.length.sqrt(),
            Rule::FallTime => a1_value * ratios.height.sqrt(),
            Rule::Speed => a1_value * ratios.height.sqrt(),
            Rule::LegTime => a1_value * ratios.length.sqrt(),
            Rule::JointSpeed => a1_value / ratios.length.sqrt(),
            Rule::JointDamping => a1_value * ratios.mass * ratios.length * ratios.length.sqrt(),
            Rule::JointStiffness => a1_value * ratios.mass * ratios.length,
            Rule::Height => a1_value * ratios.height,
            Rule::FootRadius => scale.foot_radius,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_reference_robot_gets_its_own_values_to_the_bit() {
        let a1 = RobotScale {
            mass: 12.454,
            leg_length: 0.3999,
            stand_height: 0.2713,
            foot_radius: 0.02,
        };
        let r = a1.ratios(&a1);
        for (rule, value) in [
            (Rule::Force, 150.0),
            (Rule::Length, 0.08),
            (Rule::Stiffness, 600.0),
            (Rule::Damping, 16.0),
            (Rule::FallTime, 0.16),
            (Rule::JointDamping, 1.0),
            (Rule::JointSpeed, 30.0),
            (Rule::JointStiffness, 80.0),
            (Rule::Height, 0.12),
            (Rule::FootRadius, 0.02),
        ] {
            assert_eq!(
                rule.apply(value, &r, &a1).to_bits(),
                value.to_bits(),
                "{rule:?}"
            );
        }
    }

    #[test]
    fn a_robot_twice_as_heavy_and_long_scales_by_froude() {
        let a1 = RobotScale {
            mass: 12.0,
            leg_length: 0.4,
            stand_height: 0.27,
            foot_radius: 0.02,
        };
        let big = RobotScale {
            mass: 24.0,
            leg_length: 0.8,
            stand_height: 0.54,
            foot_radius: 0.03,
        };
        let r = big.ratios(&a1);
        assert_eq!(Rule::Force.apply(150.0, &r, &big), 300.0);
        assert_eq!(Rule::Length.apply(0.08, &r, &big), 0.16);
        assert_eq!(Rule::Stiffness.apply(600.0, &r, &big), 600.0);
        assert!((Rule::Damping.apply(16.0, &r, &big) - 32.0 / 2f64.sqrt()).abs() < 1e-12);
        assert!((Rule::FallTime.apply(0.16, &r, &big) - 0.16 * 2f64.sqrt()).abs() < 1e-12);
        assert_eq!(Rule::Height.apply(0.12, &r, &big), 0.24);
        assert_eq!(Rule::FootRadius.apply(0.02, &r, &big), 0.03);
    }
}
