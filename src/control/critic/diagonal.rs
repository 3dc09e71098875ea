//! The diagonal critic (the paper's experiments): a diagonal quadratic Q-function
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

use nalgebra::{SMatrix, SVector};

use super::box_qp::bounded_quadratic_min;
use super::replay::Replay;
use super::saved::SavedCritic;
use super::td_sums::TdSums;
use super::{features, relative_change, CriticReport, CriticSettings, NZ};

/// The diagonal critic: weights and replay buffer.
#[derive(Clone, Debug)]
pub struct Diagonal {
    settings: CriticSettings,
    w: [f64; NZ],
    lower: [f64; NZ],
    upper: [f64; NZ],
    running: [f64; NZ],
    replay: Replay,
    sums: TdSums,
    updates: usize,
    /// `w_prev` of the last update: the TD residual it reports is `td_rms(w, w_prev)`,
    /// computed when a report is asked for (telemetry only; the weights never read it).
    residual_target: Option<[f64; NZ]>,
    w_initial: [f64; NZ],
    td_residual_first: f64,
}

impl Diagonal {
    /// A critic with initial weights `w0` (clamped to the bounds; inactive features zeroed).
    /// `running` holds the running cost's weights on `z`: the lower bounds are
    /// `max(w_min, running)` with `floor_at_running_cost` (else `w_min`), the upper ones
    /// `w_max_relative · running` where that is set and the running weight is > 0 (else
    /// `w_max`).
    pub fn new(settings: CriticSettings, w0: [f64; NZ], running: [f64; NZ]) -> Self {
        let n = settings.features.len();
        let upper: [f64; NZ] = std::array::from_fn(|k| match settings.w_max_relative {
            Some(rel) if running[k] > 0.0 => rel * running[k],
            _ => settings.w_max,
        });
        let floor = if settings.floor_at_running_cost {
            running
        } else {
            [0.0; NZ]
        };
        let lower: [f64; NZ] = std::array::from_fn(|k| settings.w_min.max(floor[k]).min(upper[k]));
        let w = std::array::from_fn(|k| {
            if k < n {
                w0[k].clamp(lower[k], upper[k])
            } else {
                0.0
            }
        });
        Self {
            replay: Replay::new(settings.buffer),
            sums: TdSums::default(),
            settings,
            w,
            lower,
            upper,
            running,
            updates: 0,
            residual_target: None,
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
            td_residual: self
                .residual_target
                .map_or(0.0, |w_prev| self.td_rms(&self.w, &w_prev)),
            buffer_fill: self.transitions(),
            updates: self.updates,
            initial_weights: self.w_initial,
            td_residual_first: self.td_residual_first,
            latest: self.replay.latest().copied(),
            parameter_change: relative_change(&self.w, &self.w_initial),
        }
    }

    /// Replaces the weights by saved ones (clamped to the bounds like initial weights).
    pub fn restore(&mut self, saved: &SavedCritic) -> Result<(), super::saved::CriticFileError> {
        let w = saved.diagonal_weights()?;
        *self = Diagonal::new(self.settings.clone(), w, self.running);
        Ok(())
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
        if !self.settings.learn {
            self.replay.push(z, cost, continues);
            return;
        }
        let set = self.settings.features;
        let sums = &mut self.sums;
        self.replay
            .push_tracked(z, cost, continues, &mut |(z, r, zn), entered| {
                let sign = if entered { 1.0 } else { -1.0 };
                sums.add(&features(z, set), r, &features(zn, set), sign);
            });
        // Afresh every M changes: the subtractions' round-off cannot build up.
        if self.sums.changes() >= self.settings.buffer {
            self.resum();
        }
    }

    /// Transitions in the buffer.
    pub fn transitions(&self) -> usize {
        self.replay.transitions()
    }

    /// Recomputes the running sums from the buffer (they are also recomputed every M
    /// changes; for checks of the incremental sums).
    pub fn resum(&mut self) {
        self.sums = TdSums::over(self.pairs());
    }

    /// `(φ_k, r_k, φ_{k+1})` of every buffered transition.
    fn pairs(&self) -> impl Iterator<Item = ([f64; NZ], f64, [f64; NZ])> + '_ {
        let set = self.settings.features;
        self.replay
            .pairs()
            .map(move |(z, r, zn)| (features(z, set), r, features(zn, set)))
    }

    /// RMS TD residual over the buffer, `√(2 · td_loss / M)`.
    fn td_rms(&self, w: &[f64; NZ], w_target: &[f64; NZ]) -> f64 {
        (2.0 * self.td_loss(w, w_target) / self.transitions() as f64).sqrt()
    }

    /// `½ Σ e_k(w)²` with the target built from `w_target`: one pass over the samples, each
    /// sample's features and its two products formed once (a transition's `φ′ᵀ w_target`
    /// is the next sample's), the same arithmetic as summing over the pairs.
    pub fn td_loss(&self, w: &[f64; NZ], w_target: &[f64; NZ]) -> f64 {
        let (g, set) = (self.settings.gamma, self.settings.features);
        let mut previous: Option<(f64, f64)> = None; // (φᵀ w, r) of the sample before
        let mut sum = -0.0;
        for (z, r, continues) in self.replay.samples() {
            let p = features(z, set);
            if let (true, Some((pw, pr))) = (continues, previous) {
                sum += (pw - pr - g * dot(&p, w_target)).powi(2);
            }
            previous = Some((dot(&p, w), r));
        }
        0.5 * sum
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
        // on the first n features, from the running sums (inactive features are 0 in
        // them; fixed-size: an update allocates nothing).
        let mut h = self.sums.h();
        let mut b = self.sums.rhs(g, &w_prev);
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
        let hi = SVector::<f64, NZ>::from_fn(|i, _| pinned(i, self.upper[i]) * s[i]);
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
            self.w[i] = (ws[i] / s[i]).clamp(self.lower[i], self.upper[i]);
        }
        self.updates += 1;
        self.residual_target = Some(w_prev);
        true
    }
}

fn dot(a: &[f64; NZ], b: &[f64; NZ]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The reported TD residual is the pass over the buffer at the last update's weights
    /// against the weights before it, to the bit, tick after tick while the buffer fills
    /// and wraps (it is computed when the report is asked for, not in the update).
    #[test]
    fn the_reported_residual_is_that_of_the_last_update() {
        let settings = CriticSettings {
            buffer: 40,
            warmup: 10,
            gamma: 0.5,
            ..CriticSettings::default()
        };
        let running = [1.0; NZ];
        let mut c = Diagonal::new(settings, [2.0; NZ], running);
        assert_eq!(c.report().td_residual, 0.0, "no update yet");
        let mut updates = 0;
        for k in 0..200 {
            let z: [f64; NZ] = std::array::from_fn(|i| ((k * (i + 2)) as f64 * 0.37).sin());
            c.push(&z, 0.5 + (k as f64 * 0.1).cos().abs(), k % 57 != 0);
            let w_prev = c.w;
            if c.update() {
                updates += 1;
                let plain = c.td_rms(&c.w, &w_prev);
                assert!(plain > 0.0, "tick {k}");
                assert_eq!(
                    c.report().td_residual.to_bits(),
                    plain.to_bits(),
                    "tick {k}"
                );
            }
        }
        assert!(updates > 150, "{updates} updates");
    }
}
