//! Exact box-constrained quadratic minimisation for the diagonal critic's refit.

use nalgebra::{SMatrix, SVector};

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
