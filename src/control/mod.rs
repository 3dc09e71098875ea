//! Force planners: the SRB MPC (and RQL) and the QP layer they share.

pub mod cost;
pub mod mpc;
pub mod qp;
