//! An in-memory sink: keeps scalar series and events.

use super::{Event, Sink, TelemetryError, TickRecord};
use crate::model::srb::State;

/// One tick's scalars.
#[derive(Clone, Debug, PartialEq)]
pub struct TickScalars {
    /// Time (s).
    pub time: f64,
    /// SRB state.
    pub x: State,
    /// Desired state.
    pub x_des: State,
    /// Running cost.
    pub running_cost: f64,
    /// Accumulated cost.
    pub accumulated_cost: f64,
    /// Planner wall time (s).
    pub solve_time: f64,
    /// QP iterations.
    pub qp_iterations: u32,
    /// Which legs the gait has in stance (FR, FL, RR, RL).
    pub stance: [bool; 4],
    /// Foot positions (world, m).
    pub feet: [[f64; 3]; 4],
}

/// Keeps every tick's scalars and every event.
#[derive(Clone, Debug, Default)]
pub struct MemorySink {
    /// Ticks in order.
    pub ticks: Vec<TickScalars>,
    /// Events `(time, event)` in order.
    pub events: Vec<(f64, Event)>,
    /// Whether `finish` ran.
    pub finished: bool,
}

impl Sink for MemorySink {
    fn tick(&mut self, r: &TickRecord) {
        self.ticks.push(TickScalars {
            time: r.time,
            x: r.state.srb_state(),
            x_des: *r.x_des,
            running_cost: r.running_cost,
            accumulated_cost: r.accumulated_cost,
            solve_time: r.plan.solve_time,
            qp_iterations: r.plan.qp_iterations,
            stance: r.stance,
            feet: std::array::from_fn(|leg| r.state.feet[leg].position.into()),
        });
    }

    fn event(&mut self, time: f64, event: &Event) {
        self.events.push((time, event.clone()));
    }

    fn finish(&mut self) -> Result<(), TelemetryError> {
        self.finished = true;
        Ok(())
    }
}
