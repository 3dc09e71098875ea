//! Adam (Kingma & Ba, 2015) over a flat parameter vector:
//!
//! ```text
//! m ← β₁ m + (1 − β₁) g,   v ← β₂ v + (1 − β₂) g²,
//! θ ← θ − α m̂ / (√v̂ + ε),  m̂ = m / (1 − β₁ᵗ),  v̂ = v / (1 − β₂ᵗ)
//! ```

/// First-moment decay β₁.
const BETA1: f64 = 0.9;
/// Second-moment decay β₂.
const BETA2: f64 = 0.999;
/// ε.
const EPSILON: f64 = 1e-8;

/// The optimiser's moments (allocated once).
#[derive(Clone, Debug)]
pub struct Adam {
    rate: f64,
    m: Vec<f64>,
    v: Vec<f64>,
    steps: i32,
}

impl Adam {
    /// Adam with step size `rate` for `n` parameters.
    pub fn new(n: usize, rate: f64) -> Self {
        Self {
            rate,
            m: vec![0.0; n],
            v: vec![0.0; n],
            steps: 0,
        }
    }

    /// One step of `theta` along the gradient `grad`.
    pub fn step(&mut self, theta: &mut [f64], grad: &[f64]) {
        self.steps = self.steps.saturating_add(1);
        let c1 = 1.0 - BETA1.powi(self.steps);
        let c2 = 1.0 - BETA2.powi(self.steps);
        for (((t, g), m), v) in theta.iter_mut().zip(grad).zip(&mut self.m).zip(&mut self.v) {
            *m = BETA1 * *m + (1.0 - BETA1) * g;
            *v = BETA2 * *v + (1.0 - BETA2) * g * g;
            *t -= self.rate * (*m / c1) / ((*v / c2).sqrt() + EPSILON);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn minimises_a_badly_scaled_quadratic() {
        // f = ½ Σ cᵢ (θᵢ − 1)² with curvatures spanning 1e-4 … 1e4.
        let c = [1e-4, 1.0, 1e4];
        let mut theta = [0.0; 3];
        let mut adam = Adam::new(3, 0.05);
        for _ in 0..2000 {
            let g: Vec<f64> = (0..3).map(|i| c[i] * (theta[i] - 1.0)).collect();
            adam.step(&mut theta, &g);
        }
        for t in theta {
            assert!((t - 1.0).abs() < 1e-2, "{theta:?}");
        }
    }
}
