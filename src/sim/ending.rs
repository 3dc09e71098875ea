//! How a simulation ends: the end event and status, and the summary of the run (so far,
//! or final, with the planner and the sink finished).

use super::metrics::{PlannerStats, RunEnd, Status, Summary};
use super::run::abandon;
use super::simulation::{Progress, RunError, Simulation};
use crate::telemetry::Event;

impl Simulation<'_> {
    /// Ends the run with `status`, reporting `event` to the sink.
    pub(super) fn end(&mut self, status: Status, event: Event) -> Progress {
        self.report.sink.event(self.clock.sim_time, &event);
        self.ended = Some((status, Some(event.to_string())));
        Progress::Ended(status)
    }

    /// Ends the run (if it has not ended: status `interrupted` before the scenario's duration,
    /// `completed` at it) and returns its summary; the sink is finished.
    pub fn finish(mut self) -> Result<Summary, RunError> {
        match self.summarise() {
            Ok(summary) => {
                self.report.sink.finish()?;
                Ok(summary)
            }
            Err(e) => Err(abandon(&mut *self.report.sink, e)),
        }
    }

    /// The summary of the run so far: status `running` until it has ended (nothing is
    /// written and the planner is not finished; [`Simulation::finish`] does both).
    pub fn summary(&self) -> Summary {
        let (status, reason) = self.ended.clone().unwrap_or((Status::Running, None));
        self.summary_with(status, reason)
    }

    fn summarise(&mut self) -> Result<Summary, RunError> {
        let (status, reason) = self.ended.take().unwrap_or_else(|| {
            if self.clock.k < self.clock.steps {
                let reason = format!(
                    "finished at {:.3} s, before the scenario's end",
                    self.clock.sim_time
                );
                (Status::Interrupted, Some(reason))
            } else {
                (Status::Completed, None)
            }
        });
        let summary = self.summary_with(status, reason);
        self.control.planner.finish()?;
        self.report.sink.event(
            self.clock.sim_time,
            &Event::End {
                status: summary.status,
                sim_time: summary.sim_time_s,
                accumulated_cost: summary.accumulated_running_cost,
            },
        );
        Ok(summary)
    }

    fn summary_with(&self, status: Status, reason: Option<String>) -> Summary {
        let randomized =
            !self.drivers.draws.is_nominal() || self.scenario.randomize.observation.is_on();
        self.report.metrics.summary(RunEnd {
            status,
            reason,
            sim_time: self.clock.sim_time,
            wall_time: self.report.wall.elapsed().as_secs_f64(),
            planner: PlannerStats {
                fallbacks: self.control.planner.fallbacks(),
                riccati_fallbacks: self.control.planner.riccati_fallbacks(),
                critic: self.control.planner.critic().map(|c| c.into()),
            },
            estimator: self.seen.perception.accuracy().summary(),
            mismatch: self.scenario.mismatch.clone(),
            randomization: randomized.then(|| self.drivers.draws.clone()),
        })
    }
}
