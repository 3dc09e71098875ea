//! The feet's contact state the leg stack and the force planner work with: the gait's
//! schedule reconciled with the feet's contact sensors (`FootState::contact`, a threshold on
//! the foot force), as a real robot has to.
//!
//! Per leg, every physics step:
//!
//! ```text
//! scheduled stance                                  → Stance (carries force, on the ground
//!                                                     or not yet)
//! scheduled swing, past half of it, sensor on       → Early  (carries force from now to the
//!                                                     next scheduled lift-off)
//! scheduled swing otherwise                         → Swing
//! ```
//!
//! A touchdown is latched: once a foot has touched, it stays a stance foot until the schedule
//! lifts it, so a foot that skids or bounces for a step is not dropped from the plan. A foot
//! scheduled in stance that has not touched yet (late) carries its planned force too: `−Jᵀ f`
//! on a leg in the air drives the foot down, and the plan keeps the support it counts on.
//! Holding a late foot's force back until its sensor fired (the first version, which kept it
//! reaching down on its swing path instead) lost that support exactly when a push made the
//! steps land late: on design seeds 100–109 of `trot_randomized` with the swing feed-forward
//! and lead, a 300 N forward push at four phases was survived in 3 of 40 runs against 27 of
//! 40 now, a 200 N sideways one in 24 against 40, at the same flat cost (0.100 and 0.106).
//! With [`ContactSource::Schedule`] the schedule alone decides (the gait clock).

use serde::{Deserialize, Serialize};

use crate::model::srb::NLEGS;

/// Where the planner's contact state comes from (`gait.contact`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactSource {
    /// The feet's contact sensors, reconciled with the schedule (the default, with the
    /// swing legs' feed-forward and lead: `docs/results/contact.md`, `push_phase.md`).
    #[default]
    Measured,
    /// The gait schedule alone (the gait clock; the default until the swing's lead and
    /// feed-forward made feet land on time).
    Schedule,
}

/// What one leg does now.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LegContact {
    /// Scheduled in stance (on the ground or not yet).
    Stance,
    /// Scheduled in swing, already on the ground (landed early).
    Early,
    /// In swing.
    Swing,
}

impl LegContact {
    /// Whether the foot carries force (stance or early).
    pub fn bears_load(self) -> bool {
        matches!(self, LegContact::Stance | LegContact::Early)
    }
}

/// A swing foot whose sensor fires past this fraction of its swing has landed early; before
/// it, the foot is taken to be still leaving the ground.
pub const EARLY_TOUCHDOWN_PROGRESS: f64 = 0.5;

/// The per-leg touchdown latch.
#[derive(Clone, Debug)]
pub struct ContactTracker {
    source: ContactSource,
    /// Whether the foot has touched since its last scheduled lift-off.
    touched: [bool; NLEGS],
    /// The schedule at the last update.
    scheduled: [bool; NLEGS],
    legs: [LegContact; NLEGS],
}

impl ContactTracker {
    /// A tracker for a robot standing on all four feet.
    pub fn new(source: ContactSource) -> Self {
        Self {
            source,
            touched: [true; NLEGS],
            scheduled: [true; NLEGS],
            legs: [LegContact::Stance; NLEGS],
        }
    }

    /// Updates from the schedule now (`scheduled`, and each swinging leg's progress through
    /// its swing) and the feet's sensors (`sensed`); returns each leg's state. Calling it
    /// again with the same inputs changes nothing.
    pub fn update(
        &mut self,
        scheduled: [bool; NLEGS],
        progress: [Option<f64>; NLEGS],
        sensed: [bool; NLEGS],
    ) -> [LegContact; NLEGS] {
        for leg in 0..NLEGS {
            if self.scheduled[leg] && !scheduled[leg] {
                self.touched[leg] = false;
            }
            self.scheduled[leg] = scheduled[leg];
            let landing = progress[leg].is_some_and(|s| s >= EARLY_TOUCHDOWN_PROGRESS);
            if sensed[leg] && (scheduled[leg] || landing) {
                self.touched[leg] = true;
            }
            self.legs[leg] = match (self.source, scheduled[leg], self.touched[leg]) {
                (_, true, _) => LegContact::Stance,
                (ContactSource::Schedule, false, _) => LegContact::Swing,
                (ContactSource::Measured, false, true) => LegContact::Early,
                (ContactSource::Measured, false, false) => LegContact::Swing,
            };
        }
        self.legs
    }

    /// Each leg's state at the last update.
    pub fn legs(&self) -> &[LegContact; NLEGS] {
        &self.legs
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const NONE: [Option<f64>; NLEGS] = [None; NLEGS];

    #[test]
    fn a_late_foot_carries_force_and_a_touched_one_stays_down_through_a_bounce() {
        let mut c = ContactTracker::new(ContactSource::Measured);
        // FR lifts off, swings, is scheduled down again but has not touched.
        c.update(
            [false, true, true, true],
            [Some(0.1), None, None, None],
            [true; 4],
        );
        assert_eq!(
            c.legs()[0],
            LegContact::Swing,
            "leaving the ground is not a landing"
        );
        let late = c.update([true; 4], NONE, [false, true, true, true]);
        assert_eq!(late[0], LegContact::Stance);
        assert!(late[0].bears_load());
        c.update([true; 4], NONE, [true; 4]);
        // A bounce does not drop it from the plan.
        let again = c.update([true; 4], NONE, [false, true, true, true]);
        assert_eq!(again[0], LegContact::Stance);
        assert_eq!(c.update([true; 4], NONE, [false, true, true, true]), again);
        // Its next scheduled lift-off ends its stance even with the sensor on.
        let lifted = c.update(
            [false, true, true, true],
            [Some(0.0), None, None, None],
            [true; 4],
        );
        assert_eq!(lifted[0], LegContact::Swing);
    }

    #[test]
    fn an_early_touchdown_bears_load_through_the_next_stance() {
        let mut c = ContactTracker::new(ContactSource::Measured);
        let swing = [false, true, true, true];
        c.update(
            swing,
            [Some(0.3), None, None, None],
            [false, true, true, true],
        );
        let legs = c.update(swing, [Some(0.7), None, None, None], [true; 4]);
        assert_eq!(legs[0], LegContact::Early);
        assert!(legs[0].bears_load());
        assert_eq!(c.update([true; 4], NONE, [true; 4])[0], LegContact::Stance);
        // The next scheduled lift-off ends it.
        assert_eq!(
            c.update(swing, [Some(0.0), None, None, None], [true; 4])[0],
            LegContact::Swing
        );
    }

    #[test]
    fn the_schedule_source_ignores_the_sensors() {
        let mut c = ContactTracker::new(ContactSource::Schedule);
        let legs = c.update(
            [true, false, false, true],
            [None, Some(0.9), Some(0.9), None],
            [false, true, true, false],
        );
        assert_eq!(
            legs,
            [
                LegContact::Stance,
                LegContact::Swing,
                LegContact::Swing,
                LegContact::Stance
            ]
        );
    }
}
