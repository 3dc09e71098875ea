//! What a simulation reports to its sink besides events: the robot's pose at the sink's
//! frame rate, and a record of every planner tick.

use super::roles::{Control, Reporting};
use super::simulation::Simulation;
use crate::plant::{Plant, RobotState};
use crate::telemetry::{FrameRecord, SwingInfo, TickRecord, SWING_SAMPLES};

impl Simulation<'_> {
    /// The robot's pose for the sinks, at their frame rate.
    pub(super) fn telemetry_frame(&mut self, t: f64) {
        if let Some(period) = self.report.frame_period {
            if t >= self.report.next_frame - 1e-9 {
                let bodies = self.plant.body_poses();
                self.report.sink.frame(&FrameRecord {
                    time: t,
                    bodies: &bodies,
                });
                self.report.next_frame += period;
            }
        }
    }
}

impl Reporting<'_> {
    /// The tick record for the sinks.
    pub(super) fn telemetry_tick(
        &mut self,
        control: &Control,
        t: f64,
        state: &RobotState,
        estimate: &RobotState,
        stance: &[bool; 4],
        torques: &crate::plant::JointTorques,
    ) {
        if !control.has_tick {
            return;
        }
        let tick = &control.tick;
        let progress = control.legs.swing_progress(t);
        let swing: [SwingInfo; 4] = std::array::from_fn(|leg| SwingInfo {
            liftoff: tick.legs.liftoff[leg],
            touchdown: tick.legs.touchdown[leg],
            progress: progress[leg],
            path: control.legs.swing_path(leg, &tick.legs, t, SWING_SAMPLES),
        });
        self.sink.tick(&TickRecord {
            time: t,
            state,
            estimate,
            x_des: &tick.x_des_now,
            x_des_horizon: &tick.x_des,
            plan: &tick.plan,
            stance: *stance,
            footholds: &tick.legs.touchdown,
            running_cost: tick.running_cost,
            accumulated_cost: self.metrics.accumulated_cost(),
            torques,
            swing: &swing,
            critic: control.planner.critic(),
            sample: tick.sample.as_ref(),
        });
    }
}
