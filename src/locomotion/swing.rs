//! Swing legs: a smooth path from lift-off to the foothold, tracked in Cartesian space.
//!
//! Horizontal: `p(s) = p₀ + (p₁ − p₀) b(s)` with the minimum-jerk blend
//! `b(s) = 10 s³ − 15 s⁴ + 6 s⁵` (zero velocity and acceleration at both ends). Vertical: the
//! same blend between the end heights plus a bump `h · 64 s³ (1 − s)³` (peak h at s = ½,
//! zero velocity at both ends); across a step (|Δz| > 3 cm) the vertical blend runs over the
//! first half of the swing going up and the second half going down. Tracking: `τ = Jᵀ (K_p (p_d − p) + K_d (v_d − v)) + C(q, q̇)`,
//! the last term MuJoCo's bias forces (gravity, Coriolis) of the leg.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// Swing settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SwingSettings {
    /// Apex height above the straight line between lift-off and touchdown (m).
    pub height: f64,
    /// Cartesian stiffness (N/m).
    pub kp: f64,
    /// Cartesian damping (N·s/m).
    pub kd: f64,
    /// How far below the foothold the path ends (m), so the foot reliably meets the ground
    /// by the scheduled touchdown; a foot still in the air keeps pressing down this far.
    pub touchdown_depth: f64,
    /// How far ahead of the clock the swing path is tracked (s): the Cartesian PD follows a
    /// moving target about `kd / kp` behind it, so a path tracked on the clock lands that
    /// late; led by about that much, the foot reaches the ground on time (the default 0.027 s
    /// is the A1's `kd / kp`, scaled to other robots by `√L` as that ratio is).
    pub lead: f64,
    /// Which foot velocity `v` the damping term `K_d (v_d − v)` compares with the path's.
    pub foot_velocity: FootVelocity,
    /// `c`: under a compensated actuation delay L (`controller.latency_s`) the PD's gains
    /// fall smoothly with L / (c · kd / kp) ([`SwingSettings::under_delay`]); 0 keeps the
    /// gains at any delay.
    pub delay_margin: f64,
}

/// The foot velocity a swing leg's damping acts on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FootVelocity {
    /// The foot's world velocity in the controller's state: the trunk's estimated velocity
    /// plus the leg's motion (the default; today's tables).
    #[default]
    World,
    /// The leg's own motion from the joint encoders, `J q̇`, plus the reference trunk's
    /// motion at the foot, `v_des + ω_des × r`: what a robot measures without its base
    /// velocity estimate. Under white noise on the base velocity (`trot_randomized`) the
    /// world velocity drives lightly damped legs: the go2's running cost 3.11 → 0.068, the
    /// mini_cheetah's 3.87 → 0.34, the A1's 0.119 → 0.106 (seed 0).
    Encoders,
}

impl Default for SwingSettings {
    fn default() -> Self {
        Self {
            height: 0.08,
            kp: 600.0,
            kd: 16.0,
            touchdown_depth: 0.01,
            lead: 0.027,
            foot_velocity: FootVelocity::World,
            delay_margin: 1.5,
        }
    }
}

impl SwingSettings {
    /// The settings of a swing PD whose torques act `latency` (s) late: with
    /// `L₁ = delay_margin · kd / kp` and `r = 1 / (1 + latency / L₁)`, `kp · r²` and
    /// `kd · r` (the PD's crossover, `√(kp/m)` or `kd/m`, falls as `r`, so the phase the
    /// delay costs at crossover, crossover × delay, tends to the full gains' crossover × `L₁`
    /// instead of growing with the delay) and the lead `/ r` (the same fraction of the new `kd / kp`); no delay
    /// keeps them. Chosen on the design seeds 100–109 of `trot_randomized` at 10, 20 and
    /// 30 ms over c ∈ {1, 1.5, 2, 3} (`docs/results/latency_design.md`). An earlier rule
    /// kept full gains up to `0.65 · kd / kp` (17 ms on the A1) and cost 1.8× the
    /// undelayed trot at 10 ms.
    pub fn under_delay(&self, latency: f64) -> Self {
        let l1 = self.delay_margin * self.kd / self.kp;
        // Settings are validated finite; kp = 0 makes L₁ infinite (r = 1, gains kept), and
        // kd = 0 leaves no time constant to scale by.
        if self.delay_margin <= 0.0 || latency <= 0.0 || l1.is_nan() || l1 <= 0.0 {
            return self.clone();
        }
        let r = 1.0 / (1.0 + latency / l1);
        Self {
            kp: self.kp * r * r,
            kd: self.kd * r,
            lead: self.lead / r,
            ..self.clone()
        }
    }
}

/// Height difference between lift-off and touchdown beyond which the swing climbs (or
/// descends) early, as across a step (m); flat ground and small bumps keep one blend.
pub const STEP: f64 = 0.03;

/// A point on a swing path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SwingPoint {
    /// Position (world, m).
    pub position: Vector3<f64>,
    /// Velocity (world, m/s).
    pub velocity: Vector3<f64>,
}

/// The blend `b(s)` and its derivative.
fn blend(s: f64) -> (f64, f64) {
    let s = s.clamp(0.0, 1.0);
    let b = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
    let db = 30.0 * s * s * (1.0 - s) * (1.0 - s);
    (b, db)
}

/// The bump `64 s³ (1 − s)³` and its derivative.
fn bump(s: f64) -> (f64, f64) {
    let s = s.clamp(0.0, 1.0);
    let u = 1.0 - s;
    (
        64.0 * s.powi(3) * u.powi(3),
        64.0 * 3.0 * s * s * u * u * (u - s),
    )
}

/// A point of the path from `start` to `end` at progress `s` ∈ [0, 1] of a swing lasting
/// `duration` s, with apex `height`.
pub fn swing_point(
    start: &Vector3<f64>,
    end: &Vector3<f64>,
    height: f64,
    s: f64,
    duration: f64,
) -> SwingPoint {
    let (b, db) = blend(s);
    let (h, dh) = bump(s);
    let d = end - start;
    // Vertical blend: the horizontal one, except across a step (|Δz| > STEP), where the foot
    // climbs in the first half of the swing (or keeps its height through the first half on
    // the way down), so that it clears the edge before moving over it.
    let (bz, dbz) = if d.z > STEP {
        let (b2, db2) = blend((2.0 * s).min(1.0));
        (b2, if s < 0.5 { 2.0 * db2 } else { 0.0 })
    } else if d.z < -STEP {
        let (b2, db2) = blend((2.0 * s - 1.0).max(0.0));
        (b2, if s > 0.5 { 2.0 * db2 } else { 0.0 })
    } else {
        (b, db)
    };
    let position = Vector3::new(
        start.x + d.x * b,
        start.y + d.y * b,
        start.z + d.z * bz + height * h,
    );
    let ds_dt = 1.0 / duration.max(1e-6);
    let inside = if (0.0..=1.0).contains(&s) { 1.0 } else { 0.0 };
    let velocity = Vector3::new(d.x * db, d.y * db, d.z * dbz + height * dh) * ds_dt * inside;
    SwingPoint { position, velocity }
}

/// Joint torques of a swing leg tracking `target`: `Jᵀ (K_p e + K_d ė) + bias`.
pub fn swing_torques(
    settings: &SwingSettings,
    jacobian: &Matrix3<f64>,
    position: &Vector3<f64>,
    velocity: &Vector3<f64>,
    target: &SwingPoint,
    bias: &Vector3<f64>,
) -> Vector3<f64> {
    let force =
        (target.position - position) * settings.kp + (target.velocity - velocity) * settings.kd;
    jacobian.transpose() * force + bias
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_path_starts_and_ends_at_rest_and_peaks_midway() {
        let a = Vector3::new(0.0, 0.0, 0.02);
        let b = Vector3::new(0.1, 0.02, 0.02);
        let p0 = swing_point(&a, &b, 0.08, 0.0, 0.15);
        let p1 = swing_point(&a, &b, 0.08, 1.0, 0.15);
        let mid = swing_point(&a, &b, 0.08, 0.5, 0.15);
        assert!((p0.position - a).norm() < 1e-12 && p0.velocity.norm() < 1e-12);
        assert!((p1.position - b).norm() < 1e-12 && p1.velocity.norm() < 1e-12);
        assert!((mid.position.z - (0.02 + 0.08)).abs() < 1e-12);
        // The velocity is the path's time derivative.
        let h = 1e-6;
        let fd = (swing_point(&a, &b, 0.08, 0.3 + h, 0.15).position
            - swing_point(&a, &b, 0.08, 0.3 - h, 0.15).position)
            / (2.0 * h * 0.15);
        assert!((fd - swing_point(&a, &b, 0.08, 0.3, 0.15).velocity).norm() < 1e-6);
    }

    #[test]
    fn a_delay_lowers_the_gains_smoothly_and_keeps_the_lead_a_fraction_of_kd_over_kp() {
        let s = SwingSettings::default();
        assert_eq!(s.delay_margin, 1.5);
        let l1 = 1.5 * 16.0 / 600.0;
        assert_eq!(s.under_delay(0.0), s, "no delay, full gains");
        let d = s.under_delay(0.03);
        let r: f64 = 1.0 / (1.0 + 0.03 / l1);
        assert!((d.kp - 600.0 * r * r).abs() < 1e-9 && (d.kd - 16.0 * r).abs() < 1e-12);
        assert!((d.kp - 195.9).abs() < 0.1, "kp {}", d.kp);
        assert!((d.lead / (d.kd / d.kp) - 0.027 / (16.0 / 600.0)).abs() < 1e-12);
        // Crossover (√kp on a unit mass) times the delay grows with the delay but stays
        // below its value at an infinite one, √600 · L₁.
        let phase = |l: f64| s.under_delay(l).kp.sqrt() * l;
        assert!(phase(0.01) < phase(0.03) && phase(0.03) < 600f64.sqrt() * l1);
        let ten = s.under_delay(0.01);
        assert!(ten.kp < 0.8 * 600.0, "10 ms already lowers kp: {}", ten.kp);
        let off = SwingSettings {
            delay_margin: 0.0,
            ..s.clone()
        };
        assert_eq!(off.under_delay(0.03), off);
    }

    #[test]
    fn tracking_pulls_toward_the_target() {
        let s = SwingSettings::default();
        let target = SwingPoint {
            position: Vector3::new(0.0, 0.0, 0.1),
            velocity: Vector3::zeros(),
        };
        let tau = swing_torques(
            &s,
            &Matrix3::identity(),
            &Vector3::zeros(),
            &Vector3::zeros(),
            &target,
            &Vector3::zeros(),
        );
        assert!((tau - Vector3::new(0.0, 0.0, 0.1 * s.kp)).norm() < 1e-12);
    }
}
