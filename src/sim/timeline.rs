//! The command timeline: which velocity command is in force at a time, and when it changes.

use crate::locomotion::reference::Command;
use crate::scenario::CommandPoint;
use crate::telemetry::Event;

/// Walks a scenario's command timeline (sorted by `t`); before the first entry, and for an
/// entry without a height, the robot holds `rest` (zero velocity, the starting height).
#[derive(Clone, Debug)]
pub struct CommandTimeline {
    points: Vec<CommandPoint>,
    rest: Command,
    current: Option<usize>,
}

impl CommandTimeline {
    /// A timeline over `points` with the resting command `rest`.
    pub fn new(points: Vec<CommandPoint>, rest: Command) -> Self {
        Self {
            points,
            rest,
            current: None,
        }
    }

    /// The gait the command in force at the last [`CommandTimeline::at`] asks for, if any.
    pub fn gait(&self) -> Option<&str> {
        self.current.and_then(|i| self.points[i].gait.as_deref())
    }

    /// The command in force at `t`, and an event when it differs from the last call's.
    pub fn at(&mut self, t: f64) -> (Command, Option<Event>) {
        let index = self.points.iter().rposition(|c| c.t <= t + 1e-12);
        let command = match index.map(|i| &self.points[i]) {
            Some(c) => Command {
                vx: c.vx,
                vy: c.vy,
                yaw_rate: c.yaw_rate,
                height: c.height.unwrap_or(self.rest.height),
            },
            None => self.rest,
        };
        let event = (index != self.current).then_some(Event::Command {
            vx: command.vx,
            vy: command.vy,
            yaw_rate: command.yaw_rate,
            height: command.height,
        });
        self.current = index;
        (command, event)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(t: f64, vx: f64, height: Option<f64>) -> CommandPoint {
        CommandPoint {
            t,
            vx,
            vy: 0.0,
            yaw_rate: 0.0,
            height,
            gait: None,
        }
    }

    #[test]
    fn commands_take_over_at_their_time_and_report_once() {
        let rest = Command {
            vx: 0.0,
            vy: 0.0,
            yaw_rate: 0.0,
            height: 0.27,
        };
        let mut tl = CommandTimeline::new(
            vec![point(1.0, 0.5, None), point(2.0, 1.0, Some(0.3))],
            rest,
        );
        let (c, e) = tl.at(0.5);
        assert_eq!((c.vx, e), (0.0, None));
        let (c, e) = tl.at(1.0);
        assert_eq!((c.vx, c.height), (0.5, 0.27));
        assert!(matches!(e, Some(Event::Command { vx, .. }) if vx == 0.5));
        assert_eq!(tl.at(1.5).1, None);
        let (c, e) = tl.at(2.0);
        assert_eq!((c.vx, c.height), (1.0, 0.3));
        assert!(e.is_some());
    }
}
