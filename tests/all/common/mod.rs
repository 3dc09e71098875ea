//! Shared test fixtures: A1-like SRB parameters and a standing pose (no MuJoCo), and
//! helpers that run shipped scenarios.
#![allow(dead_code)]

pub mod run;

use nalgebra::{Matrix3, Vector3};
use quadlab::model::params::SrbParams;
use quadlab::model::srb::{self, Levers, State};

/// SRB parameters close to the A1 model's (as `quadlab inspect` prints them).
pub fn a1_params() -> SrbParams {
    SrbParams {
        mass: 12.453,
        inertia: Matrix3::new(0.1401, 0.0, -0.0093, 0.0, 0.3693, 0.0, -0.0093, 0.0, 0.4042),
        gravity: 9.81,
    }
}

/// Nominal standing height of the CoM (m).
pub const HEIGHT: f64 = 0.26;

/// Feet under the hips, symmetric about the CoM at the origin's (x, y).
pub fn stand_feet() -> [Vector3<f64>; 4] {
    [
        Vector3::new(0.183, -0.132, 0.0),
        Vector3::new(0.183, 0.132, 0.0),
        Vector3::new(-0.183, -0.132, 0.0),
        Vector3::new(-0.183, 0.132, 0.0),
    ]
}

/// The standing state at rest.
pub fn stand_state() -> State {
    srb::state(
        Vector3::new(0.0, 0.0, HEIGHT),
        Vector3::zeros(),
        Vector3::zeros(),
        Vector3::zeros(),
    )
}

/// Levers from the CoM of `x` to `feet`.
pub fn levers(x: &State, feet: &[Vector3<f64>; 4]) -> Levers {
    let p = srb::block(x, srb::P);
    std::array::from_fn(|i| feet[i] - p)
}

/// A trot contact schedule over `n` steps: FR+RL then FL+RR, `half` steps each.
pub fn trot_schedule(n: usize, half: usize) -> Vec<[bool; 4]> {
    (0..n)
        .map(|i| {
            if (i / half).is_multiple_of(2) {
                [true, false, false, true]
            } else {
                [false, true, true, false]
            }
        })
        .collect()
}
