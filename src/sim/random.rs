//! Seeded randomness: one ChaCha8 stream per purpose, all from the scenario's `seed`, so a
//! seed gives the same draws on every platform and turning one source on does not shift
//! the draws of another. What was drawn is reported in the summary.

use nalgebra::Vector3;
use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::model::srb::{State, NX};
use crate::plant::RobotState;
use crate::scenario::randomize::{ObservationNoise, Randomize};
use crate::scenario::{CommandPoint, Push};

/// The streams, one per purpose.
#[derive(Clone, Copy, Debug)]
enum Stream {
    Initial = 1,
    Pushes = 2,
    Commands = 3,
    Observation = 4,
    Sensors = 5,
}

/// A seeded source of uniform and normal numbers.
#[derive(Clone, Debug)]
pub struct Draw(ChaCha8Rng);

impl Draw {
    fn new(seed: u64, stream: Stream) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(stream as u64);
        Self(rng)
    }

    /// The sensors' noise source of a run with `seed`.
    pub fn sensors(seed: u64) -> Self {
        Self::new(seed, Stream::Sensors)
    }

    /// Uniform in [0, 1), 53 random bits.
    pub fn uniform(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in `[lo, hi]`.
    pub fn range(&mut self, [lo, hi]: [f64; 2]) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// Standard normal (Box–Muller; one draw per call).
    pub fn normal(&mut self) -> f64 {
        let u1 = 1.0 - self.uniform(); // (0, 1]
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }

    fn vec3(&mut self, std: &[f64; 3]) -> [f64; 3] {
        std::array::from_fn(|k| std[k] * self.normal())
    }
}

/// The drawn initial-state perturbation.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct InitialOffset {
    /// CoM shift (m).
    pub position: [f64; 3],
    /// Heading change (rad).
    pub yaw: f64,
    /// Added velocity, world (m/s).
    pub velocity: [f64; 3],
    /// Added angular velocity, body (rad/s).
    pub angular_velocity: [f64; 3],
}

/// Everything a run drew from its seed (observation noise aside: it is drawn every step).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Draws {
    /// The seed.
    pub seed: u64,
    /// The initial-state perturbation.
    pub initial: InitialOffset,
    /// The random pushes.
    pub pushes: Vec<Push>,
    /// Per command entry: the `[vx, vy, yaw_rate]` offset added.
    pub command_offsets: Vec<[f64; 3]>,
}

impl Draws {
    /// Draws everything `randomize` asks for from `seed`, for `commands`.
    pub fn new(seed: u64, randomize: &Randomize, commands: &[CommandPoint]) -> Self {
        let mut d = Draw::new(seed, Stream::Initial);
        let i = &randomize.initial;
        let initial = InitialOffset {
            position: d.vec3(&i.position),
            yaw: i.yaw * d.normal(),
            velocity: d.vec3(&i.velocity),
            angular_velocity: d.vec3(&i.angular_velocity),
        };
        let mut d = Draw::new(seed, Stream::Pushes);
        let mut pushes = Vec::new();
        for p in &randomize.pushes {
            for _ in 0..p.count {
                let t = d.range(p.t);
                let duration = d.range(p.duration);
                let magnitude = d.range(p.force);
                let azimuth = d.range(p.azimuth_deg).to_radians();
                pushes.push(Push {
                    t,
                    duration,
                    force: [magnitude * azimuth.cos(), magnitude * azimuth.sin(), 0.0],
                    point: [0.0; 3],
                    scale_with_mass: false,
                });
            }
        }
        let mut d = Draw::new(seed, Stream::Commands);
        let c = &randomize.command;
        let command_offsets = commands
            .iter()
            .map(|_| d.vec3(&[c.vx, c.vy, c.yaw_rate]))
            .collect();
        Self {
            seed,
            initial,
            pushes,
            command_offsets,
        }
    }

    /// The commands with their offsets added.
    pub fn jittered(&self, commands: &[CommandPoint]) -> Vec<CommandPoint> {
        commands
            .iter()
            .zip(&self.command_offsets)
            .map(|(c, o)| CommandPoint {
                vx: c.vx + o[0],
                vy: c.vy + o[1],
                yaw_rate: c.yaw_rate + o[2],
                ..c.clone()
            })
            .collect()
    }

    /// Whether anything was drawn that changes the run.
    pub fn is_nominal(&self) -> bool {
        self.initial == InitialOffset::default()
            && self.pushes.is_empty()
            && self.command_offsets.iter().all(|o| *o == [0.0; 3])
    }

    /// The perturbation as vectors: position, yaw, velocity, angular velocity.
    pub fn initial_vectors(&self) -> (Vector3<f64>, f64, Vector3<f64>, Vector3<f64>) {
        let i = &self.initial;
        (
            i.position.into(),
            i.yaw,
            i.velocity.into(),
            i.angular_velocity.into(),
        )
    }
}

/// Noise on the state the controller sees, drawn every physics step.
#[derive(Clone, Debug)]
pub struct Observer {
    std: [f64; NX],
    draw: Option<Draw>,
}

impl Observer {
    /// An observer with the noise of `noise` from `seed` (exact when all are zero).
    pub fn new(seed: u64, noise: &ObservationNoise) -> Self {
        Self {
            std: noise.all(),
            draw: noise.is_on().then(|| Draw::new(seed, Stream::Observation)),
        }
    }

    /// The noise to add to `[p, Θ, v, ω]` this step (zero when off).
    pub fn noise(&mut self) -> Option<State> {
        let draw = self.draw.as_mut()?;
        Some(State::from_fn(|k, _| self.std[k] * draw.normal()))
    }
}

/// `truth` with `noise` added to the SRB part of the state (CoM position and velocity —
/// the trunk's with them —, Euler angles, body angular velocity); the feet and joints stay
/// exact.
pub fn observed(truth: &RobotState, noise: &State) -> RobotState {
    let mut s = truth.clone();
    for k in 0..3 {
        s.com_position[k] += noise[k];
        s.trunk_position[k] += noise[k];
        s.trunk_velocity[k] += noise[6 + k];
        s.euler[k] += noise[3 + k];
        s.com_velocity[k] += noise[6 + k];
        s.omega_body[k] += noise[9 + k];
    }
    s.rotation = crate::model::rotation::rotation_zyx(&s.euler);
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::randomize::RandomPushes;

    #[test]
    fn the_same_seed_draws_the_same_values_and_others_differ() {
        let mut r = Randomize::default();
        r.initial.position = [0.02, 0.02, 0.0];
        r.pushes.push(RandomPushes {
            count: 2,
            t: [1.0, 2.0],
            duration: [0.1, 0.3],
            force: [10.0, 20.0],
            azimuth_deg: [0.0, 360.0],
            scale_with_mass: false,
        });
        let a = Draws::new(7, &r, &[]);
        assert_eq!(a, Draws::new(7, &r, &[]));
        assert_ne!(a, Draws::new(8, &r, &[]));
        assert_eq!(a.initial.position[2], 0.0, "zero std draws zero");
        assert_eq!(a.pushes.len(), 2);
        for p in &a.pushes {
            assert!((1.0..=2.0).contains(&p.t) && (0.1..=0.3).contains(&p.duration));
            let f = (p.force[0].powi(2) + p.force[1].powi(2)).sqrt();
            assert!((10.0..=20.0).contains(&f), "{f}");
        }
        // Turning a push source on does not shift the initial draw (separate streams).
        let mut r2 = r.clone();
        r2.pushes.clear();
        assert_eq!(Draws::new(7, &r2, &[]).initial, a.initial);
    }

    #[test]
    fn normals_have_unit_variance_and_uniforms_fill_the_interval() {
        let mut d = Draw::new(1, Stream::Initial);
        let n = 20_000;
        let xs: Vec<f64> = (0..n).map(|_| d.normal()).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        assert!(mean.abs() < 0.03, "{mean}");
        assert!((var - 1.0).abs() < 0.04, "{var}");
        let us: Vec<f64> = (0..n).map(|_| d.uniform()).collect();
        assert!(us.iter().all(|u| (0.0..1.0).contains(u)));
        assert!(us.iter().any(|u| *u < 0.01) && us.iter().any(|u| *u > 0.99));
    }

    #[test]
    fn the_stream_is_fixed_across_builds_and_platforms() {
        // ChaCha8 from seed 42, stream 1: the first uniform and normal, pinned so a change
        // of RNG, stream or conversion shows up (a seed must mean the same run everywhere).
        let mut d = Draw::new(42, Stream::Initial);
        assert_eq!(d.uniform(), 0.7167916525047883);
        assert_eq!(d.normal(), -0.6006557977385881);
    }
}
