//! Roll-out Q-learning (Algorithm 2 of the paper): the MPC actor over N steps whose last
//! running cost is replaced by the learned `Q(x̂_N, x_des,N, u_N; w_k)`, with the critic
//! refit before every actor update. No pre-training: the critic learns live.
//!
//! ```text
//! min Σᵢ₌₁ᴺ⁻¹ γ^(i−1) r(x̂ᵢ, x_des,ᵢ, uᵢ) + Q(x̂_N, x_des,N, u_N; w_k)   (same constraints)
//! ```

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::cost::RunningCost;
use super::critic::{z_vector, Critic, CriticReport, CriticSettings, NZ};
use super::mpc::{Mpc, MpcError, MpcInput, MpcOutput, MpcSettings, Terminal};
use super::ForcePlanner;
use crate::model::params::SrbParams;
use crate::model::srb::{Forces, State, NX};

/// Weights as saved to and loaded from JSON.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SavedWeights {
    /// The 15 critic weights (12 state, 3 force).
    pub weights: Vec<f64>,
}

/// The RQL planner.
pub struct Rql {
    mpc: Mpc,
    critic: Critic,
    floor: [f64; NZ],
    weight: f64,
}

impl Rql {
    /// An RQL planner with horizon `settings.horizon` (N − 1 running steps plus the Q step).
    /// Initial weights: `critic.load` if set, else `critic.initial_weights`, else the running
    /// cost's weights scaled by `critic.initial_scale`.
    pub fn new(
        params: SrbParams,
        settings: MpcSettings,
        critic: CriticSettings,
    ) -> Result<Self, MpcError> {
        if let Err((field, range, value)) = critic.check() {
            return Err(MpcError::Setting {
                field,
                range,
                value,
            });
        }
        let weight = params.mg();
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
        let floor = if critic.floor_at_running_cost {
            running
        } else {
            [0.0; NZ]
        };
        let w0 = match (&critic.load, &critic.initial_weights) {
            (Some(path), _) => load_weights(path)?,
            (None, Some(w)) => std::array::from_fn(|k| w[k]),
            (None, None) => running.map(|w| w * critic.initial_scale),
        };
        Ok(Self {
            mpc,
            critic: Critic::new(critic, w0, floor),
            floor,
            weight,
        })
    }

    /// Forgets the previous plan (see [`Mpc::forget_plan`]).
    pub fn forget_plan(&mut self) {
        self.mpc.forget_plan();
    }

    /// Replaces the critic's weights (for tests and warm starts).
    pub fn set_weights(&mut self, w: [f64; NZ]) {
        self.critic = Critic::new(self.critic.settings().clone(), w, self.floor);
    }

    /// Writes the current weights to `path` as JSON.
    pub fn save_weights(&self, path: &Path) -> Result<(), MpcError> {
        let saved = SavedWeights {
            weights: self.critic.weights().to_vec(),
        };
        let text = serde_json::to_string_pretty(&saved).expect("weights serialise");
        std::fs::write(path, text + "\n").map_err(|e| MpcError::Setting {
            field: "critic.save",
            range: "a writable file",
            value: format!("{}: {e}", path.display()),
        })
    }
}

fn load_weights(path: &Path) -> Result<[f64; NZ], MpcError> {
    let bad = |msg: String| MpcError::Setting {
        field: "critic.load",
        range: "a JSON file {\"weights\": [15 numbers >= 0]}",
        value: format!("{}: {msg}", path.display()),
    };
    let text = std::fs::read_to_string(path).map_err(|e| bad(e.to_string()))?;
    let saved: SavedWeights = serde_json::from_str(&text).map_err(|e| bad(e.to_string()))?;
    if saved.weights.len() != NZ || saved.weights.iter().any(|w| !w.is_finite() || *w < 0.0) {
        return Err(bad(format!("{} weights", saved.weights.len())));
    }
    Ok(std::array::from_fn(|k| saved.weights[k]))
}

impl ForcePlanner for Rql {
    fn plan(&mut self, input: &MpcInput, out: &mut MpcOutput) -> Result<(), MpcError> {
        self.critic.update();
        self.mpc.set_terminal(Terminal::Q(*self.critic.weights()));
        self.mpc.solve_into(input, out)
    }

    fn learn(&mut self, x: &State, x_des: &State, u: &Forces, cost: f64) {
        let z = z_vector(x, x_des, u, self.weight);
        self.critic.observe(&z, cost);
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
