//! Roll-out Q-learning (Algorithm 2 of the paper): the MPC actor over N steps whose last
//! running cost is replaced by the learned `Q(x̂_N, x_des,N, u_N; w_k)`, with the critic
//! refit before every actor update. No pre-training: the critic learns live.
//!
//! ```text
//! min Σᵢ₌₁ᴺ⁻¹ γ^(i−1) r(x̂ᵢ, x_des,ᵢ, uᵢ) + Q(x̂_N, x_des,N, u_N; w_k)   (same constraints)
//! ```

use std::path::Path;
use std::time::Instant;

use super::cost::RunningCost;
use super::critic::{Critic, CriticReport, CriticSettings, SavedCritic, NZ};
use super::mpc::{Mpc, MpcError, MpcInput, MpcOutput, MpcSettings, Terminal};
use super::{ForcePlanner, Sample};
use crate::model::params::SrbParams;
use crate::model::srb::NX;

/// The RQL planner.
pub struct Rql {
    mpc: Mpc,
    critic: Critic,
    running: [f64; NZ],
}

impl Rql {
    /// An RQL planner with horizon `settings.horizon` (N − 1 running steps plus the Q step).
    /// The critic starts from the diagonal quadratic `critic.initial_weights`, else the
    /// running cost's weights scaled by `critic.initial_scale`; then from `critic.load` if
    /// set.
    pub fn new(
        params: SrbParams,
        settings: MpcSettings,
        critic: CriticSettings,
    ) -> Result<Self, MpcError> {
        critic.check().map_err(MpcError::Setting)?;
        let mpc = Mpc::new(params, settings)?;
        let running: [f64; NZ] = {
            let c = mpc.cost();
            std::array::from_fn(|k| {
                if k < NX {
                    c.state_weights[k]
                } else {
                    c.force_weights[k - NX] / 4.0
                }
            })
        };
        let w0 = match &critic.initial_weights {
            Some(w) => std::array::from_fn(|k| w[k]),
            None => running.map(|w| w * critic.initial_scale),
        };
        let load = critic.load.clone();
        let mut critic = Critic::new(critic, w0, running);
        if let Some(path) = load {
            let bad = |reason: crate::control::critic::CriticFileError| MpcError::CriticFile {
                field: "critic.load",
                path: path.display().to_string(),
                reason: reason.to_string(),
            };
            let saved = SavedCritic::read(&path).map_err(bad)?;
            critic.restore(&saved).map_err(bad)?;
        }
        Ok(Self {
            mpc,
            critic,
            running,
        })
    }

    /// Forgets the previous plan (see [`Mpc::forget_plan`]).
    pub fn forget_plan(&mut self) {
        self.mpc.forget_plan();
    }

    /// Restarts the critic from the diagonal quadratic `w` (for tests and warm starts).
    pub fn set_weights(&mut self, w: [f64; NZ]) {
        self.critic = Critic::new(self.critic.settings().clone(), w, self.running);
    }

    /// Writes the critic's parameters to `path` as JSON.
    pub fn save_weights(&self, path: &Path) -> Result<(), MpcError> {
        self.critic
            .saved()
            .write(path)
            .map_err(|reason| MpcError::CriticFile {
                field: "critic.save",
                path: path.display().to_string(),
                reason: reason.to_string(),
            })
    }
}

impl ForcePlanner for Rql {
    fn plan(&mut self, input: &MpcInput, out: &mut MpcOutput) -> Result<(), MpcError> {
        // The tick's time includes the critic's update.
        let start = Instant::now();
        self.critic.update();
        match &mut self.critic {
            Critic::Diagonal(c) => {
                self.mpc.set_terminal(Terminal::Q(*c.weights()));
                self.mpc.solve_into(input, out)
            }
            critic => self.mpc.solve_with(input, out, critic.terminal_model()),
        }?;
        out.solve_time = start.elapsed().as_secs_f64();
        Ok(())
    }

    fn observe(&mut self, sample: &Sample) {
        self.critic.observe(&sample.z, sample.cost);
    }

    fn critic(&self) -> Option<CriticReport> {
        Some(self.critic.report())
    }

    fn cost(&self) -> &RunningCost {
        self.mpc.cost()
    }

    fn fallbacks(&self) -> usize {
        self.mpc.fallbacks()
    }

    fn riccati_fallbacks(&self) -> usize {
        self.mpc.riccati_fallbacks()
    }

    fn finish(&mut self) -> Result<(), MpcError> {
        match self.critic.settings().save.clone() {
            Some(path) => self.save_weights(&path),
            None => Ok(()),
        }
    }
}
