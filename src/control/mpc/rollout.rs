//! Open-loop rollouts of the SRB model and the static force split.

use super::*;
use crate::model::legs;

/// Forces that split `m g` equally among the stance feet.
pub fn static_forces(contacts: &[bool; NLEGS], weight: f64) -> Forces {
    let n = contacts.iter().filter(|c| **c).count();
    let mut u = Forces::zeros();
    if n > 0 {
        for leg in 0..NLEGS {
            if contacts[leg] {
                u[legs::normal(leg)] = weight / n as f64;
            }
        }
    }
    u
}

/// Rolls `Φ` forward from `x0` under `forces`.
pub fn rollout(
    model: &SrbModel,
    delta: f64,
    x0: &State,
    levers: &[Levers],
    forces: &[Forces],
) -> Vec<State> {
    let mut states = Vec::with_capacity(forces.len());
    rollout_into(model, delta, x0, levers, forces, &mut states);
    states
}

/// [`rollout`] into a reused vector.
pub fn rollout_into(
    model: &SrbModel,
    delta: f64,
    x0: &State,
    levers: &[Levers],
    forces: &[Forces],
    states: &mut Vec<State>,
) {
    let mut x = *x0;
    states.clear();
    states.extend(forces.iter().zip(levers).map(|(u, l)| {
        x = model.step_euler(delta, &x, l, u);
        x
    }));
}
