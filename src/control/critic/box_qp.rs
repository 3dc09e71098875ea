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
        let mut factor = [[0.0; D]; D];
        for (c, col) in factor.iter_mut().enumerate() {
            if fixed[c] {
                col[c] = 1.0;
                continue;
            }
            for (r, v) in col.iter_mut().enumerate() {
                if !fixed[r] {
                    *v = h[(r, c)];
                }
            }
        }
        let rhs = SVector::<f64, D>::from_fn(|i, _| {
            if fixed[i] {
                return w[i];
            }
            // Σ over the fixed j of h_ij w_j, in order from −0 (as `Iterator::sum` does).
            let mut held = -0.0;
            for j in 0..D {
                if fixed[j] {
                    held += h[(i, j)] * w[j];
                }
            }
            b[i] - held
        });
        if !cholesky(&mut factor) {
            return w;
        }
        let target = SVector::<f64, D>::from(cholesky_solve(&factor, rhs.into()));
        // Step toward the Newton point, stopping at the first bound.
        let mut alpha: f64 = 1.0;
        let mut blocking = None;
        for i in 0..D {
            if fixed[i] {
                continue;
            }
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
        for i in 0..D {
            if !fixed[i] {
                w[i] += alpha * (target[i] - w[i]);
            }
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
        // The largest such gradient; the last of equal ones.
        let mut release: Option<usize> = None;
        for i in 0..D {
            let inward = (w[i] <= lo[i] && grad[i] < 0.0) || (w[i] >= hi[i] && grad[i] > 0.0);
            if fixed[i]
                && inward
                && release.is_none_or(|r| grad[i].abs().total_cmp(&grad[r].abs()).is_ge())
            {
                release = Some(i);
            }
        }
        match release {
            Some(i) => fixed[i] = false,
            None => return w,
        }
    }
    w
}

/// Overwrites the lower triangle of `a` (columns: `a[c][r]` is row r, column c) with its
/// Cholesky factor L, `a = L Lᵀ`; false if a pivot is not positive. The arithmetic is
/// nalgebra's `Cholesky::new`, operation for operation (its column updates `y ← y + (−l)·x`
/// and its divisions by the pivot), on fixed arrays instead of its generic column views:
/// the same factor to the bit, without their per-column overhead.
fn cholesky<const D: usize>(a: &mut [[f64; D]; D]) -> bool {
    for j in 0..D {
        let (done, rest) = a.split_at_mut(j);
        let col_j = &mut rest[0];
        // Entry i of column j takes `+= (−l_jk) l_ik` for k = 0, 1, …, j − 1 in order, as in
        // nalgebra's column-by-column updates; here four rows at a time are carried in
        // registers through the k loop (the same operations on each entry, in the same
        // order, without a pass over the column per k).
        let mut i = j;
        while i + 4 <= D {
            let mut acc = [col_j[i], col_j[i + 1], col_j[i + 2], col_j[i + 3]];
            for col_k in done.iter() {
                let factor = -col_k[j];
                for (m, a) in acc.iter_mut().enumerate() {
                    *a += factor * col_k[i + m];
                }
            }
            col_j[i..i + 4].copy_from_slice(&acc);
            i += 4;
        }
        for r in i..D {
            let mut acc = col_j[r];
            for col_k in done.iter() {
                acc += -col_k[j] * col_k[r];
            }
            col_j[r] = acc;
        }
        let pivot = col_j[j];
        // nalgebra refuses a zero pivot and one whose square root is not real.
        if pivot.is_nan() || pivot <= 0.0 {
            return false;
        }
        let denom = pivot.sqrt();
        col_j[j] = denom;
        for v in &mut col_j[j + 1..] {
            *v /= denom;
        }
    }
    true
}

/// `x` with `L Lᵀ x = b` for the factor of [`cholesky`]: nalgebra's `Cholesky::solve`,
/// operation for operation (forward substitution by column updates; back substitution by
/// its dot product, eight interleaved partial sums and then the tail in order).
fn cholesky_solve<const D: usize>(l: &[[f64; D]; D], mut b: [f64; D]) -> [f64; D] {
    for i in 0..D {
        let coeff = b[i] / l[i][i];
        b[i] = coeff;
        for k in i + 1..D {
            b[k] += -coeff * l[i][k];
        }
    }
    for i in (0..D).rev() {
        let (x, y) = (&l[i][i + 1..], &b[i + 1..]);
        let mut acc = [0.0; 8];
        let mut k = 0;
        while x.len() - k >= 8 {
            for (m, a) in acc.iter_mut().enumerate() {
                *a += x[k + m] * y[k + m];
            }
            k += 8;
        }
        let mut dot = 0.0;
        for m in 0..4 {
            dot += acc[m] + acc[m + 4];
        }
        for m in k..x.len() {
            dot += x[m] * y[m];
        }
        b[i] = (b[i] - dot) / l[i][i];
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cholesky_and_its_solve_are_nalgebras_to_the_bit() {
        // Symmetric positive definite 15 × 15 problems spanning the critic's scales, with
        // and without rows pinned to the identity (the active set's fixed variables).
        let mut seed = 7u64;
        let mut uniform = move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for case in 0..200 {
            let g = SMatrix::<f64, 15, 15>::from_fn(|_, _| uniform());
            let scale =
                SVector::<f64, 15>::from_fn(|i, _| 10f64.powi((i as i32 * 7 + case) % 9 - 4));
            let spd = g * g.transpose() + SMatrix::<f64, 15, 15>::identity() * 0.01;
            let fixed: [bool; 15] =
                std::array::from_fn(|i| case % 3 == 0 && (i * 5 + case as usize).is_multiple_of(4));
            let m = SMatrix::<f64, 15, 15>::from_fn(|r, c| match (fixed[r], fixed[c]) {
                (false, false) => spd[(r, c)] * scale[r] * scale[c],
                (true, true) if r == c => 1.0,
                _ => 0.0,
            });
            let b = SVector::<f64, 15>::from_fn(|_, _| uniform() * 100.0);
            let theirs = m.cholesky().expect("positive definite");
            let mut ours = m.data.0;
            assert!(cholesky(&mut ours));
            for c in 0..15 {
                for r in c..15 {
                    assert_eq!(
                        ours[c][r].to_bits(),
                        theirs.l_dirty()[(r, c)].to_bits(),
                        "{case}: L[{r},{c}]"
                    );
                }
            }
            let x = cholesky_solve(&ours, b.into());
            let x_theirs = theirs.solve(&b);
            for i in 0..15 {
                assert_eq!(x[i].to_bits(), x_theirs[i].to_bits(), "{case}: x[{i}]");
            }
        }
        let mut singular = [[0.0; 2]; 2];
        assert!(!cholesky(&mut singular));
        let mut indefinite = [[1.0, 2.0], [2.0, 1.0]];
        assert!(!cholesky(&mut indefinite));
    }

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
