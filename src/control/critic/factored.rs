//! The `full` and `mlp` critics: a non-negative Q-function in factored form
//!
//! ```text
//! Q(z) = ẑᵀ F ẑ + ‖φ(ẑ)‖²,   φ(ẑ) = Lᵀ ẑ + h(ẑ),   ẑ = S z
//! ```
//!
//! with `L` lower triangular (120 parameters), `h ≡ 0` for `full` (so `Q = ẑᵀ (F + L Lᵀ) ẑ`)
//! and a leaky-ReLU perceptron for `mlp` (its output layer starts at 0, so both start as
//! the same quadratic). `L₀ = diag(√(max(w₀/s² − F, 0) + ε))`, ε = 0.01: the diagonal
//! quadratic `w₀` the diagonal critic starts from (to 1 %), never exactly 0 so that
//! every direction can learn.
//!
//! **Training** (semi-gradient TD(0), a fixed budget per tick): one Adam step on
//! `½ Σ_b e_b²`, `e_b = Q_θ(z_b) − r_b − γ Q_θ(z_{b+1})` (the target held fixed), over
//! `batch` transitions drawn uniformly from the replay buffer with a seeded generator.
//! `∂Q/∂L_ij = 2 φ_j ẑ_i`; `∂Q/∂θ_h` by backpropagating `2 φ` through `h`.
//!
//! **Actor model** (Gauss-Newton): at the predicted terminal point `ẑ̄`, `φ` is replaced by
//! its linearisation `φ̄ + J (ẑ − ẑ̄)`, `J = Lᵀ + ∂h/∂ẑ`, which gives the convex quadratic
//!
//! ```text
//! Q ≈ ẑᵀ (F + JᵀJ) ẑ + 2 (φ̄ − J ẑ̄)ᵀ J ẑ + const   →   M = S (F + JᵀJ) S,  g = 2 S Jᵀ (φ̄ − J ẑ̄)
//! ```
//!
//! exact for `full`, and with the exact value and gradient of `Q` at `ẑ̄` for `mlp`.

use nalgebra::{SMatrix, SVector};
use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::adam::Adam;
use super::network::Network;
use super::replay::Replay;
use super::saved::{SavedCritic, SavedLayer, TRIANGLE};
use super::{relative_change, CriticModel, CriticReport, CriticSettings, NZ};
use crate::control::mpc::TerminalModel;

/// Added to each squared diagonal entry of `L₀` (relative to the running cost's weight).
const L0_EPSILON: f64 = 1e-2;

/// Index of `L_ij` (`i ≥ j`) in the packed lower triangle.
fn tri(i: usize, j: usize) -> usize {
    i * (i + 1) / 2 + j
}

type Square = SMatrix<f64, NZ, NZ>;
type Column = SVector<f64, NZ>;

/// The `full` / `mlp` critic.
#[derive(Clone, Debug)]
pub struct Factored {
    settings: CriticSettings,
    /// `S` (0 on inactive features).
    scale: [f64; NZ],
    /// `diag F`.
    floor: [f64; NZ],
    /// `[L (packed lower triangle) | h's parameters]`.
    theta: Vec<f64>,
    theta_initial: Vec<f64>,
    grad: Vec<f64>,
    adam: Adam,
    net: Option<Network>,
    replay: Replay,
    rng: ChaCha8Rng,
    updates: usize,
    td_residual: f64,
    td_residual_first: f64,
    w_initial: [f64; NZ],
    /// `diag M` of the last local model.
    last_diagonal: [f64; NZ],
    /// Scratch: `ẑ`, `φ`, `h`, `∂h/∂ẑ`.
    zh: [f64; NZ],
    phi: [f64; NZ],
    h: [f64; NZ],
    jac: Vec<f64>,
}

impl Factored {
    /// A `full` or `mlp` critic starting from the diagonal quadratic `w0`, with the running
    /// cost's weights `running` on `z` (the input scaling) and the network seeded by `seed`.
    pub fn new(settings: CriticSettings, w0: [f64; NZ], running: [f64; NZ], seed: u64) -> Self {
        let active = settings.features.len();
        let scale: [f64; NZ] = std::array::from_fn(|k| match k < active {
            true if running[k] > 0.0 => running[k].sqrt(),
            true => 1.0,
            false => 0.0,
        });
        let floor: [f64; NZ] = std::array::from_fn(|k| {
            if settings.floor_at_running_cost && scale[k] > 0.0 {
                running[k] / (scale[k] * scale[k])
            } else {
                0.0
            }
        });
        let net =
            (settings.model == CriticModel::Mlp).then(|| Network::new(NZ, &settings.hidden, NZ));
        let n = TRIANGLE + net.as_ref().map_or(0, Network::len);
        let mut theta = vec![0.0; n];
        for k in 0..active {
            let target = w0[k] / (scale[k] * scale[k]) - floor[k];
            theta[tri(k, k)] = (target.max(0.0) + L0_EPSILON).sqrt();
        }
        if let Some(net) = &net {
            net.init(&mut theta[TRIANGLE..], seed);
        }
        let mut critic = Self {
            theta_initial: theta.clone(),
            grad: vec![0.0; n],
            adam: Adam::new(n, settings.learning_rate),
            replay: Replay::new(settings.buffer),
            rng: ChaCha8Rng::seed_from_u64(seed),
            settings,
            scale,
            floor,
            theta,
            net,
            updates: 0,
            td_residual: 0.0,
            td_residual_first: f64::NAN,
            w_initial: [0.0; NZ],
            last_diagonal: [0.0; NZ],
            zh: [0.0; NZ],
            phi: [0.0; NZ],
            h: [0.0; NZ],
            jac: vec![0.0; NZ * NZ],
        };
        critic.w_initial = critic.diagonal_at_zero();
        critic.last_diagonal = critic.w_initial;
        critic
    }

    /// The settings.
    pub fn settings(&self) -> &CriticSettings {
        &self.settings
    }

    /// `diag M` of the local model at `z = 0`.
    fn diagonal_at_zero(&mut self) -> [f64; NZ] {
        let (mut m, mut g) = (Square::zeros(), Column::zeros());
        self.local_model(&Column::zeros(), &mut m, &mut g);
        std::array::from_fn(|k| m[(k, k)])
    }

    /// `ẑ` and `φ(ẑ)` into the scratch (the network's activations kept for its
    /// derivatives); returns `Q`.
    fn evaluate(&mut self, z: &[f64; NZ]) -> f64 {
        for k in 0..NZ {
            self.zh[k] = self.scale[k] * z[k];
        }
        // (Lᵀ ẑ)_j = Σ_{i ≥ j} L_ij ẑ_i.
        for j in 0..NZ {
            self.phi[j] = (j..NZ).map(|i| self.theta[tri(i, j)] * self.zh[i]).sum();
        }
        if let Some(net) = &mut self.net {
            net.forward(&self.theta[TRIANGLE..], &self.zh, &mut self.h);
            for j in 0..NZ {
                self.phi[j] += self.h[j];
            }
        }
        (0..NZ)
            .map(|k| self.floor[k] * self.zh[k] * self.zh[k] + self.phi[k] * self.phi[k])
            .sum()
    }

    /// `Q(z)`, for tests and diagnostics (it evaluates on a copy, since the network keeps its
    /// activations in scratch; nothing per tick calls it).
    pub fn q(&self, z: &[f64; NZ]) -> f64 {
        self.clone().evaluate(z)
    }

    /// Adds `scale · ∂Q/∂θ` at the last `evaluate` point to the gradient.
    fn accumulate_gradient(&mut self, scale: f64) {
        for i in 0..NZ {
            for j in 0..=i {
                self.grad[tri(i, j)] += scale * 2.0 * self.phi[j] * self.zh[i];
            }
        }
        if let Some(net) = &mut self.net {
            let d: [f64; NZ] = std::array::from_fn(|j| scale * 2.0 * self.phi[j]);
            net.backward(&self.theta[TRIANGLE..], &d, &mut self.grad[TRIANGLE..]);
        }
    }

    /// `∂Q/∂θ` at `z` (for the finite-difference tests).
    pub fn parameter_gradient(&mut self, z: &[f64; NZ]) -> Vec<f64> {
        self.grad.fill(0.0);
        self.evaluate(z);
        self.accumulate_gradient(1.0);
        self.grad.clone()
    }

    /// The parameters `θ = [L | h]`.
    pub fn parameters(&self) -> &[f64] {
        &self.theta
    }

    /// Replaces the parameters (same length; for tests).
    pub fn set_parameters(&mut self, theta: &[f64]) {
        self.theta.copy_from_slice(theta);
    }

    /// Adds a sample `(z_k, r_k)`; it forms a transition with the previous sample.
    pub fn observe(&mut self, z: &[f64; NZ], cost: f64) {
        self.replay.push(z, cost, true);
    }

    /// Adds a sample that starts a new chain.
    pub fn observe_first(&mut self, z: &[f64; NZ], cost: f64) {
        self.replay.push(z, cost, false);
    }

    /// One TD step on `batch` drawn transitions (a no-op during warm-up and when frozen).
    /// Returns whether it ran.
    pub fn update(&mut self) -> bool {
        let transitions = self.replay.transitions();
        if !self.settings.learn || transitions < self.settings.warmup.max(1) {
            return false;
        }
        let gamma = self.settings.gamma;
        let samples = self.replay.len() as u64;
        self.grad.fill(0.0);
        let (mut count, mut squares) = (0usize, 0.0);
        // Each draw picks a sample; one that starts a chain (no transition) is redrawn, at
        // most 4 times, so the budget stays fixed.
        for _ in 0..self.settings.batch {
            let mut pair = None;
            for _ in 0..4 {
                let i = (self.rng.next_u64() % (samples - 1)) as usize;
                if let Some((z, r, zn)) = self.replay.pair(i) {
                    pair = Some((*z, r, *zn));
                    break;
                }
            }
            let Some((z, r, zn)) = pair else { continue };
            let target = r + gamma * self.evaluate(&zn);
            let e = self.evaluate(&z) - target;
            self.accumulate_gradient(e);
            squares += e * e;
            count += 1;
        }
        if count == 0 {
            return false;
        }
        let inv = 1.0 / count as f64;
        self.grad.iter_mut().for_each(|g| *g *= inv);
        self.adam.step(&mut self.theta, &self.grad);
        self.td_residual = (squares * inv).sqrt();
        if self.updates == 0 {
            self.td_residual_first = self.td_residual;
        }
        self.updates += 1;
        true
    }

    /// Telemetry snapshot.
    pub fn report(&self) -> CriticReport {
        CriticReport {
            weights: self.last_diagonal,
            td_residual: self.td_residual,
            buffer_fill: self.replay.transitions(),
            updates: self.updates,
            initial_weights: self.w_initial,
            td_residual_first: self.td_residual_first,
            latest: self.replay.latest().copied(),
            parameter_change: relative_change(&self.theta, &self.theta_initial),
        }
    }

    /// The parameters as saved.
    pub fn saved(&self) -> SavedCritic {
        let layers = self.net.as_ref().map_or(Vec::new(), |net| {
            let params = &self.theta[TRIANGLE..];
            net.shapes()
                .enumerate()
                .map(|(l, (inputs, outputs))| {
                    let (w, b) = net.layer(params, l);
                    SavedLayer {
                        inputs,
                        outputs,
                        weights: w.to_vec(),
                        bias: b.to_vec(),
                    }
                })
                .collect()
        });
        SavedCritic {
            model: self.settings.model,
            weights: Vec::new(),
            input_scale: self.scale.to_vec(),
            l: self.theta[..TRIANGLE].to_vec(),
            layers,
        }
    }

    /// Replaces the parameters by saved ones; the error says what does not fit.
    pub fn restore(&mut self, saved: &SavedCritic) -> Result<(), super::saved::CriticFileError> {
        saved.expect_model(self.settings.model)?;
        let same_scale = saved.input_scale.len() == NZ
            && saved
                .input_scale
                .iter()
                .zip(&self.scale)
                .all(|(a, b)| (a - b).abs() <= 1e-9 * b.abs().max(1e-300));
        if !same_scale {
            return Err(super::saved::CriticFileError::Content(format!(
                "input_scale {:?} differs from this controller's {:?} (saved with other running-cost weights or features)",
                saved.input_scale, self.scale
            )));
        }
        if saved.l.len() != TRIANGLE || saved.l.iter().any(|v| !v.is_finite()) {
            return Err(super::saved::CriticFileError::Content(format!(
                "`l` has {} entries (need {TRIANGLE} finite values)",
                saved.l.len()
            )));
        }
        let mut theta = self.theta.clone();
        theta[..TRIANGLE].copy_from_slice(&saved.l);
        if let Some(net) = &self.net {
            let shapes: Vec<(usize, usize)> = net.shapes().collect();
            let got: Vec<(usize, usize)> =
                saved.layers.iter().map(|l| (l.inputs, l.outputs)).collect();
            if shapes != got {
                return Err(super::saved::CriticFileError::Content(format!(
                    "layers {got:?} (inputs, outputs) do not match critic.hidden: {shapes:?}"
                )));
            }
            for (l, layer) in saved.layers.iter().enumerate() {
                let (w, b) = net.layer_mut(&mut theta[TRIANGLE..], l);
                if layer.weights.len() != w.len()
                    || layer.bias.len() != b.len()
                    || layer
                        .weights
                        .iter()
                        .chain(&layer.bias)
                        .any(|v| !v.is_finite())
                {
                    return Err(super::saved::CriticFileError::Content(format!(
                        "layer {l}: {} weights and {} biases (need {} and {}, finite)",
                        layer.weights.len(),
                        layer.bias.len(),
                        w.len(),
                        b.len()
                    )));
                }
                w.copy_from_slice(&layer.weights);
                b.copy_from_slice(&layer.bias);
            }
        } else if !saved.layers.is_empty() {
            return Err(super::saved::CriticFileError::Content(
                "a `full` critic has no layers".into(),
            ));
        }
        self.theta_initial.clone_from(&theta);
        self.theta = theta;
        self.w_initial = self.diagonal_at_zero();
        self.last_diagonal = self.w_initial;
        Ok(())
    }
}

impl TerminalModel for Factored {
    fn local_model(&mut self, z_bar: &Column, m: &mut Square, g: &mut Column) {
        let z: [f64; NZ] = std::array::from_fn(|k| z_bar[k]);
        self.evaluate(&z);
        // J = Lᵀ + ∂h/∂ẑ.
        let mut j = Square::from_fn(|r, c| if c >= r { self.theta[tri(c, r)] } else { 0.0 });
        if let Some(net) = &mut self.net {
            net.input_jacobian(&self.theta[TRIANGLE..], &mut self.jac);
            for r in 0..NZ {
                for c in 0..NZ {
                    j[(r, c)] += self.jac[r * NZ + c];
                }
            }
        }
        let zh = Column::from_fn(|k, _| self.zh[k]);
        let c = Column::from_fn(|k, _| self.phi[k]) - j * zh;
        let s = Column::from_fn(|k, _| self.scale[k]);
        let a = j.transpose() * j + Square::from_diagonal(&Column::from_fn(|k, _| self.floor[k]));
        // M = S A S, g = 2 S Jᵀ c.
        *m = Square::from_fn(|r, q| s[r] * a[(r, q)] * s[q]);
        // Exactly symmetric for the actor's convexity check.
        *m = (*m + m.transpose()) * 0.5;
        *g = (j.transpose() * c * 2.0).component_mul(&s);
        self.last_diagonal = std::array::from_fn(|k| m[(k, k)]);
    }
}
