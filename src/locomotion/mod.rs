//! The leg stack around the force planner: gait, body reference, footholds, swing and
//! stance legs, and the planner that ties them into the MPC's inputs.

pub mod contact;
pub mod dynamics;
pub mod foothold;
pub mod gait;
pub mod joint_hold;
pub mod legs;
pub mod planner;
pub mod reference;
pub mod swing;
