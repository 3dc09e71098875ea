//! Delay compensation: a command reaches the robot `latency` after it is sent, so the
//! controller plans from the state it predicts for that moment — its SRB model rolled
//! forward from the state it sees, under the forces it has sent that have not acted yet:
//!
//! ```text
//! x̂(t + L) = Φ(dt, … Φ(dt, x(t), ϑ, u(t − L)) …, ϑ, u(t − dt)),   L = n dt
//! ```
//!
//! with the levers `ϑ` of the feet now. `controller.latency_s = 0` (the default) plans from
//! the state seen.

use std::collections::VecDeque;

use crate::model::srb::{Forces, Levers, SrbModel, State};

/// The forces in flight and the model that predicts what they do.
#[derive(Clone, Debug)]
pub struct DelayCompensator {
    model: SrbModel,
    dt: f64,
    steps: usize,
    sent: VecDeque<Forces>,
}

impl DelayCompensator {
    /// Compensates `latency` s at the physics step `dt`, predicting with `model`.
    pub fn new(model: SrbModel, latency: f64, dt: f64) -> Self {
        let steps = (latency / dt).round() as usize;
        Self {
            model,
            dt,
            steps,
            sent: VecDeque::with_capacity(steps + 1),
        }
    }

    /// Physics steps compensated.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The latency compensated, a whole number of physics steps (s).
    pub fn latency(&self) -> f64 {
        self.steps as f64 * self.dt
    }

    /// Records the stance forces sent at one physics step.
    pub fn sent(&mut self, forces: &Forces) {
        if self.steps == 0 {
            return;
        }
        self.sent.push_back(*forces);
        if self.sent.len() > self.steps {
            self.sent.pop_front();
        }
    }

    /// The state predicted for when the next command acts, from `x` seen now.
    pub fn predict(&self, x: &State, levers: &Levers) -> State {
        self.sent
            .iter()
            .fold(*x, |x, u| self.model.step_euler(self.dt, &x, levers, u))
    }
}

#[cfg(test)]
mod tests {
    use crate::model::legs;
    use nalgebra::{Matrix3, Vector3};

    use super::*;
    use crate::model::params::SrbParams;
    use crate::model::srb;

    fn model() -> SrbModel {
        SrbModel::new(SrbParams {
            mass: 12.0,
            inertia: Matrix3::from_diagonal(&Vector3::new(0.1, 0.3, 0.35)),
            gravity: 9.81,
        })
        .unwrap()
    }

    #[test]
    fn it_predicts_the_fall_the_forces_in_flight_do_not_stop_and_keeps_only_the_latency() {
        let mut d = DelayCompensator::new(model(), 0.02, 0.002);
        assert_eq!(d.steps(), 10);
        let x = srb::state(
            Vector3::new(0.0, 0.0, 0.25),
            Vector3::zeros(),
            Vector3::new(0.5, 0.0, 0.0),
            Vector3::zeros(),
        );
        let levers = [Vector3::new(0.0, 0.0, -0.25); 4];
        // Twelve steps of no force sent: ten are in flight.
        for _ in 0..12 {
            d.sent(&Forces::zeros());
        }
        let p = d.predict(&x, &levers);
        // Ten explicit Euler steps of free fall: v_z = −g 10 dt, z falls g dt² (0+…+9).
        assert!((p[srb::V + 2] + 9.81 * 0.02).abs() < 1e-12, "{p}");
        assert!((p[2] - (0.25 - 9.81 * 0.002 * 0.002 * 45.0)).abs() < 1e-12);
        assert!((p[0] - 0.5 * 0.02).abs() < 1e-12);
        // Forces that carry the weight keep it level.
        let mut u = Forces::zeros();
        for leg in 0..4 {
            u[legs::normal(leg)] = 12.0 * 9.81 / 4.0;
        }
        for _ in 0..10 {
            d.sent(&u);
        }
        let p = d.predict(&x, &levers);
        assert!(
            p[srb::V + 2].abs() < 1e-12 && (p[2] - 0.25).abs() < 1e-12,
            "{p}"
        );
        // No latency: the state seen.
        let none = DelayCompensator::new(model(), 0.0, 0.002);
        assert_eq!(none.predict(&x, &levers), x);
    }
}
