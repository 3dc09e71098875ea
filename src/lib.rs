//! quadlab — a harness for quadruped locomotion control research.
//!
//! It runs the single-rigid-body (SRB) MPC of Kovalev et al. ("Combining model-predictive
//! control and predictive reinforcement learning for stable quadrupedal robot locomotion")
//! against MuJoCo simulating a Unitree A1 with full leg dynamics, or against a pure-Rust
//! rigid-body plant that integrates the controller's own model.
//!
//! Data flows one way: [`plant`] → plain state structs → [`control`] → forces → torques →
//! [`plant`]. Only [`plant::mujoco`] touches MuJoCo; only [`control::qp`] touches Clarabel.
#![warn(missing_docs)]

pub mod control;
pub mod estimator;
mod fnv;
pub mod locomotion;
pub mod model;
pub mod plant;
pub mod range;
pub mod scenario;
pub mod sim;
pub mod study;
pub mod telemetry;
