//! The leg stack around the force planner.

pub mod joint_hold;
