//! Force planners: the SRB MPC and RQL, and the QP layer they share.

pub mod cost;
pub mod critic;
pub mod delay;
pub mod mpc;
pub mod qp;
pub mod riccati;
pub mod rql;

use self::cost::RunningCost;
use self::critic::{z_vector, CriticReport, NZ};
use self::mpc::{Mpc, MpcError, MpcInput, MpcOutput, Terminal};
use crate::model::srb::{Forces, State};

/// What a tick shows a learner, in the critic's coordinates:
/// `z_k = [x_k − x_des,k; Σᵢ fᵢ − m g]` and `r_k = r(x_k, x_des,k, u_{k−1})`, with `u_{k−1}`
/// the command that *led to* `x_k`. This is the actor's convention: its stages pair `x̂ᵢ`
/// with the `uᵢ` of `x̂ᵢ = Φ(x̂ᵢ₋₁, uᵢ)`, and its terminal is `Q(x̂_N, u_N)`, so the
/// critic learns the function the terminal evaluates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// `z_k`.
    pub z: [f64; NZ],
    /// `r_k`.
    pub cost: f64,
}

impl Sample {
    /// The sample of state `x` (desired `x_des`) reached under the command `u_led`, scored
    /// by `cost`.
    pub fn new(cost: &RunningCost, x: &State, x_des: &State, u_led: &Forces) -> Self {
        Self {
            z: z_vector(x, x_des, u_led, cost.weight()),
            cost: cost.eval(x, x_des, u_led),
        }
    }
}

/// A force planner the runner calls every δ: MPC or RQL.
pub trait ForcePlanner {
    /// Plans forces over the horizon into `out` (its vectors are reused).
    fn plan(&mut self, input: &MpcInput, out: &mut MpcOutput) -> Result<(), MpcError>;
    /// Reports the sample of this tick, [`Sample`]: the state paired with the command that
    /// led to it. Called before `plan` at every tick but the first (RQL learns from it;
    /// MPC ignores it).
    fn observe(&mut self, _sample: &Sample) {}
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
    /// Replaces the terminal cost from the next plan on (a user's terminal cost; plain MPC
    /// only — RQL's terminal is its critic). The terminal is checked (finite, and for a
    /// quadratic, PSD) here, so a bad one is refused before it is planned with.
    fn set_terminal(&mut self, terminal: Terminal) -> Result<(), MpcError> {
        let _ = terminal;
        Err(MpcError::TerminalOwned)
    }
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

    fn set_terminal(&mut self, terminal: Terminal) -> Result<(), MpcError> {
        self.set_checked_terminal(terminal)
    }
}
