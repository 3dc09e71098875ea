//! Force planners: the SRB MPC and RQL, and the QP layer they share.

pub mod cost;
pub mod critic;
pub mod delay;
pub mod mpc;
pub mod qp;
pub mod riccati;
pub mod rql;

use self::cost::RunningCost;
use self::critic::CriticReport;
use self::mpc::{Mpc, MpcError, MpcInput, MpcOutput};
use crate::model::srb::{Forces, State};

/// A force planner the runner calls every δ: MPC or RQL.
pub trait ForcePlanner {
    /// Plans forces over the horizon into `out` (its vectors are reused).
    fn plan(&mut self, input: &MpcInput, out: &mut MpcOutput) -> Result<(), MpcError>;
    /// Reports the tick's outcome `(x_k, x_des,k, u_k, r_k)` (RQL learns from it).
    fn learn(&mut self, x: &State, x_des: &State, u: &Forces, cost: f64) {
        let _ = (x, x_des, u, cost);
    }
    /// The critic's state, for planners that have one.
    fn critic(&self) -> Option<CriticReport> {
        None
    }
    /// The running cost planned with.
    fn cost(&self) -> &RunningCost;
    /// Ticks that fell back because the QP did not solve.
    fn fallbacks(&self) -> usize;
    /// QPs the Riccati solver handed to Clarabel.
    fn riccati_fallbacks(&self) -> usize;
    /// The run ended (RQL saves its weights here if asked to).
    fn finish(&mut self) -> Result<(), MpcError> {
        Ok(())
    }
}

impl ForcePlanner for Mpc {
    fn plan(&mut self, input: &MpcInput, out: &mut MpcOutput) -> Result<(), MpcError> {
        self.solve_into(input, out)
    }

    fn cost(&self) -> &RunningCost {
        Mpc::cost(self)
    }

    fn fallbacks(&self) -> usize {
        Mpc::fallbacks(self)
    }

    fn riccati_fallbacks(&self) -> usize {
        Mpc::riccati_fallbacks(self)
    }
}
