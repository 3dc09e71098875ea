//! The Riccati recursion's per-stage pieces: a stage in its compact form (only its stance
//! forces and the nonzeros of its matrices), the small dense Cholesky kernels on it, and the
//! backward, forward and factorisation passes of one stage, specialised on the stage's
//! number of stance-force entries.

use super::*;
use crate::model::legs;

/// A stage in its compact form, built once per solve.
#[derive(Clone, Debug)]
pub(super) struct Compact {
    /// Stance-force entries of the stage (3 per stance foot).
    pub(super) nu: usize,
    /// Full force index of each compact entry.
    pub(super) cols: [usize; NU],
    /// `B` restricted to the stance columns: `b[row][j]`.
    pub(super) b: XbyU,
    /// Rows of `B` that are not zero.
    pub(super) brows: [usize; NX],
    pub(super) nbrows: usize,
    /// Nonzeros `(row, col, value)` of `A − I`.
    /// (a vector whose capacity is kept between solves: no allocation after the first).
    pub(super) e: Vec<(usize, usize, f64)>,
    /// `R` and `r` on the stance entries.
    pub(super) r: UbyU,
    pub(super) r_lin: UVec,
    /// `diag(Q)` when `Q` is diagonal (the running cost and the diagonal critic).
    pub(super) q_diag: Option<XVec>,
    /// `S` on the stance columns, `s[row][j]`, when it is not zero.
    pub(super) s: Option<XbyU>,
}

impl Default for Compact {
    fn default() -> Self {
        Self {
            nu: 0,
            cols: [0; NU],
            b: [[0.0; NU]; NX],
            brows: [0; NX],
            nbrows: 0,
            e: Vec::new(),
            r: [[0.0; NU]; NU],
            r_lin: ZERO_U,
            q_diag: None,
            s: None,
        }
    }
}

impl Compact {
    pub(super) fn build(&mut self, st: &Stage) {
        self.nu = 0;
        for leg in 0..NLEGS {
            if st.stance[leg] {
                for k in 0..3 {
                    self.cols[self.nu] = legs::index(leg, k);
                    self.nu += 1;
                }
            }
        }
        let nu = self.nu;
        self.nbrows = 0;
        for row in 0..NX {
            let mut any = false;
            for j in 0..nu {
                let v = st.b[(row, self.cols[j])];
                self.b[row][j] = v;
                any |= v != 0.0;
            }
            if any {
                self.brows[self.nbrows] = row;
                self.nbrows += 1;
            }
        }
        self.e.clear();
        for row in 0..NX {
            for col in 0..NX {
                let v = st.a[(row, col)] - if row == col { 1.0 } else { 0.0 };
                if v != 0.0 {
                    self.e.push((row, col, v));
                }
            }
        }
        let any_s = (0..nu).any(|j| (0..NX).any(|r| st.s[(r, self.cols[j])] != 0.0));
        self.s = any_s.then(|| {
            let mut s: XbyU = [[0.0; NU]; NX];
            for (r, row) in s.iter_mut().enumerate() {
                for j in 0..nu {
                    row[j] = st.s[(r, self.cols[j])];
                }
            }
            s
        });
        let diagonal = (0..NX).all(|r| (0..NX).all(|c| r == c || st.q[(r, c)] == 0.0));
        self.q_diag = diagonal.then(|| std::array::from_fn(|k| st.q[(k, k)]));
        for j in 0..nu {
            self.r_lin[j] = st.r_lin[self.cols[j]];
            for k in 0..nu {
                self.r[j][k] = st.r[(self.cols[j], self.cols[k])];
            }
        }
    }

    /// `y = A x`.
    pub(super) fn a_times(&self, x: &XVec) -> XVec {
        let mut y = *x;
        for &(r, c, v) in &self.e {
            y[r] += v * x[c];
        }
        y
    }

    /// `y = Aᵀ x`.
    pub(super) fn at_times(&self, x: &XVec) -> XVec {
        let mut y = *x;
        for &(r, c, v) in &self.e {
            y[c] += v * x[r];
        }
        y
    }

    /// `y = B u` (compact `u`).
    pub(super) fn b_times(&self, u: &UVec) -> XVec {
        let mut y = [0.0; NX];
        for &row in &self.brows[..self.nbrows] {
            y[row] = (0..self.nu).map(|j| self.b[row][j] * u[j]).sum();
        }
        y
    }

    /// `y = Bᵀ x` (compact `y`).
    pub(super) fn bt_times(&self, x: &XVec) -> UVec {
        let mut y = ZERO_U;
        for &row in &self.brows[..self.nbrows] {
            for j in 0..self.nu {
                y[j] += self.b[row][j] * x[row];
            }
        }
        y
    }
}

/// Per-stage interior-point data: slacks and multipliers of the foot rows (compact foot
/// order: the stage's stance feet in leg order).
#[derive(Clone, Copy, Debug)]
pub(super) struct Rows {
    pub(super) s: [f64; MAX_ROWS],
    pub(super) lambda: [f64; MAX_ROWS],
}

impl Default for Rows {
    fn default() -> Self {
        Self {
            s: [0.0; MAX_ROWS],
            lambda: [0.0; MAX_ROWS],
        }
    }
}

/// Per-stage factorisation of the Newton system: the Cholesky factor `L` of `H_uu` (lower,
/// compact) and `Y = L⁻¹ H_ux` (`nu × 12`). The feedback is `K = −L⁻ᵀ Y`, never formed:
/// `K Δx = −L⁻ᵀ (Y Δx)`, `Kᵀ h = −Yᵀ (L⁻¹ h)` and `Kᵀ H_ux = −Yᵀ Y`.
#[derive(Clone, Copy, Debug)]
pub(super) struct Factor {
    pub(super) l: UbyU,
    pub(super) y: UbyX,
}

impl Default for Factor {
    fn default() -> Self {
        Self {
            l: [[0.0; NU]; NU],
            y: [[0.0; NX]; NU],
        }
    }
}

/// In-place Cholesky `H = L Lᵀ` of the leading `n × n` block; false if not positive definite.
pub(super) fn cholesky(h: &mut UbyU, n: usize) -> bool {
    for j in 0..n {
        let mut d = h[j][j];
        for k in 0..j {
            d -= h[j][k] * h[j][k];
        }
        if !(d > 0.0 && d.is_finite()) {
            return false;
        }
        let d = d.sqrt();
        h[j][j] = d;
        for i in j + 1..n {
            let mut v = h[i][j];
            for k in 0..j {
                v -= h[i][k] * h[j][k];
            }
            h[i][j] = v / d;
        }
    }
    true
}

/// Solves `L x = b` in place on the first `n` entries.
pub(super) fn lower_solve(l: &UbyU, n: usize, x: &mut UVec) {
    for i in 0..n {
        let mut v = x[i];
        for k in 0..i {
            v -= l[i][k] * x[k];
        }
        x[i] = v / l[i][i];
    }
}

/// Solves `Lᵀ x = b` in place on the first `n` entries.
pub(super) fn upper_solve(l: &UbyU, n: usize, x: &mut UVec) {
    for i in (0..n).rev() {
        let mut v = x[i];
        for k in i + 1..n {
            v -= l[k][i] * x[k];
        }
        x[i] = v / l[i][i];
    }
}

/// Backward pass of one Newton solve at a stage: `h = ρ + Bᵀ p`, the feed-forward
/// `Δu_ff = −L⁻ᵀ L⁻¹ h`, and `p ← Aᵀ p + Kᵀ h = Aᵀ p − Yᵀ (L⁻¹ h)` (not at the first stage).
pub(super) fn back_stage<const NU: usize>(
    c: &Compact,
    f: &Factor,
    rho: &UVec,
    p: &mut XVec,
    first: bool,
) -> UVec {
    let btp = c.bt_times(p);
    let mut half = ZERO_U;
    for j in 0..NU {
        half[j] = rho[j] + btp[j];
    }
    lower_solve(&f.l, NU, &mut half);
    if !first {
        let mut next = c.at_times(p);
        for j in 0..NU {
            for (col, v) in next.iter_mut().enumerate() {
                *v -= f.y[j][col] * half[j];
            }
        }
        *p = next;
    }
    let mut du = half;
    upper_solve(&f.l, NU, &mut du);
    for v in du.iter_mut().take(NU) {
        *v = -*v;
    }
    du
}

/// Forward pass at a stage: `Δu += K Δx = −L⁻ᵀ (Y Δx)` (not at the first stage), then
/// `Δx ← A Δx + B Δu` (`B Δu` at the first).
pub(super) fn forward_stage<const NU: usize>(
    c: &Compact,
    f: &Factor,
    du: &mut UVec,
    dx: &mut XVec,
    first: bool,
) {
    if first {
        *dx = c.b_times(du);
        return;
    }
    let mut fb = ZERO_U;
    for j in 0..NU {
        fb[j] = (0..NX).map(|col| f.y[j][col] * dx[col]).sum::<f64>();
    }
    upper_solve(&f.l, NU, &mut fb);
    for j in 0..NU {
        du[j] -= fb[j];
    }
    let ax = c.a_times(dx);
    let bu = c.b_times(du);
    for r in 0..NX {
        dx[r] = ax[r] + bu[r];
    }
}

/// One backward Riccati step for a stage with `NU` stance-force entries: factors
/// `H_uu = R + Dᵀ W D + Bᵀ P B` into `f.l`, forms `Y = L⁻¹ H_ux` with `H_ux = (PB)ᵀ A`, and
/// replaces `p` by `Q_{i−1} + Aᵀ P A − Yᵀ Y` (unless this is the first stage; `q_prev` is
/// `Q_{i−1}` with its diagonal when it is diagonal).
pub(super) fn factor_stage<const NU: usize>(
    p: &mut XbyX,
    c: &Compact,
    rows: &Rows,
    f: &mut Factor,
    q_prev: Option<(&Mat, Option<&XVec>)>,
    mu: f64,
) -> bool {
    debug_assert_eq!(c.nu, NU);
    let mut huu = [[0.0; NU]; NU];
    for j in 0..NU {
        for k in 0..NU {
            huu[j][k] = c.r[j][k];
        }
    }
    for foot in 0..NU / 3 {
        let w: [f64; ROWS_PER_FOOT] = std::array::from_fn(|j| {
            let row = ROWS_PER_FOOT * foot + j;
            rows.lambda[row] / rows.s[row]
        });
        let o = 3 * foot;
        huu[o][o] += w[0] + w[1];
        huu[o + 1][o + 1] += w[2] + w[3];
        huu[o + 2][o + 2] += mu * mu * (w[0] + w[1] + w[2] + w[3]) + w[4];
        let xz = mu * (w[1] - w[0]);
        let yz = mu * (w[3] - w[2]);
        huu[o][o + 2] += xz;
        huu[o + 2][o] += xz;
        huu[o + 1][o + 2] += yz;
        huu[o + 2][o + 1] += yz;
    }
    let br = &c.brows[..c.nbrows];
    // PB (12 × NU) over the nonzero rows of B; with a cross term xᵀ S u it becomes PB + S,
    // since H_uu = R + Bᵀ P B + Bᵀ S + Sᵀ B and H_ux = (PB + S)ᵀ A.
    // (Each row is summed in a local accumulator, which stays in registers; every sum
    // keeps its order, so the results are those of the plain loops to the bit.)
    let mut pb = [[0.0; NU]; NX];
    for r in 0..NX {
        let mut acc = [0.0; NU];
        for &t in br {
            let (prt, bt) = (p[r][t], &c.b[t]);
            for j in 0..NU {
                acc[j] += prt * bt[j];
            }
        }
        pb[r] = acc;
    }
    if let Some(s) = &c.s {
        for r in 0..NX {
            for j in 0..NU {
                pb[r][j] += s[r][j];
            }
        }
        for &t in br {
            for j in 0..NU {
                for k in 0..NU {
                    huu[j][k] += s[t][j] * c.b[t][k];
                }
            }
        }
    }
    for (j, row) in huu.iter_mut().enumerate() {
        let mut acc = *row;
        for &t in br {
            let (b, pbt) = (c.b[t][j], &pb[t]);
            for k in 0..NU {
                acc[k] += b * pbt[k];
            }
        }
        *row = acc;
    }
    // A failed factorisation is retried once with a small diagonal shift (round-off on a
    // nearly singular H_uu), as Clarabel regularises its KKT system.
    for j in 0..NU {
        for k in 0..NU {
            f.l[j][k] = huu[j][k];
        }
    }
    if !cholesky(&mut f.l, NU) {
        let shift = 1e-9 * (1.0 + (0..NU).map(|j| huu[j][j].abs()).fold(0.0, f64::max));
        for j in 0..NU {
            for k in 0..NU {
                f.l[j][k] = huu[j][k] + if j == k { shift } else { 0.0 };
            }
        }
        if !cholesky(&mut f.l, NU) {
            return false;
        }
    }
    let Some((q, q_diag)) = q_prev else {
        return true;
    };
    // H_ux = (PB)ᵀ A = (PB)ᵀ + (PB)ᵀ E, kept transposed (`hux[col][j]`, so each nonzero of
    // E adds one contiguous row); then Y = L⁻¹ H_ux (rows of Y in order).
    let mut hux = pb;
    for &(t, col, e) in &c.e {
        let (src, dst) = (pb[t], &mut hux[col]);
        for j in 0..NU {
            dst[j] += e * src[j];
        }
    }
    let y = &mut f.y;
    for j in 0..NU {
        let mut row: XVec = std::array::from_fn(|col| hux[col][j]);
        for k in 0..j {
            let l = f.l[j][k];
            for col in 0..NX {
                row[col] -= l * y[k][col];
            }
        }
        let inv = 1.0 / f.l[j][j];
        for col in 0..NX {
            y[j][col] = row[col] * inv;
        }
    }
    // Aᵀ P A by row operations: AᵀP = P + Eᵀ P, transposed to PA (P symmetric), then
    // Aᵀ (PA) = PA + Eᵀ PA.
    let mut atp = *p;
    for &(t, col, e) in &c.e {
        for c2 in 0..NX {
            atp[col][c2] += e * p[t][c2];
        }
    }
    let pa: XbyX = std::array::from_fn(|r| std::array::from_fn(|c2| atp[c2][r]));
    let mut next = pa;
    for &(t, col, e) in &c.e {
        for c2 in 0..NX {
            next[col][c2] += e * pa[t][c2];
        }
    }
    // P ← Q_{i−1} + Aᵀ P A − Yᵀ Y (a rank-NU update, row by row).
    match q_diag {
        Some(d) => (0..NX).for_each(|r| next[r][r] += d[r]),
        None => {
            for r in 0..NX {
                for c2 in 0..NX {
                    next[r][c2] += q[(r, c2)];
                }
            }
        }
    }
    for (r, row) in next.iter_mut().enumerate() {
        let mut acc = *row;
        for yj in &y[..NU] {
            let yr = yj[r];
            for c2 in 0..NX {
                acc[c2] -= yr * yj[c2];
            }
        }
        *row = acc;
    }
    for r in 0..NX {
        for c2 in r..NX {
            let v = 0.5 * (next[r][c2] + next[c2][r]);
            p[r][c2] = v;
            p[c2][r] = v;
        }
    }
    true
}
