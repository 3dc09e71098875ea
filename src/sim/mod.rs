//! Running a scenario: the lockstep loop and its metrics.

pub mod bench;
pub mod compare;
pub mod metrics;
pub mod parallel;
pub mod runner;
