//! Disturbances: pushes on the trunk, switched on and off at their times.

use nalgebra::Vector3;

use crate::plant::Plant;
use crate::scenario::Push;
use crate::telemetry::Event;

/// The pushes of a run and which one acts now.
#[derive(Clone, Debug)]
pub struct Disturbances {
    pushes: Vec<Push>,
    active: Option<usize>,
}

impl Disturbances {
    /// The pushes (they may overlap; the first active one acts).
    pub fn new(pushes: Vec<Push>) -> Self {
        Self {
            pushes,
            active: None,
        }
    }

    /// The push acting at `t`, if any.
    pub fn at(&self, t: f64) -> Option<usize> {
        self.pushes
            .iter()
            .position(|p| t >= p.t - 1e-12 && t < p.t + p.duration - 1e-12)
    }

    /// Sets the plant's external force for time `t`; an event when it changes.
    pub fn apply(&mut self, t: f64, plant: &mut dyn Plant) -> Option<Event> {
        let push = self.at(t);
        if push == self.active {
            return None;
        }
        self.active = push;
        Some(match push {
            Some(i) => {
                let p = &self.pushes[i];
                plant.set_external_force(p.force.into(), p.point.into());
                Event::Push {
                    force: p.force,
                    point: p.point,
                    duration: p.duration,
                }
            }
            None => {
                plant.set_external_force(Vector3::zeros(), Vector3::zeros());
                Event::PushEnds
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_push_acts_on_its_half_open_interval() {
        let d = Disturbances::new(vec![Push {
            t: 1.0,
            duration: 0.2,
            force: [0.0, 50.0, 0.0],
            point: [0.0; 3],
            scale_with_mass: false,
        }]);
        assert_eq!(d.at(0.999), None);
        assert_eq!(d.at(1.0), Some(0));
        assert_eq!(d.at(1.1999), Some(0));
        assert_eq!(d.at(1.2), None);
    }
}
