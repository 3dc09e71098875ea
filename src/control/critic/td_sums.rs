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

/// The sums (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct TdSums {
    h: Mat,
    c: Mat,
    b_r: Vec15,
    // Neumaier compensations of each sum: an entry's subtractions leave no round-off
    // larger than its own last bit.
    h_err: Mat,
    c_err: Mat,
    b_err: Vec15,
    changes: usize,
}

impl Default for TdSums {
    fn default() -> Self {
        Self {
            h: Mat::zeros(),
            c: Mat::zeros(),
            b_r: Vec15::zeros(),
            h_err: Mat::zeros(),
            c_err: Mat::zeros(),
            b_err: Vec15::zeros(),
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

    /// Adds (`sign` = 1) or subtracts (`sign` = −1) one transition.
    pub fn add(&mut self, p: &[f64; NZ], r: f64, pn: &[f64; NZ], sign: f64) {
        let ps: [f64; NZ] = std::array::from_fn(|i| p[i] * sign);
        // Column by column (nalgebra stores columns contiguously): entry (i, j) gets
        // `(pᵢ s) pⱼ` for H and `(pᵢ s) p′ⱼ` for C. H is symmetric to the bit
        // (`(pᵢ s) pⱼ = (pⱼ s) pᵢ` exactly for s = ±1): only its upper triangle is summed,
        // and `h()` mirrors it.
        let (h, h_err) = (self.h.as_mut_slice(), self.h_err.as_mut_slice());
        let (c, c_err) = (self.c.as_mut_slice(), self.c_err.as_mut_slice());
        for j in 0..NZ {
            let col = j * NZ;
            let (hc, hc_err) = (&mut h[col..=col + j], &mut h_err[col..=col + j]);
            for ((s, e), x) in hc.iter_mut().zip(hc_err.iter_mut()).zip(&ps) {
                compensated_add(s, e, x * p[j]);
            }
            let (cc, cc_err) = (&mut c[col..col + NZ], &mut c_err[col..col + NZ]);
            for ((s, e), x) in cc.iter_mut().zip(cc_err.iter_mut()).zip(&ps) {
                compensated_add(s, e, x * pn[j]);
            }
        }
        for i in 0..NZ {
            compensated_add(&mut self.b_r[i], &mut self.b_err[i], ps[i] * r);
        }
        self.changes += 1;
    }

    /// Changes since the sums were last computed afresh.
    pub fn changes(&self) -> usize {
        self.changes
    }

    /// `Σ φ φᵀ`.
    pub fn h(&self) -> Mat {
        let upper = self.h + self.h_err;
        Mat::from_fn(|i, j| upper[(i.min(j), i.max(j))])
    }

    /// `Σ φ (r + γ φ′ᵀ w_target)`: the right-hand side of the normal equations.
    pub fn rhs(&self, gamma: f64, w_target: &[f64; NZ]) -> Vec15 {
        (self.b_r + self.b_err) + (self.c + self.c_err) * Vec15::from(*w_target) * gamma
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
        assert!(close(&(s.c + s.c_err), &(fresh.c + fresh.c_err)));
        let d = |a: &Vec15, b: &Vec15| (a - b).amax() <= 1e-9 * b.amax();
        assert!(d(&(s.b_r + s.b_err), &(fresh.b_r + fresh.b_err)));
        let w: [f64; NZ] = std::array::from_fn(|i| 0.3 + i as f64);
        assert!(d(&s.rhs(0.9, &w), &fresh.rhs(0.9, &w)));
    }
}
