//! `[randomize]`: what `seed` changes. Everything is off (zero) unless a scenario turns it
//! on; the same scenario and seed always draw the same values.
//!
//! ```toml
//! [randomize.initial]            # standard deviations of the start state's perturbation
//! position = [0.02, 0.02, 0.0]   # CoM x, y, z (m)
//! yaw = 0.05                     # heading (rad)
//! velocity = [0.05, 0.05, 0.0]   # CoM velocity, world frame (m/s)
//! angular_velocity = [0.05, 0.05, 0.05]  # body frame (rad/s)
//!
//! [randomize.observation]        # noise on the state the controller sees (std per component)
//! position = [0.002, 0.002, 0.002]       # m
//! euler = [0.005, 0.005, 0.005]          # roll, pitch, yaw (rad)
//! velocity = [0.02, 0.02, 0.02]          # m/s
//! angular_velocity = [0.02, 0.02, 0.02]  # rad/s
//!
//! [randomize.command]            # one offset per command entry (std)
//! vx = 0.05                      # m/s
//! vy = 0.0                       # m/s
//! yaw_rate = 0.0                 # rad/s
//!
//! [[randomize.pushes]]           # pushes drawn uniformly from ranges
//! count = 1
//! t = [4.0, 10.0]                # start (s)
//! duration = [0.2, 0.2]          # s
//! force = [20.0, 50.0]           # magnitude (N)
//! azimuth_deg = [0.0, 360.0]     # direction in the horizontal plane (0 = +x, 90 = +y)
//! ```

use crate::range::RangeError;
use serde::{Deserialize, Serialize};

/// Standard deviations of the initial-state perturbation.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InitialNoise {
    /// CoM position x, y, z (m).
    pub position: [f64; 3],
    /// Heading (rad).
    pub yaw: f64,
    /// CoM velocity, world frame (m/s).
    pub velocity: [f64; 3],
    /// Angular velocity, body frame (rad/s).
    pub angular_velocity: [f64; 3],
}

/// Standard deviations of the noise on the state the controller sees (the plant, the
/// termination check and the metrics use the exact state).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ObservationNoise {
    /// CoM position (m).
    pub position: [f64; 3],
    /// Roll, pitch, yaw (rad).
    pub euler: [f64; 3],
    /// CoM velocity (m/s).
    pub velocity: [f64; 3],
    /// Body angular velocity (rad/s).
    pub angular_velocity: [f64; 3],
}

impl ObservationNoise {
    /// Whether any component is noisy.
    pub fn is_on(&self) -> bool {
        self.all().iter().any(|s| *s > 0.0)
    }

    /// The twelve standard deviations in state order `[p, Θ, v, ω]`.
    pub fn all(&self) -> [f64; 12] {
        let mut s = [0.0; 12];
        s[..3].copy_from_slice(&self.position);
        s[3..6].copy_from_slice(&self.euler);
        s[6..9].copy_from_slice(&self.velocity);
        s[9..].copy_from_slice(&self.angular_velocity);
        s
    }
}

/// Standard deviations of the per-entry command offsets.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CommandJitter {
    /// Forward speed (m/s).
    pub vx: f64,
    /// Lateral speed (m/s).
    pub vy: f64,
    /// Yaw rate (rad/s).
    pub yaw_rate: f64,
}

/// Pushes drawn uniformly from ranges `[low, high]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomPushes {
    /// How many pushes.
    #[serde(default = "one")]
    pub count: usize,
    /// Start time (s).
    pub t: [f64; 2],
    /// Duration (s).
    pub duration: [f64; 2],
    /// Force magnitude (N).
    pub force: [f64; 2],
    /// Direction in the horizontal plane (degrees; 0 = +x, 90 = +y).
    #[serde(default = "full_circle")]
    pub azimuth_deg: [f64; 2],
    /// Whether `force` is written for a robot of the A1's mass and scales with the loaded
    /// robot's mass (as `[[pushes]] scale_with_mass`); default false: newtons as written.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub scale_with_mass: bool,
}

fn one() -> usize {
    1
}

fn full_circle() -> [f64; 2] {
    [0.0, 360.0]
}

/// `[randomize]`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Randomize {
    /// The start state's perturbation.
    pub initial: InitialNoise,
    /// Noise on what the controller sees.
    pub observation: ObservationNoise,
    /// Command offsets.
    pub command: CommandJitter,
    /// Random pushes.
    pub pushes: Vec<RandomPushes>,
}

impl Randomize {
    /// Checks the random pushes' entries (the other keys are declared in `keys/run.rs`): counts
    /// in range, ranges ordered and finite.
    pub fn check(&self) -> Result<(), RangeError> {
        for (k, p) in self.pushes.iter().enumerate() {
            let ordered = |r: &[f64; 2]| r.iter().all(|v| v.is_finite()) && r[0] <= r[1];
            if !(1..=100).contains(&p.count) {
                return Err(RangeError::new(
                    format!("pushes[{k}].count"),
                    "[1, 100]",
                    p.count.to_string(),
                ));
            }
            for (name, r, ok) in [
                ("t", &p.t, p.t[0] >= 0.0),
                ("duration", &p.duration, p.duration[0] > 0.0),
                ("force", &p.force, p.force[0] >= 0.0 && p.force[1] <= 1e4),
                ("azimuth_deg", &p.azimuth_deg, true),
            ] {
                if !(ordered(r) && ok) {
                    return Err(RangeError::new(
                        format!("pushes[{k}].{name}"),
                        "[low, high], finite, low <= high (t >= 0, duration > 0, 0 <= force <= 10000 N)",
                        format!("{r:?}"),
                    ));
                }
            }
        }
        Ok(())
    }
}
