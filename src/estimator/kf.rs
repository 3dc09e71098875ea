//! A linear Kalman filter of the kind legged robots run (MIT Cheetah's, Bledt et al. 2018):
//! state `x = [p, v, f₁…f₄]` — trunk origin position and velocity and the four foot
//! positions, world frame, 18 numbers — with the IMU's acceleration as the input and leg
//! kinematics as the measurements. Orientation is the IMU's.
//!
//! ```text
//! predict   p ← p + v δ + ½ a δ²,  v ← v + a δ,  fᵢ ← fᵢ       a = R a_imu + g
//! measure   fᵢ − p = R rᵢ(q)                                   (foot relative to trunk)
//!           v      = −(ω × R rᵢ + R Jᵢ q̇)                       (a planted foot is still)
//!           fᵢ,z   = h(fᵢ,x, fᵢ,y) + ρ                         (it stands on the ground)
//! ```
//!
//! A foot's trust `tᵢ ∈ [0, 1]` ramps from 0 to 1 over the first `trust_window` of its
//! scheduled stance and back to 0 over the last (the controller knows its own gait), is 0
//! while its force sensor reads no contact, and ramps over `contact_ramp_s` from the
//! sensed touchdown (a late foot still sinks and slides for ~15 ms after its impact); an untrusted foot's measurements and its position's process noise are
//! `1 + (1 − tᵢ) · untrusted_scale` times larger, so a swing foot moves freely and says
//! nothing about the trunk's velocity; a foot of zero trust is not measured at all. The
//! horizontal position is dead reckoning from the start pose; the height is anchored by
//! the planted feet standing on the ground the controller's terrain map gives (`h`, flat:
//! 0; `ρ` the foot radius) — without it, a foot that sinks into a compliant ground at
//! touchdown and climbs out over its stance walks the height estimate down by that depth
//! every step.

use crate::model::legs;
use crate::range::RangeError;
use nalgebra::{Cholesky, SMatrix, SVector, Vector3};
use serde::{Deserialize, Serialize};

/// State size.
pub const NS: usize = 18;
type Mat = SMatrix<f64, NS, NS>;
type Vec18 = SVector<f64, NS>;
const P: usize = 0;
const V: usize = 3;
const F: usize = 6;

/// `[estimator.kf]`: the filter's noise model (standard deviations).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct KfSettings {
    /// Process noise on the trunk position (m/√s).
    pub process_position: f64,
    /// Process noise on the trunk velocity: unmodelled acceleration (m/s²/√s).
    pub process_velocity: f64,
    /// Process noise on a trusted foot's position: slip (m/√s).
    pub process_foot: f64,
    /// Leg kinematics, foot relative to trunk (m).
    pub measurement_position: f64,
    /// Leg kinematics, trunk velocity from a planted foot (m/s).
    pub measurement_velocity: f64,
    /// Leg kinematics, vertical foot position relative to the trunk (m): the foot sinks
    /// into a compliant ground at touchdown and climbs out over its stance.
    pub measurement_position_z: f64,
    /// Leg kinematics, vertical trunk velocity from a planted foot (m/s).
    pub measurement_velocity_z: f64,
    /// A planted foot's height above the terrain map's ground (m).
    pub measurement_ground: f64,
    /// How much less an untrusted foot is believed (the factor at zero trust, minus 1).
    pub untrusted_scale: f64,
    /// Time over which a foot's trust ramps from its sensed touchdown (s).
    pub contact_ramp_s: f64,
    /// Squared Mahalanobis distance of a foot's velocity innovation beyond which it is
    /// down-weighted (0: no gating).
    pub outlier_gate: f64,
    /// Fraction of a stance over which a foot's trust ramps up at its start and down at
    /// its end.
    pub trust_window: f64,
}

impl Default for KfSettings {
    fn default() -> Self {
        Self {
            process_position: 0.02,
            process_velocity: 0.5,
            process_foot: 0.02,
            measurement_position: 0.003,
            measurement_velocity: 0.05,
            measurement_position_z: 0.01,
            measurement_velocity_z: 10.0,
            measurement_ground: 0.005,
            untrusted_scale: 1e3,
            trust_window: 0.2,
            outlier_gate: 11.3,
            contact_ramp_s: 0.04,
        }
    }
}

impl KfSettings {
    /// Checks ranges: the first value out of its range, as a [`RangeError`].
    pub fn check(&self) -> Result<(), RangeError> {
        for (field, v) in [
            ("process_position", self.process_position),
            ("process_velocity", self.process_velocity),
            ("process_foot", self.process_foot),
            ("measurement_position", self.measurement_position),
            ("measurement_velocity", self.measurement_velocity),
            ("measurement_position_z", self.measurement_position_z),
            ("measurement_velocity_z", self.measurement_velocity_z),
            ("measurement_ground", self.measurement_ground),
        ] {
            if !(v.is_finite() && v > 0.0 && v <= 1e3) {
                return Err(RangeError::new(field, "(0, 1000]", v.to_string()));
            }
        }
        for (field, v, range, max) in [
            ("untrusted_scale", self.untrusted_scale, "[0, 1e9]", 1e9),
            ("outlier_gate", self.outlier_gate, "[0, 1e6]", 1e6),
            ("contact_ramp_s", self.contact_ramp_s, "[0, 10] s", 10.0),
            ("trust_window", self.trust_window, "[0, 0.5]", 0.5),
        ] {
            if !(v.is_finite() && (0.0..=max).contains(&v)) {
                return Err(RangeError::new(field, range, v.to_string()));
            }
        }
        Ok(())
    }
}

/// One foot's kinematic measurement: its position relative to the trunk origin and the
/// trunk velocity it implies if planted (both world frame), and its trust.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FootMeasurement {
    /// `R rᵢ(q)` (m).
    pub relative: Vector3<f64>,
    /// `−(ω × R rᵢ + R Jᵢ q̇)` at the foot's lowest point (m/s).
    pub velocity: Vector3<f64>,
    /// `h(fᵢ,x, fᵢ,y) + ρ`: where the foot's centre is when it stands on the ground (m).
    pub ground: f64,
    /// `tᵢ ∈ [0, 1]`.
    pub trust: f64,
}

/// The filter.
#[derive(Clone, Debug)]
pub struct Kf {
    settings: KfSettings,
    x: Vec18,
    p: Mat,
    /// When each foot's sensor last began reading contact (none: no contact).
    contact_since: [Option<f64>; 4],
}

impl Kf {
    /// Starts at trunk position `p0` (known: the odometry's origin), velocity unknown
    /// (zero, ±0.5 m/s), the feet at `p0` plus their `relative` positions.
    pub fn new(settings: KfSettings, p0: Vector3<f64>, relative: &[Vector3<f64>; 4]) -> Self {
        let mut x = Vec18::zeros();
        x.fixed_rows_mut::<3>(P).copy_from(&p0);
        let mut p = Mat::zeros();
        for k in 0..3 {
            p[(V + k, V + k)] = 0.25;
        }
        for (i, r) in relative.iter().enumerate() {
            x.fixed_rows_mut::<3>(F + legs::start(i))
                .copy_from(&(p0 + r));
            for k in 0..3 {
                p[(F + legs::index(i, k), F + legs::index(i, k))] = 1e-6;
            }
        }
        Self {
            settings,
            x,
            p,
            contact_since: [None; 4],
        }
    }

    /// Trunk position (m).
    pub fn position(&self) -> Vector3<f64> {
        self.x.fixed_rows::<3>(P).into()
    }

    /// Trunk velocity (m/s).
    pub fn velocity(&self) -> Vector3<f64> {
        self.x.fixed_rows::<3>(V).into()
    }

    /// Foot `i`'s position (m).
    pub fn foot(&self, i: usize) -> Vector3<f64> {
        self.x.fixed_rows::<3>(F + legs::start(i)).into()
    }

    /// Foot trust at time `t` from each leg's progress through its scheduled stance
    /// (`None`: in swing) and its contact sensor.
    pub fn trust(&mut self, t: f64, stance: &[Option<f64>; 4], contact: &[bool; 4]) -> [f64; 4] {
        let (w, ramp) = (self.settings.trust_window, self.settings.contact_ramp_s);
        let ramped = |x: f64, over: f64| {
            if over > 0.0 {
                (x / over).clamp(0.0, 1.0)
            } else {
                1.0
            }
        };
        std::array::from_fn(|i| {
            if !contact[i] {
                self.contact_since[i] = None;
                return 0.0;
            }
            let since = *self.contact_since[i].get_or_insert(t);
            match stance[i] {
                Some(phase) => ramped(phase.min(1.0 - phase), w).min(ramped(t - since, ramp)),
                None => 0.0,
            }
        })
    }

    /// The time update over `dt` under world acceleration `a` (gravity included), with
    /// the feet's trusts for their process noise.
    pub fn predict(&mut self, a: &Vector3<f64>, dt: f64, trust: &[f64; 4]) {
        let v = self.velocity();
        let p = self.position() + v * dt + a * (0.5 * dt * dt);
        self.x.fixed_rows_mut::<3>(P).copy_from(&p);
        self.x.fixed_rows_mut::<3>(V).copy_from(&(v + a * dt));
        // P ← A P Aᵀ with A = I + dt E, E moving v into p: done by rows then columns.
        for c in 0..NS {
            for k in 0..3 {
                let add = dt * self.p[(V + k, c)];
                self.p[(P + k, c)] += add;
            }
        }
        for r in 0..NS {
            for k in 0..3 {
                let add = dt * self.p[(r, V + k)];
                self.p[(r, P + k)] += add;
            }
        }
        let s = &self.settings;
        for k in 0..3 {
            self.p[(P + k, P + k)] += s.process_position.powi(2) * dt;
            self.p[(V + k, V + k)] += s.process_velocity.powi(2) * dt;
        }
        for (i, t) in trust.iter().enumerate() {
            let q = s.process_foot.powi(2) * dt * (1.0 + (1.0 - t) * s.untrusted_scale);
            for k in 0..3 {
                self.p[(F + legs::index(i, k), F + legs::index(i, k))] += q;
            }
        }
    }

    /// Moves each foot's position by `d` (world): a planted foot's centre as it rolls.
    pub fn roll_feet(&mut self, d: &[Vector3<f64>; 4]) {
        for (i, d) in d.iter().enumerate() {
            let mut f = self.x.fixed_rows_mut::<3>(F + legs::start(i));
            f += d;
        }
    }

    /// The measurement update with every foot's kinematics, one foot at a time.
    pub fn update(&mut self, feet: &[FootMeasurement; 4]) {
        let s = self.settings.clone();
        for (i, m) in feet.iter().enumerate() {
            if m.trust <= 0.0 {
                // A foot in the air says nothing about the trunk.
                continue;
            }
            let scale = 1.0 + (1.0 - m.trust) * s.untrusted_scale;
            let fi = F + legs::start(i);
            // H: rows 0–2 pick fᵢ − p, rows 3–5 pick v, row 6 picks fᵢ,z. P Hᵀ (18 × 7).
            let mut pht = SMatrix::<f64, NS, 7>::zeros();
            for r in 0..NS {
                for k in 0..3 {
                    pht[(r, k)] = self.p[(r, fi + k)] - self.p[(r, P + k)];
                    pht[(r, 3 + k)] = self.p[(r, V + k)];
                }
                pht[(r, 6)] = self.p[(r, fi + 2)];
            }
            let mut hph = SMatrix::<f64, 7, 7>::zeros();
            for c in 0..7 {
                for k in 0..3 {
                    hph[(k, c)] = pht[(fi + k, c)] - pht[(P + k, c)];
                    hph[(3 + k, c)] = pht[(V + k, c)];
                }
                hph[(6, c)] = pht[(fi + 2, c)];
            }
            let hph = (hph + hph.transpose()) * 0.5;
            let predicted_rel = self.foot(i) - self.position();
            let mut innovation = SVector::<f64, 7>::zeros();
            innovation
                .fixed_rows_mut::<3>(0)
                .copy_from(&(m.relative - predicted_rel));
            innovation
                .fixed_rows_mut::<3>(3)
                .copy_from(&(m.velocity - self.velocity()));
            innovation[6] = m.ground - self.foot(i).z;
            let s_of = |velocity_scale: f64| {
                let mut sm = hph;
                let position = [
                    s.measurement_position,
                    s.measurement_position,
                    s.measurement_position_z,
                ];
                let velocity = [
                    s.measurement_velocity,
                    s.measurement_velocity,
                    s.measurement_velocity_z,
                ];
                for k in 0..3 {
                    sm[(k, k)] += position[k].powi(2) * scale;
                    sm[(3 + k, 3 + k)] += velocity[k].powi(2) * scale * velocity_scale;
                }
                sm[(6, 6)] += s.measurement_ground.powi(2) * scale;
                sm
            };
            let mut sm = s_of(1.0);
            // A foot that moves while it should be planted (an impact, a bounce, an early
            // lift-off, a slip) disagrees with the IMU's prediction: beyond the gate its
            // velocity is not believed (the trunk's velocity variance grows meanwhile, so a
            // drifting estimate reopens the gate).
            if s.outlier_gate > 0.0 {
                let nu = innovation.fixed_rows::<3>(3).into_owned();
                let svv = sm.fixed_view::<3, 3>(3, 3).into_owned();
                if let Some(c) = Cholesky::new(svv) {
                    let d2 = nu.dot(&c.solve(&nu));
                    if d2 > s.outlier_gate {
                        sm = s_of(1e12);
                    }
                }
            }
            let Some(chol) = Cholesky::new(sm) else {
                continue;
            };
            // K = P Hᵀ S⁻¹ (S symmetric): Kᵀ = S⁻¹ H P.
            let kt = chol.solve(&pht.transpose());
            self.x += kt.transpose() * innovation;
            self.correct_covariance(&kt, &pht);
        }
    }

    /// `P ← sym(P − K H P)` with `K H P = Ktᵀ (P Hᵀ)ᵀ`, in place: no 18 × 18 temporaries
    /// (each entry's sum in the order of a matrix product, so the numbers are the same).
    fn correct_covariance(&mut self, kt: &SMatrix<f64, 7, NS>, pht: &SMatrix<f64, NS, 7>) {
        for c in 0..NS {
            for r in 0..NS {
                let mut khp = kt[(0, r)] * pht[(c, 0)];
                for k in 1..7 {
                    khp += kt[(k, r)] * pht[(c, k)];
                }
                self.p[(r, c)] -= khp;
            }
        }
        for c in 0..NS {
            for r in c + 1..NS {
                let mean = (self.p[(r, c)] + self.p[(c, r)]) * 0.5;
                self.p[(r, c)] = mean;
                self.p[(c, r)] = mean;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn still(relative: &[Vector3<f64>; 4], trust: f64) -> [FootMeasurement; 4] {
        std::array::from_fn(|i| FootMeasurement {
            relative: relative[i],
            velocity: Vector3::zeros(),
            ground: 0.0,
            trust,
        })
    }

    #[test]
    fn a_robot_at_rest_stays_put_and_learns_it_is_still() {
        let rel = [
            Vector3::new(0.18, -0.13, -0.3),
            Vector3::new(0.18, 0.13, -0.3),
            Vector3::new(-0.18, -0.13, -0.3),
            Vector3::new(-0.18, 0.13, -0.3),
        ];
        let p0 = Vector3::new(1.0, 2.0, 0.3);
        let mut kf = Kf::new(KfSettings::default(), p0, &rel);
        // A wrong initial velocity guess is corrected by the planted feet.
        kf.x[V] = 0.4;
        for _ in 0..500 {
            kf.predict(&Vector3::zeros(), 0.002, &[1.0; 4]);
            kf.update(&still(&rel, 1.0));
        }
        assert!(kf.velocity().norm() < 1e-3, "{}", kf.velocity());
        assert!((kf.position() - p0).norm() < 0.01, "{}", kf.position());
    }

    #[test]
    fn walking_at_constant_speed_is_tracked_from_the_feet() {
        // The trunk moves at 0.5 m/s; the feet stay planted, so their relative position
        // falls behind at that speed and each says v = 0.5 m/s.
        let v = Vector3::new(0.5, 0.0, 0.0);
        let feet0 = [
            Vector3::new(0.18, -0.13, 0.0),
            Vector3::new(0.18, 0.13, 0.0),
            Vector3::new(-0.18, -0.13, 0.0),
            Vector3::new(-0.18, 0.13, 0.0),
        ];
        let p0 = Vector3::new(0.0, 0.0, 0.3);
        let rel0 = feet0.map(|f| f - p0);
        let mut kf = Kf::new(KfSettings::default(), p0, &rel0);
        let dt = 0.002;
        for k in 1..=250 {
            let p = p0 + v * (k as f64 * dt);
            kf.predict(&Vector3::zeros(), dt, &[1.0; 4]);
            let m = std::array::from_fn(|i| FootMeasurement {
                relative: feet0[i] - p,
                velocity: v,
                ground: 0.0,
                trust: 1.0,
            });
            kf.update(&m);
        }
        let p = p0 + v * 0.5;
        assert!((kf.velocity() - v).norm() < 0.01, "{}", kf.velocity());
        assert!((kf.position() - p).norm() < 0.01, "{}", kf.position());
        // An untrusted foot is not believed: a swing foot saying v = 5 m/s changes little.
        let before = kf.velocity();
        let mut m = still(&rel0, 1.0);
        for (i, f) in m.iter_mut().enumerate() {
            f.relative = feet0[i] - p;
            f.velocity = v;
        }
        m[0].velocity = Vector3::new(5.0, 0.0, 0.0);
        m[0].trust = 0.0;
        kf.predict(&Vector3::zeros(), dt, &[0.0, 1.0, 1.0, 1.0]);
        kf.update(&m);
        assert!((kf.velocity() - before).norm() < 0.01, "{}", kf.velocity());
    }

    #[test]
    fn trust_ramps_over_the_stance_and_needs_contact() {
        let mut kf = Kf::new(
            KfSettings::default(),
            Vector3::zeros(),
            &[Vector3::zeros(); 4],
        );
        let stance = [Some(0.05), Some(0.5), Some(0.95), None];
        // Touchdown sensed at t = 1: nothing is trusted yet; 20 ms later half (the 40 ms ramp).
        assert_eq!(kf.trust(1.0, &stance, &[true; 4]), [0.0; 4]);
        let t = kf.trust(1.02, &stance, &[true; 4]);
        assert!(
            (t[0] - 0.25).abs() < 1e-12 && (t[2] - 0.25).abs() < 1e-9,
            "{t:?}"
        );
        assert!((t[1] - 0.5).abs() < 1e-9 && t[3] == 0.0, "{t:?}");
        assert_eq!(kf.trust(1.1, &stance, &[true; 4])[1], 1.0);
        // A scheduled stance foot whose sensor reads no contact is not trusted, and its
        // ramp restarts when it does.
        assert_eq!(kf.trust(1.2, &stance, &[false; 4])[1], 0.0);
        assert_eq!(kf.trust(1.21, &stance, &[true; 4])[1], 0.0);
    }
}
