//! The force planner's tick, every δ of a [`Simulation`]: command timeline → reference →
//! contact schedule and levers → sample → plan → metrics.

use super::simulation::{RunError, Simulation};
use crate::control::mpc::{MpcInput, Outcome};
use crate::control::Sample;
use crate::locomotion::gait::Gait;
use crate::locomotion::planner::Desired;
use crate::locomotion::reference::Command;
use crate::model::srb::State;
use crate::plant::RobotState;
use crate::telemetry::Event;

impl Simulation<'_> {
    /// The command timeline at `t`: its command (kept for [`Simulation::command`]), and any
    /// change reported (and a gait change made).
    pub(super) fn follow_commands(&mut self, t: f64) -> Result<Command, RunError> {
        let (target, changed) = self.commands.at(t);
        if let Some(e) = changed {
            self.sink.event(t, &e);
            if let Some(name) = self.commands.gait() {
                let at = self.legs.change_gait(t, Gait::built_in(name)?);
                let name = name.to_string();
                self.sink.event(t, &Event::Gait { name, at });
            }
        }
        self.target = target;
        Ok(target)
    }

    /// The force planner's tick: command timeline → reference → contact schedule and
    /// levers → plan → learn → metrics. `state` is what the controller sees at `t`, `ahead`
    /// the robot it predicts for when the command acts (`state` itself without a delay).
    pub(super) fn planner_tick(
        &mut self,
        t: f64,
        state: &RobotState,
        ahead: &RobotState,
        truth: &RobotState,
    ) -> Result<(), RunError> {
        let target = self.follow_commands(t)?;
        let x = state.srb_state();
        let x_des_now = self.reference.current();
        // `forces` holds a planned command once a tick has completed.
        let commanded = self.has_tick;
        self.has_tick = false;
        let tick = &mut self.tick;
        self.reference
            .horizon_into(self.delta, self.horizon, &mut tick.x_des);
        let desired = Desired {
            now: &x_des_now,
            horizon: &tick.x_des,
        };
        tick.legs = self.legs.horizon(
            ahead,
            &desired,
            &tick.legs,
            t,
            self.delta,
            &mut self.contacts,
            &mut self.levers,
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
                levers: &self.levers,
                contacts: &self.contacts,
            },
            &mut tick.plan,
        )?;
        self.forces = tick.plan.forces[0];
        let true_cost = self.score(t, truth, &x_des_now, &target);
        self.reference.advance(&target, &x, self.delta);
        let tick = &mut self.tick;
        tick.time = t;
        tick.x_des_now = x_des_now;
        tick.running_cost = true_cost;
        tick.sample = sample;
        self.has_tick = true;
        Ok(())
    }

    /// The metrics of the tick just planned: the exact state scored with the force applied
    /// from it (returned), its tracking of `target`, and a solver fallback reported.
    fn score(&mut self, t: f64, truth: &RobotState, x_des_now: &State, target: &Command) -> f64 {
        let plan = &self.tick.plan;
        let x_true = truth.srb_state();
        let true_cost = self.planner.cost().eval(&x_true, x_des_now, &self.forces);
        self.metrics.tick(
            &x_true,
            x_des_now,
            true_cost,
            plan.solve_time,
            plan.qp_iterations,
        );
        self.metrics.track(t, &x_true, target);
        if matches!(
            plan.outcome,
            Outcome::FallbackShifted | Outcome::FallbackStatic
        ) {
            self.sink.event(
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
