//! The RQL critic (the paper's section 3.2 and 4.1): a diagonal quadratic Q-function
//!
//! ```text
//! Q(x, x_des, u; w) = zᵀ diag(w) z = φ(z)ᵀ w,   z = [x − x_des; Σᵢ fᵢ − m g],   φ = z ∘ z
//! ```
//!
//! refit every control step by temporal-difference least squares over a replay buffer of
//! the last M transitions:
//!
//! ```text
//! w_k = argmin_{w_min ≤ w ≤ w_max}  ½ Σ_k e_k(w)² + (λ/2) ‖w − w_prev‖²_D,
//! e_k(w) = φ(z_k)ᵀ w − r_k − γ φ(z_{k+1})ᵀ w_prev
//! ```
//!
//! (`D = diag(Σ φ φᵀ)`: the regularisation is scaled per weight, since the features span
//! many orders of magnitude.) Q is linear in w, so this is a bounded least-squares problem in 12 or 15 variables,
//! solved exactly (a projected Newton / active-set method on the normal equations). With
//! `w ≥ 0` the actor's terminal cost stays convex.
//!
//! **Why γ < 1 by default.** With γ = 1 the TD fixed point needs `Q(z_k) − Q(z_{k+1}) = r_k`
//! along the trajectory; while walking the running cost never reaches zero (a swing foot
//! carries no force, so `e_u ≠ 0` every step), so summed along a periodic gait the left side
//! telescopes to zero while the right side grows without bound: no fixed point exists and
//! the weights run to their upper bound. γ < 1 makes the TD operator a contraction.

use std::collections::VecDeque;

use nalgebra::{SMatrix, SVector, Vector3};
use serde::{Deserialize, Serialize};

use crate::model::srb::{leg_force, Forces, State, NLEGS, NX};

/// Number of entries of `z` with the force term.
pub const NZ: usize = NX + 3;

/// Which entries of `z` the critic uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Features {
    /// `[x − x_des; Σ f − m g]`, the paper's (15 weights).
    #[default]
    WithForce,
    /// `x − x_des` only, as in the authors' published code (12 weights; force weights 0).
    StateOnly,
}

impl Features {
    /// Number of active weights.
    pub fn len(self) -> usize {
        match self {
            Features::WithForce => NZ,
            Features::StateOnly => NX,
        }
    }

    /// Whether no weights are active (never).
    pub fn is_empty(self) -> bool {
        false
    }
}

/// Critic settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CriticSettings {
    /// Feature set.
    pub features: Features,
    /// Initial weights (15: state then force); unset = the running cost's weights times
    /// `initial_scale` (force weights: `P_u` times `initial_scale / 4`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub initial_weights: Option<Vec<f64>>,
    /// Scale of the default initial weights.
    pub initial_scale: f64,
    /// Lower bound of every weight (≥ 0 keeps the actor convex).
    pub w_min: f64,
    /// Upper bound of every weight.
    pub w_max: f64,
    /// Floor each weight at the running cost's own weight (`Q ≥ r`, since
    /// `Q(z) = r(z) + γ Q(z′)` with `r, Q ≥ 0`), on top of `w_min`.
    pub floor_at_running_cost: bool,
    /// Regularisation λ toward the previous weights, per weight relative to its feature's
    /// energy `Σ φᵢ²` (dimensionless): the penalty is `(λ/2) Σᵢ Hᵢᵢ (wᵢ − w_prev,ᵢ)²`.
    pub lambda: f64,
    /// Replay buffer size M (transitions).
    pub buffer: usize,
    /// Discount γ of the TD target, in (0, 1].
    pub gamma: f64,
    /// Whether the critic learns; `false` freezes it at its initial weights (MPC with a
    /// fixed quadratic terminal cost: the baseline that isolates learning).
    pub learn: bool,
    /// Transitions in the buffer before the first update (100 = 3 s at δ = 0.03 s: fitting
    /// on the first second of standing, when every error is ~0, gave weights that
    /// destabilised the trot at N = 3 and N = 20).
    pub warmup: usize,
    /// Load initial weights from this JSON file (`{"weights": [...]}`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub load: Option<std::path::PathBuf>,
    /// Save the final weights to this JSON file.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub save: Option<std::path::PathBuf>,
}

impl Default for CriticSettings {
    fn default() -> Self {
        Self {
            features: Features::WithForce,
            initial_weights: None,
            initial_scale: 10.0,
            w_min: 0.0,
            w_max: 1e6,
            floor_at_running_cost: true,
            lambda: 1e-3,
            buffer: 500,
            gamma: 0.95,
            learn: true,
            warmup: 100,
            load: None,
            save: None,
        }
    }
}

impl CriticSettings {
    /// Checks ranges: `(field, allowed range, value)` of the first bad one.
    pub fn check(&self) -> Result<(), (&'static str, &'static str, String)> {
        if !(self.w_min >= 0.0 && self.w_max > self.w_min && self.w_max.is_finite()) {
            return Err((
                "critic.w_min/w_max",
                "0 <= w_min < w_max, finite",
                format!("{} / {}", self.w_min, self.w_max),
            ));
        }
        if !(self.lambda >= 0.0 && self.lambda.is_finite()) {
            return Err(("critic.lambda", ">= 0", self.lambda.to_string()));
        }
        if !(2..=1_000_000).contains(&self.buffer) {
            return Err(("critic.buffer", "[2, 1000000]", self.buffer.to_string()));
        }
        if !(self.gamma > 0.0 && self.gamma <= 1.0) {
            return Err(("critic.gamma", "(0, 1]", self.gamma.to_string()));
        }
        if !(self.initial_scale >= 0.0 && self.initial_scale.is_finite()) {
            return Err((
                "critic.initial_scale",
                ">= 0",
                self.initial_scale.to_string(),
            ));
        }
        if let Some(w) = &self.initial_weights {
            if w.len() != NZ || w.iter().any(|v| !v.is_finite() || *v < 0.0) {
                return Err((
                    "critic.initial_weights",
                    "15 finite values >= 0",
                    format!("{w:?}"),
                ));
            }
        }
        Ok(())
    }
}

/// `z = [x − x_des; Σ f − m g]`.
pub fn z_vector(x: &State, x_des: &State, u: &Forces, weight: f64) -> [f64; NZ] {
    let total: Vector3<f64> = (0..NLEGS).map(|i| leg_force(u, i)).sum();
    let mut z = [0.0; NZ];
    for k in 0..NX {
        z[k] = x[k] - x_des[k];
    }
    z[NX] = total.x;
    z[NX + 1] = total.y;
    z[NX + 2] = total.z - weight;
    z
}

/// `φ(z) = z ∘ z`, restricted to the active features (inactive entries are zero).
pub fn features(z: &[f64; NZ], set: Features) -> [f64; NZ] {
    std::array::from_fn(|k| if k < set.len() { z[k] * z[k] } else { 0.0 })
}

/// One buffered sample: `φ(z_k)`, `r_k`, and whether it follows the previous sample.
#[derive(Clone, Debug)]
struct Sample {
    phi: [f64; NZ],
    cost: f64,
    continues: bool,
}

/// The critic's state after an update, for telemetry.
#[derive(Clone, Debug, PartialEq)]
pub struct CriticReport {
    /// Current weights (15; inactive ones are 0).
    pub weights: [f64; NZ],
    /// RMS TD residual over the buffer at the current weights.
    pub td_residual: f64,
    /// Transitions in the buffer.
    pub buffer_fill: usize,
    /// Updates so far.
    pub updates: usize,
    /// The weights the critic started from (after clamping to the bounds).
    pub initial_weights: [f64; NZ],
    /// RMS TD residual over the buffer at the initial weights, when the first update ran
    /// (NaN before it).
    pub td_residual_first: f64,
}

/// The critic: weights and replay buffer.
#[derive(Clone, Debug)]
pub struct Critic {
    settings: CriticSettings,
    w: [f64; NZ],
    lower: [f64; NZ],
    samples: VecDeque<Sample>,
    updates: usize,
    td_residual: f64,
    w_initial: [f64; NZ],
    td_residual_first: f64,
}

impl Critic {
    /// A critic with initial weights `w0` (clamped to the bounds; inactive features zeroed)
    /// and per-weight lower bounds `max(w_min, floor)`.
    pub fn new(settings: CriticSettings, w0: [f64; NZ], floor: [f64; NZ]) -> Self {
        let n = settings.features.len();
        let lower: [f64; NZ] =
            std::array::from_fn(|k| settings.w_min.max(floor[k]).min(settings.w_max));
        let w = std::array::from_fn(|k| {
            if k < n {
                w0[k].clamp(lower[k], settings.w_max)
            } else {
                0.0
            }
        });
        Self {
            samples: VecDeque::with_capacity(settings.buffer + 1),
            settings,
            w,
            lower,
            updates: 0,
            td_residual: 0.0,
            w_initial: w,
            td_residual_first: f64::NAN,
        }
    }

    /// The settings.
    pub fn settings(&self) -> &CriticSettings {
        &self.settings
    }

    /// Current weights.
    pub fn weights(&self) -> &[f64; NZ] {
        &self.w
    }

    /// `Q(z; w)`.
    pub fn q(&self, z: &[f64; NZ]) -> f64 {
        dot(&features(z, self.settings.features), &self.w)
    }

    /// Telemetry snapshot.
    pub fn report(&self) -> CriticReport {
        CriticReport {
            weights: self.w,
            td_residual: self.td_residual,
            buffer_fill: self.transitions(),
            updates: self.updates,
            initial_weights: self.w_initial,
            td_residual_first: self.td_residual_first,
        }
    }

    /// Adds a sample `(z_k, r_k)`; it forms a transition with the previous sample.
    pub fn observe(&mut self, z: &[f64; NZ], cost: f64) {
        self.push(z, cost, true);
    }

    /// Adds a sample that starts a new chain (no transition from the previous one).
    pub fn observe_first(&mut self, z: &[f64; NZ], cost: f64) {
        self.push(z, cost, false);
    }

    fn push(&mut self, z: &[f64; NZ], cost: f64, continues: bool) {
        let continues = continues && !self.samples.is_empty();
        self.samples.push_back(Sample {
            phi: features(z, self.settings.features),
            cost,
            continues,
        });
        // M transitions need M + 1 samples.
        while self.samples.len() > self.settings.buffer + 1 {
            self.samples.pop_front();
            if let Some(first) = self.samples.front_mut() {
                first.continues = false;
            }
        }
    }

    /// Transitions in the buffer.
    pub fn transitions(&self) -> usize {
        self.samples.iter().filter(|s| s.continues).count()
    }

    /// `(φ_k, r_k, φ_{k+1})` of every buffered transition.
    fn pairs(&self) -> impl Iterator<Item = (&[f64; NZ], f64, &[f64; NZ])> {
        self.samples
            .iter()
            .zip(self.samples.iter().skip(1))
            .filter(|(_, next)| next.continues)
            .map(|(s, next)| (&s.phi, s.cost, &next.phi))
    }

    /// RMS TD residual over the buffer, `√(2 · td_loss / M)`.
    fn td_rms(&self, w: &[f64; NZ], w_target: &[f64; NZ]) -> f64 {
        (2.0 * self.td_loss(w, w_target) / self.transitions() as f64).sqrt()
    }

    /// `½ Σ e_k(w)²` with the target built from `w_target`.
    pub fn td_loss(&self, w: &[f64; NZ], w_target: &[f64; NZ]) -> f64 {
        let g = self.settings.gamma;
        0.5 * self
            .pairs()
            .map(|(p, r, pn)| (dot(p, w) - r - g * dot(pn, w_target)).powi(2))
            .sum::<f64>()
    }

    /// One critic update (a no-op during warm-up, and always when `learn` is off). Returns
    /// whether it ran.
    pub fn update(&mut self) -> bool {
        let m = self.transitions();
        if !self.settings.learn || m < self.settings.warmup.max(1) {
            return false;
        }
        let n = self.settings.features.len();
        let g = self.settings.gamma;
        let w_prev = self.w;
        if self.updates == 0 {
            self.td_residual_first = self.td_rms(&w_prev, &w_prev);
        }
        // Normal equations: H = Σ φ φᵀ + λ' 1, b = Σ φ (r + γ φ'ᵀ w_prev) + λ' w_prev,
        // on the first n features (fixed-size: an update allocates nothing).
        let mut h = SMatrix::<f64, NZ, NZ>::zeros();
        let mut b = SVector::<f64, NZ>::zeros();
        for (p, r, pn) in self.pairs() {
            let target = r + g * dot(pn, &w_prev);
            for i in 0..n {
                b[i] += p[i] * target;
                for j in 0..n {
                    h[(i, j)] += p[i] * p[j];
                }
            }
        }
        // Regularise each weight by λ times its feature's energy H_ii (unit-free), then
        // solve in Jacobi-scaled coordinates w̃ = s ∘ w, s_i = √H_ii, since the features
        // span many orders of magnitude (angles² vs newtons²).
        let lambda = self.settings.lambda;
        for i in 0..n {
            let reg = lambda * h[(i, i)].max(1e-300);
            h[(i, i)] += reg;
            b[i] += reg * w_prev[i];
        }
        // Unused features: a unit diagonal and a box pinned at their weight.
        for i in n..NZ {
            h[(i, i)] = 1.0;
        }
        let s = SVector::<f64, NZ>::from_fn(|i, _| h[(i, i)].sqrt().max(1e-150));
        let hs = SMatrix::<f64, NZ, NZ>::from_fn(|i, j| h[(i, j)] / (s[i] * s[j]));
        let bs = SVector::<f64, NZ>::from_fn(|i, _| b[i] / s[i]);
        let pinned = |i: usize, bound: f64| if i < n { bound } else { w_prev[i] };
        let lo = SVector::<f64, NZ>::from_fn(|i, _| pinned(i, self.lower[i]) * s[i]);
        let hi = SVector::<f64, NZ>::from_fn(|i, _| pinned(i, self.settings.w_max) * s[i]);
        let start = SVector::<f64, NZ>::from_fn(|i, _| w_prev[i] * s[i]);
        let ws = bounded_quadratic_min(&hs, &bs, &lo, &hi, start);
        // The solution is exact up to round-off; never accept a worse objective than the
        // previous weights (which are feasible).
        let objective = |v: &SVector<f64, NZ>| 0.5 * v.dot(&(hs * v)) - bs.dot(v);
        let ws = if objective(&ws) <= objective(&start) {
            ws
        } else {
            start
        };
        for i in 0..n {
            self.w[i] = (ws[i] / s[i]).clamp(self.lower[i], self.settings.w_max);
        }
        self.updates += 1;
        self.td_residual = self.td_rms(&self.w, &w_prev);
        true
    }
}

fn dot(a: &[f64; NZ], b: &[f64; NZ]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Exact minimiser of `½ wᵀ H w − bᵀ w` over the box `[lo, hi]ⁿ` (H symmetric positive
/// definite): a primal active-set method. Each iteration solves the equality-constrained
/// problem on the free set, steps toward it until a bound is hit, and frees the bound
/// variables whose multipliers have the wrong sign; it ends at the KKT point.
pub fn bounded_quadratic_min<const D: usize>(
    h: &SMatrix<f64, D, D>,
    b: &SVector<f64, D>,
    lo: &SVector<f64, D>,
    hi: &SVector<f64, D>,
    start: SVector<f64, D>,
) -> SVector<f64, D> {
    let mut w = SVector::<f64, D>::from_fn(|i, _| start[i].clamp(lo[i], hi[i]));
    // Active set: variables held at a bound.
    let mut fixed: [bool; D] = std::array::from_fn(|i| w[i] <= lo[i] || w[i] >= hi[i]);
    for _ in 0..(10 * D + 10) {
        // Newton point on the free set with the fixed ones held: the free block of H with
        // an identity on the fixed rows (block diagonal, so the free part is exact).
        let hff = SMatrix::<f64, D, D>::from_fn(|r, c| match (fixed[r], fixed[c]) {
            (false, false) => h[(r, c)],
            (true, true) if r == c => 1.0,
            _ => 0.0,
        });
        let rhs = SVector::<f64, D>::from_fn(|i, _| {
            if fixed[i] {
                w[i]
            } else {
                b[i] - (0..D)
                    .filter(|&j| fixed[j])
                    .map(|j| h[(i, j)] * w[j])
                    .sum::<f64>()
            }
        });
        let Some(chol) = hff.cholesky() else { return w };
        let target = chol.solve(&rhs);
        // Step toward the Newton point, stopping at the first bound.
        let mut alpha: f64 = 1.0;
        let mut blocking = None;
        for i in (0..D).filter(|&i| !fixed[i]) {
            let d = target[i] - w[i];
            let limit = if d < 0.0 {
                (lo[i] - w[i]) / d
            } else if d > 0.0 {
                (hi[i] - w[i]) / d
            } else {
                f64::INFINITY
            };
            if limit < alpha {
                alpha = limit.max(0.0);
                blocking = Some(i);
            }
        }
        for i in (0..D).filter(|&i| !fixed[i]) {
            w[i] += alpha * (target[i] - w[i]);
        }
        if let Some(i) = blocking {
            w[i] = if (w[i] - lo[i]).abs() <= (hi[i] - w[i]).abs() {
                lo[i]
            } else {
                hi[i]
            };
            fixed[i] = true;
            continue;
        }
        // At the free-set optimum: release a bound whose gradient points inside.
        let grad = h * w - b;
        let release = (0..D)
            .filter(|&i| fixed[i])
            .filter(|&i| (w[i] <= lo[i] && grad[i] < 0.0) || (w[i] >= hi[i] && grad[i] > 0.0))
            .max_by(|&i, &j| grad[i].abs().total_cmp(&grad[j].abs()));
        match release {
            Some(i) => fixed[i] = false,
            None => return w,
        }
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_qp_matches_brute_force_on_a_small_problem() {
        // min ½ wᵀ H w − bᵀ w on [0, 1]²: compare with a fine grid.
        let h = nalgebra::Matrix2::new(2.0, 0.5, 0.5, 1.0);
        let b = nalgebra::Vector2::new(3.0, -0.5);
        let (lo, hi) = (nalgebra::Vector2::zeros(), nalgebra::Vector2::repeat(1.0));
        let w = bounded_quadratic_min(&h, &b, &lo, &hi, nalgebra::Vector2::new(0.5, 0.5));
        let f = |x: f64, y: f64| 0.5 * (2.0 * x * x + x * y + y * y) - 3.0 * x + 0.5 * y;
        let mut best = (f64::INFINITY, 0.0, 0.0);
        for i in 0..=1000 {
            for j in 0..=1000 {
                let (x, y) = (i as f64 / 1000.0, j as f64 / 1000.0);
                if f(x, y) < best.0 {
                    best = (f(x, y), x, y);
                }
            }
        }
        assert!(
            (w[0] - best.1).abs() < 2e-3 && (w[1] - best.2).abs() < 2e-3,
            "{w} vs {best:?}"
        );
        assert!(f(w[0], w[1]) <= best.0 + 1e-12);
    }
}

#[cfg(test)]
mod buffer_tests {
    use super::*;

    #[test]
    fn the_buffer_keeps_the_last_m_transitions() {
        let mut c = Critic::new(
            CriticSettings {
                buffer: 5,
                ..CriticSettings::default()
            },
            [1.0; NZ],
            [0.0; NZ],
        );
        for k in 0..20 {
            c.observe(&[k as f64; NZ], k as f64);
            assert_eq!(c.transitions(), k.min(5), "after {} samples", k + 1);
        }
    }
}
