//! quadlab's behaviour tests, one module per behaviour, in one test binary (one link of
//! MuJoCo and Rerun instead of one per file).

mod allocations;
mod bad_input;
mod common;
mod critic_learning;
mod critic_models;
mod determinism;
mod foot_jacobian;
mod fuzz;
mod gait_changes;
mod latency_compensation;
mod leg_dynamics;
mod long_horizon;
mod lookup;
mod measured_contact;
mod mismatch;
mod model_facts;
mod mpc_planner;
mod mpc_rigid_body_standing;
mod outputs;
mod plant_errors;
mod push_recovery;
mod qp_solvers;
mod randomness;
mod recording;
mod rql_actor;
mod rql_closed_loop;
mod scenario_files;
mod simulation;
mod speed_tracking;
mod standing_mpc;
mod standing_pd;
mod study;
mod terrain;
mod turning;
mod walking;
