//! The termination check: when a run counts as fallen.

use crate::plant::RobotState;
use crate::scenario::Termination;
use crate::telemetry::Event;

/// Checks the trunk against the scenario's fall limits.
#[derive(Clone, Copy, Debug)]
pub struct FallCheck {
    min_height: f64,
    max_tilt: f64,
}

impl FallCheck {
    /// The check for `limits`.
    pub fn new(limits: &Termination) -> Self {
        Self {
            min_height: limits.min_height,
            max_tilt: limits.max_tilt_deg.to_radians(),
        }
    }

    /// A fall event when the CoM is below the minimum height or roll or pitch beyond the
    /// tilt limit at time `t`.
    pub fn check(&self, t: f64, state: &RobotState) -> Option<Event> {
        let (roll, pitch) = (state.euler.x, state.euler.y);
        let height = state.com_position.z;
        (height < self.min_height || roll.abs() > self.max_tilt || pitch.abs() > self.max_tilt)
            .then_some(Event::Fell {
                time: t,
                height,
                roll,
                pitch,
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn low_or_tilted_trunks_have_fallen() {
        let check = FallCheck::new(&Termination {
            min_height: 0.12,
            max_tilt_deg: 45.0,
        });
        let mut s = RobotState::default();
        s.com_position.z = 0.25;
        assert_eq!(check.check(0.0, &s), None);
        s.euler.y = 46f64.to_radians();
        assert!(matches!(check.check(1.0, &s), Some(Event::Fell { time, .. }) if time == 1.0));
        s.euler.y = 0.0;
        s.com_position.z = 0.11;
        assert!(check.check(1.0, &s).is_some());
    }
}
