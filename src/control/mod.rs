//! Force planners: the SRB MPC (and RQL) and the QP layer they share.
