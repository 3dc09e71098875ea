//! Running a scenario to its end in one call: build, step until the run ends, finish —
//! the sink is finished whatever happens.

use super::build::Parts;
use super::metrics::Summary;
use super::simulation::{RunError, SimOptions, Simulation};
use super::sink_slot::SinkSlot;
use crate::scenario::Scenario;
use crate::telemetry::{Event, Sink};

/// Runs `scenario` to its end, reporting to `sink`; the sink is finished whatever happens
/// (an error is logged to it first).
pub fn run(
    scenario: &Scenario,
    options: &SimOptions,
    sink: &mut dyn Sink,
) -> Result<Summary, RunError> {
    run_with_progress(scenario, options, sink, &mut |_| {})
}

/// [`run`], calling `progress` with the simulation time after every planner tick.
pub fn run_with_progress(
    scenario: &Scenario,
    options: &SimOptions,
    sink: &mut dyn Sink,
    progress: &mut dyn FnMut(f64),
) -> Result<Summary, RunError> {
    let parts = match Parts::build(scenario, options) {
        Ok(parts) => parts,
        Err(e) => return Err(abandon(sink, e)),
    };
    let mut sim = Simulation::start(parts, options, SinkSlot::Borrowed(sink));
    match sim.run_to_end(progress) {
        Ok(_) => sim.finish(),
        Err(e) => Err(abandon(&mut *sim.report.sink, e)),
    }
}

/// Logs `error` to `sink` and finishes it (the run's error wins over the sink's), for a run
/// that cannot go on.
pub(super) fn abandon(sink: &mut dyn Sink, error: RunError) -> RunError {
    sink.event(0.0, &Event::Error(error.to_string()));
    let _ = sink.finish();
    error
}
