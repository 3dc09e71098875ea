//! The force planner's tick, every δ of a [`Simulation`](super::Simulation): command
//! timeline → reference → contact schedule and levers → sample → plan → metrics. A stage of
//! the controller's: it reads the clock and what the controller saw, follows the drivers'
//! command timeline and reports to the metrics and the sink.

use super::roles::{Clock, Control, Drivers, Reporting};
use super::simulation::RunError;
use crate::control::mpc::{MpcInput, Outcome};
use crate::control::Sample;
use crate::locomotion::contact::LegContact;
use crate::locomotion::gait::Gait;
use crate::locomotion::planner::Desired;
use crate::locomotion::reference::Command;
use crate::model::srb::State;
use crate::model::srb::NLEGS;
use crate::plant::RobotState;
use crate::telemetry::Event;

/// The robot three ways at a tick: as the controller sees it now, as it predicts it for
/// when the command acts (`seen` itself without a delay), and as it is (for the metrics).
pub(super) struct Robots<'r> {
    pub(super) seen: &'r RobotState,
    pub(super) ahead: &'r RobotState,
    pub(super) truth: &'r RobotState,
}

impl Control {
    /// The command timeline at `t`: its command (kept as the drivers' target), and any
    /// change reported (and a gait change made).
    pub(super) fn follow_commands(
        &mut self,
        drivers: &mut Drivers,
        report: &mut Reporting<'_>,
        t: f64,
    ) -> Result<Command, RunError> {
        let (target, changed) = drivers.commands.at(t);
        if let Some(e) = changed {
            report.sink.event(t, &e);
            if let Some(name) = drivers.commands.gait() {
                let at = self.legs.change_gait(t, Gait::built_in(name)?);
                let name = name.to_string();
                report.sink.event(t, &Event::Gait { name, at });
            }
        }
        drivers.target = target;
        Ok(target)
    }

    /// The force planner's tick: command timeline → reference → contact schedule and
    /// levers → plan → learn → metrics, for the [`Robots`] at `t`; returns the legs' sensed
    /// contact, for the step's leg command.
    pub(super) fn planner_tick(
        &mut self,
        clock: &Clock,
        drivers: &mut Drivers,
        report: &mut Reporting<'_>,
        t: f64,
        robot: Robots<'_>,
    ) -> Result<[LegContact; NLEGS], RunError> {
        let Robots { seen, ahead, truth } = robot;
        let target = self.follow_commands(drivers, report, t)?;
        let x = seen.srb_state();
        let x_des_now = self.reference.current();
        // `forces` holds a planned command once a tick has completed.
        let commanded = self.has_tick;
        self.has_tick = false;
        let tick = &mut self.tick;
        self.reference
            .horizon_into(clock.delta, clock.horizon, &mut tick.x_des);
        let desired = Desired {
            now: &x_des_now,
            horizon: &tick.x_des,
        };
        // The legs sense after the command timeline (a gait change it makes at `t` holds now).
        let sensed = self.legs.sense(ahead, t);
        tick.legs = self.legs.horizon(
            ahead,
            &desired,
            &tick.legs,
            &sensed,
            (t, clock.delta),
            &mut self.schedule,
        );
        // The tick's sample pairs this state with the command that led to it.
        let sample =
            commanded.then(|| Sample::new(self.planner.cost(), &x, &x_des_now, &self.forces));
        if let Some(sample) = &sample {
            self.planner.observe(sample);
        }
        // With a known actuation delay, plan from the state the next command will meet.
        let x0 = ahead.srb_state();
        self.planner.plan(
            &MpcInput {
                x0: &x0,
                x_des: &tick.x_des,
                levers: &self.schedule.levers,
                contacts: &self.schedule.contacts,
            },
            &mut tick.plan,
        )?;
        self.forces = tick.plan.forces[0];
        let true_cost = self.score(report, t, truth, &x_des_now, &target);
        self.reference.advance(&target, &x, clock.delta);
        let tick = &mut self.tick;
        tick.time = t;
        tick.x_des_now = x_des_now;
        tick.running_cost = true_cost;
        tick.sample = sample;
        self.has_tick = true;
        Ok(sensed)
    }

    /// The metrics of the tick just planned: the exact state scored with the force applied
    /// from it (returned), its tracking of `target`, and a solver fallback reported.
    fn score(
        &self,
        report: &mut Reporting<'_>,
        t: f64,
        truth: &RobotState,
        x_des_now: &State,
        target: &Command,
    ) -> f64 {
        let plan = &self.tick.plan;
        let x_true = truth.srb_state();
        let true_cost = self.planner.cost().eval(&x_true, x_des_now, &self.forces);
        report.metrics.tick(
            &x_true,
            x_des_now,
            true_cost,
            plan.solve_time,
            plan.qp_iterations,
        );
        report.metrics.track(t, &x_true, target);
        if matches!(
            plan.outcome,
            Outcome::FallbackShifted | Outcome::FallbackStatic
        ) {
            report.sink.event(
                t,
                &Event::SolverFallback {
                    outcome: plan.outcome,
                    status: plan.status,
                },
            );
        }
        true_cost
    }
}
