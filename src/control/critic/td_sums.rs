//! Running sums over the replay buffer that give the diagonal critic's TD normal equations
//! without a pass over the buffer:
//!
//! ```text
//! H = Σ φ φᵀ,  C = Σ φ φ′ᵀ,  b_r = Σ φ r
//! ```
//!
//! over the buffered transitions `(φ, r, φ′)`, so that `Σ φ (r + γ φ′ᵀ w) = b_r + γ C w`
//! for any target weights `w`. A transition that enters is added and one that leaves is
//! subtracted: a tick costs two 15 × 15 outer products instead of M. The sums are
//! recomputed exactly from the buffer every M changes, so round-off from the subtractions
//! cannot accumulate. (The TD loss is not expanded in sums: its terms are ~10¹⁴ times the
//! residual at a good fit, and the expansion cancels to noise.)

use nalgebra::{SMatrix, SVector};

use super::NZ;

type Mat = SMatrix<f64, NZ, NZ>;
type Vec15 = SVector<f64, NZ>;

/// Entries of H's upper triangle, of C, of `b_r`, and of all three.
const NH: usize = NZ * (NZ + 1) / 2;
const NC: usize = NZ * NZ;
const NS: usize = NH + NC + NZ;

/// The sums (see the module docs), flat: H's upper triangle column by column (entry
/// (i, j), i ≤ j, at `j (j + 1) / 2 + i`), then C column by column (at `NH + j NZ + i`),
/// then `b_r`, so that a change is one pass over one array.
#[derive(Clone, Debug, PartialEq)]
pub struct TdSums {
    sum: [f64; NS],
    // Neumaier compensations of each entry: an entry's subtractions leave no round-off
    // larger than its own last bit.
    err: [f64; NS],
    changes: usize,
}

impl Default for TdSums {
    fn default() -> Self {
        Self {
            sum: [0.0; NS],
            err: [0.0; NS],
            changes: 0,
        }
    }
}

impl TdSums {
    /// The sums over `pairs` `(φ, r, φ′)`, computed afresh.
    pub fn over(pairs: impl Iterator<Item = ([f64; NZ], f64, [f64; NZ])>) -> Self {
        let mut s = Self::default();
        for (p, r, pn) in pairs {
            s.add(&p, r, &pn, 1.0);
        }
        s.changes = 0;
        s
    }

    /// Adds (`sign` = 1) or subtracts (`sign` = −1) one transition: entry (i, j) of H gets
    /// `(pᵢ s) pⱼ`, of C `(pᵢ s) p′ⱼ`, and `b_r`'s entry i `(pᵢ s) r`. H is symmetric to the
    /// bit (`(pᵢ s) pⱼ = (pⱼ s) pᵢ` exactly for s = ±1): only its upper triangle is summed,
    /// and `h()` mirrors it.
    pub fn add(&mut self, p: &[f64; NZ], r: f64, pn: &[f64; NZ], sign: f64) {
        let ps: [f64; NZ] = std::array::from_fn(|i| p[i] * sign);
        let mut x = [0.0; NS];
        let (xh, rest) = x.split_at_mut(NH);
        let (xc, xb) = rest.split_at_mut(NC);
        let mut k = 0;
        for j in 0..NZ {
            for (v, q) in xh[k..=k + j].iter_mut().zip(&ps) {
                *v = q * p[j];
            }
            k += j + 1;
        }
        for (col, pnj) in xc.chunks_exact_mut(NZ).zip(pn) {
            for (v, q) in col.iter_mut().zip(&ps) {
                *v = q * pnj;
            }
        }
        for (v, q) in xb.iter_mut().zip(&ps) {
            *v = q * r;
        }
        for ((s, e), x) in self.sum.iter_mut().zip(self.err.iter_mut()).zip(&x) {
            compensated_add(s, e, *x);
        }
        self.changes += 1;
    }

    /// Changes since the sums were last computed afresh.
    pub fn changes(&self) -> usize {
        self.changes
    }

    /// `Σ φ φᵀ`.
    pub fn h(&self) -> Mat {
        Mat::from_fn(|i, j| {
            let (i, j) = (i.min(j), i.max(j));
            let k = j * (j + 1) / 2 + i;
            self.sum[k] + self.err[k]
        })
    }

    /// `Σ φ φ′ᵀ`.
    fn c(&self) -> Mat {
        Mat::from_fn(|i, j| self.sum[NH + j * NZ + i] + self.err[NH + j * NZ + i])
    }

    /// `Σ φ r`.
    fn b_r(&self) -> Vec15 {
        Vec15::from_fn(|i, _| self.sum[NH + NC + i] + self.err[NH + NC + i])
    }

    /// `Σ φ (r + γ φ′ᵀ w_target)`: the right-hand side of the normal equations.
    pub fn rhs(&self, gamma: f64, w_target: &[f64; NZ]) -> Vec15 {
        self.b_r() + self.c() * Vec15::from(*w_target) * gamma
    }
}

/// Adds `x` to the sum `s` with its running compensation `e` (compensated summation: the
/// true sum is `s + e`). The rounding error of `s + x` is taken exactly by Knuth's
/// branch-free two-sum; it is the same number Neumaier's branch on `|s| ≥ |x|` takes (both
/// are exact for finite values), so the sums are Neumaier's to the bit.
#[inline(always)]
fn compensated_add(s: &mut f64, e: &mut f64, x: f64) {
    let t = *s + x;
    let x_part = t - *s;
    *e += (*s - (t - x_part)) + (x - x_part);
    *s = t;
}

#[cfg(test)]
mod tests {
    use super::*;

    fn phi(k: usize) -> [f64; NZ] {
        // Features spanning the critic's magnitudes (rad² ~ 1e-4 to N² ~ 1e4).
        std::array::from_fn(|i| {
            let scale = 10f64.powi(i as i32 % 9 - 4);
            scale * (1.0 + ((k * 7 + i * 13) as f64 * 0.61).sin())
        })
    }

    #[test]
    fn the_two_sum_takes_neumaiers_compensation_to_the_bit() {
        // Neumaier's variant: Fast2Sum with the larger term first.
        let neumaier = |s: &mut f64, e: &mut f64, x: f64| {
            let t = *s + x;
            *e += if s.abs() >= x.abs() {
                (*s - t) + x
            } else {
                (x - t) + *s
            };
            *s = t;
        };
        let (mut a, mut b) = ((0.0, 0.0), (0.0, 0.0));
        for k in 0..20_000i32 {
            // Terms of both signs over 16 decades, so each branch is taken and cancels.
            let x = (k as f64 * 0.37).sin() * 10f64.powi(k % 17 - 8);
            neumaier(&mut a.0, &mut a.1, x);
            compensated_add(&mut b.0, &mut b.1, x);
            assert_eq!(
                (a.0.to_bits(), a.1.to_bits()),
                (b.0.to_bits(), b.1.to_bits()),
                "{k}"
            );
        }
        assert!(a.1 != 0.0);
    }

    #[test]
    fn adding_then_subtracting_matches_the_sums_afresh() {
        let mut s = TdSums::default();
        for k in 0..2000 {
            s.add(&phi(k), k as f64 * 0.01, &phi(k + 1), 1.0);
            if k >= 300 {
                let j = k - 300;
                s.add(&phi(j), j as f64 * 0.01, &phi(j + 1), -1.0);
            }
        }
        let fresh = TdSums::over((1700..2000).map(|k| (phi(k), k as f64 * 0.01, phi(k + 1))));
        let close = |a: &Mat, b: &Mat| {
            a.iter()
                .zip(b.iter())
                .all(|(x, y)| (x - y).abs() <= 1e-9 * y.abs().max(1e-12))
        };
        assert!(close(&s.h(), &fresh.h()));
        assert!(close(&s.c(), &fresh.c()));
        let d = |a: &Vec15, b: &Vec15| (a - b).amax() <= 1e-9 * b.amax();
        assert!(d(&s.b_r(), &fresh.b_r()));
        let w: [f64; NZ] = std::array::from_fn(|i| 0.3 + i as f64);
        assert!(d(&s.rhs(0.9, &w), &fresh.rhs(0.9, &w)));
    }
}
