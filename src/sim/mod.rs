//! Running a scenario: the [`Simulation`] and its named parts (command timeline,
//! disturbances, termination check), its metrics and the record a run writes.

pub mod bench;
pub mod bench_table;
mod build;
pub mod critic_bench;
pub mod disturbance;
mod ending;
mod error;
pub mod histogram;
mod lookahead;
pub mod metrics;
pub mod parallel;
mod planner_tick;
pub mod random;
pub mod record;
mod report;
mod roles;
mod run;
pub mod simulation;
mod sink_slot;
pub mod stop;
pub mod termination;
pub mod timeline;
mod view;

pub use run::{run, run_with_progress};
pub use simulation::{PlannerTick, Progress, RunError, SimOptions, Simulation};
pub use stop::StopToken;
