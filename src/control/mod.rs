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
    /// Reports what the tick led to, `(x_k, x_des,k, u_k)`, and returns its running cost
    /// `r_k` under the planner's own cost (RQL also learns from it).
    fn observe(&mut self, x: &State, x_des: &State, u: &Forces) -> f64 {
        self.cost().eval(x, x_des, u)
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
