//! Terrain as plain data: what the MuJoCo scene gets at load (`plant/mujoco/terrain.rs`) and
//! what the leg stack queries for footholds, swing paths and the body's height reference —
//! one height function `z = h(x, y)` serves both, so they cannot disagree.
//!
//! Every kind is flat (`z = 0`) for `x < start` (the robot starts at the origin) and runs
//! along +x, ±`half_width` across:
//!
//! - `slope`: a ramp up at `slope_deg` over `slope_length` (horizontal), a flat top of
//!   `top_length`, the same ramp down, flat again.
//! - `steps`: `steps_count` steps up (`steps_height` tall, `steps_depth` deep), a landing of
//!   `top_length`, the same steps down.
//! - `rough`: a seeded smooth random field of amplitude `rough_amplitude` about its mean
//!   (from 0 to 2 × amplitude above the floor, which would hide anything below it) and
//!   wavelength `rough_wavelength` over `rough_length`, faded in and out over one wavelength
//!   at both ends; a MuJoCo heightfield sampled every `rough_wavelength / 8`, interpolated
//!   the same way here.

use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Which terrain.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TerrainKind {
    /// Flat ground at z = 0.
    #[default]
    Flat,
    /// A hill: ramp up, flat top, ramp down.
    Slope,
    /// Steps up, a landing, steps down.
    Steps,
    /// A seeded random heightfield.
    Rough,
}

/// `[terrain]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Terrain {
    /// The kind.
    pub kind: TerrainKind,
    /// Where the feature starts along x (m).
    pub start: f64,
    /// Half its width across (m).
    pub half_width: f64,
    /// Ramp angle (degrees).
    pub slope_deg: f64,
    /// Horizontal length of each ramp (m).
    pub slope_length: f64,
    /// Length of the flat top or landing (m).
    pub top_length: f64,
    /// Height of each step (m).
    pub steps_height: f64,
    /// Depth of each step (m).
    pub steps_depth: f64,
    /// Steps up (and as many down).
    pub steps_count: usize,
    /// Amplitude of the rough field (m).
    pub rough_amplitude: f64,
    /// Wavelength of the rough field (m).
    pub rough_wavelength: f64,
    /// Length of the rough patch (m).
    pub rough_length: f64,
    /// Seed of the rough field (unset: the scenario's seed).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rough_seed: Option<u64>,
    /// The sampled rough field (rows along y, columns along x), filled by [`Terrain::resolve`].
    #[serde(skip)]
    field: Vec<f64>,
}

impl Default for Terrain {
    fn default() -> Self {
        Self {
            kind: TerrainKind::Flat,
            start: 1.0,
            half_width: 1.5,
            slope_deg: 10.0,
            slope_length: 1.0,
            top_length: 1.0,
            steps_height: 0.08,
            steps_depth: 0.3,
            steps_count: 3,
            rough_amplitude: 0.03,
            rough_wavelength: 0.4,
            rough_length: 4.0,
            rough_seed: None,
            field: Vec::new(),
        }
    }
}

/// Random plane waves summed into the rough field.
const WAVES: usize = 24;

impl Terrain {
    /// Whether it is flat ground.
    pub fn is_flat(&self) -> bool {
        self.kind == TerrainKind::Flat
    }

    /// The terrain as text for a cache key: its settings and, for a resolved rough field,
    /// a hash of its heights (the field is not among the serialised settings, and two seeds'
    /// fields under the same settings are different ground).
    pub fn key(&self) -> String {
        let settings = serde_json::to_string(self).unwrap_or_default();
        if self.field.is_empty() {
            return settings;
        }
        let hash = self.field.iter().fold(crate::fnv::START, |h, z| {
            crate::fnv::extend(h, &z.to_bits().to_le_bytes())
        });
        format!("{settings}|field:{hash:016x}")
    }

    /// Samples the rough field (seed: `rough_seed`, else `seed`); a no-op for other kinds.
    pub fn resolve(&mut self, seed: u64) {
        if self.kind != TerrainKind::Rough {
            return;
        }
        let (nx, ny) = self.grid();
        let mut rng = ChaCha8Rng::seed_from_u64(self.rough_seed.unwrap_or(seed));
        let mut uniform = || (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
        let k = 2.0 * std::f64::consts::PI / self.rough_wavelength;
        let waves: Vec<(f64, f64, f64)> = (0..WAVES)
            .map(|_| {
                let angle = 2.0 * std::f64::consts::PI * uniform();
                let phase = 2.0 * std::f64::consts::PI * uniform();
                (k * angle.cos(), k * angle.sin(), phase)
            })
            .collect();
        let dx = self.cell();
        let mut field: Vec<f64> = (0..ny)
            .flat_map(|r| (0..nx).map(move |c| (r, c)))
            .map(|(r, c)| {
                let (x, y) = (c as f64 * dx, r as f64 * dx - self.half_width);
                waves
                    .iter()
                    .map(|(kx, ky, p)| (kx * x + ky * y + p).cos())
                    .sum::<f64>()
            })
            .collect();
        // Normalise to [−1, 1], lift onto the floor ([0, 2 a]: the floor plane at z = 0 would
        // hide anything below it), and fade in and out over one wavelength along x.
        let peak = field.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-12);
        for (i, v) in field.iter_mut().enumerate() {
            let x = (i % nx) as f64 * dx;
            let edge = x.min(self.rough_length - x).max(0.0);
            let fade = (edge / self.rough_wavelength).min(1.0);
            *v = self.rough_amplitude * fade * (1.0 + *v / peak);
        }
        self.field = field;
    }

    /// Grid size `(columns along x, rows along y)` of the rough field.
    pub fn grid(&self) -> (usize, usize) {
        let dx = self.cell();
        (
            (self.rough_length / dx).round() as usize + 1,
            (2.0 * self.half_width / dx).round() as usize + 1,
        )
    }

    /// Spacing of the rough field's samples (m).
    pub fn cell(&self) -> f64 {
        self.rough_wavelength / 8.0
    }

    /// The sampled rough field, row-major (row = y), in metres (empty before `resolve`).
    pub fn field(&self) -> &[f64] {
        &self.field
    }

    /// Ground height at `(x, y)`.
    pub fn height(&self, x: f64, y: f64) -> f64 {
        let u = x - self.start;
        if u <= 0.0 || y.abs() > self.half_width {
            return 0.0;
        }
        match self.kind {
            TerrainKind::Flat => 0.0,
            TerrainKind::Slope => {
                let rise = self.slope_length * self.slope_deg.to_radians().tan();
                let (l, top) = (self.slope_length, self.top_length);
                if u < l {
                    rise * u / l
                } else if u < l + top {
                    rise
                } else if u < 2.0 * l + top {
                    rise * (2.0 * l + top - u) / l
                } else {
                    0.0
                }
            }
            TerrainKind::Steps => {
                let (d, n) = (self.steps_depth, self.steps_count as f64);
                let up = n * d;
                let level = if u < up {
                    (u / d).floor() + 1.0
                } else if u < up + self.top_length {
                    n
                } else if u < 2.0 * up + self.top_length {
                    n - ((u - up - self.top_length) / d).floor() - 1.0
                } else {
                    0.0
                };
                self.steps_height * level.max(0.0)
            }
            TerrainKind::Rough => self.rough_at(u, y + self.half_width),
        }
    }

    /// `(x, y)` moved off any edge (a height jump of more than 1 cm) within `margin` of it,
    /// along x then y, to the side its centre is on: a foot placed there rests on one level.
    pub fn off_edges(&self, x: f64, y: f64, margin: f64) -> (f64, f64) {
        let jump = |a: f64, b: f64| (a - b).abs() > 0.01;
        let settle = |c: f64, at: &dyn Fn(f64) -> f64| -> f64 {
            let (lo, hi) = (c - margin, c + margin);
            if !jump(at(lo), at(hi)) {
                return c;
            }
            // Bisect for the edge between lo and hi (heights are piecewise constant there).
            let (mut a, mut b) = (lo, hi);
            for _ in 0..40 {
                let m = 0.5 * (a + b);
                if jump(at(a), at(m)) {
                    b = m;
                } else {
                    a = m;
                }
            }
            let edge = 0.5 * (a + b);
            if c < edge {
                edge - margin
            } else {
                edge + margin
            }
        };
        let x = settle(x, &|u| self.height(u, y));
        let y = settle(y, &|v| self.height(x, v));
        (x, y)
    }

    /// Bilinear interpolation of the rough field at patch coordinates `(u, v)`.
    fn rough_at(&self, u: f64, v: f64) -> f64 {
        let (nx, ny) = self.grid();
        if self.field.len() != nx * ny || u >= self.rough_length {
            return 0.0;
        }
        let dx = self.cell();
        let (fc, fr) = (u / dx, v / dx);
        let (c, r) = (
            (fc.floor() as usize).min(nx - 2),
            (fr.floor() as usize).min(ny - 2),
        );
        let (a, b) = (fc - c as f64, fr - r as f64);
        let at = |r: usize, c: usize| self.field[r * nx + c];
        (1.0 - a) * (1.0 - b) * at(r, c)
            + a * (1.0 - b) * at(r, c + 1)
            + (1.0 - a) * b * at(r + 1, c)
            + a * b * at(r + 1, c + 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_slope_rises_and_falls_at_its_angle() {
        let t = Terrain {
            kind: TerrainKind::Slope,
            ..Terrain::default()
        };
        let rise = 10f64.to_radians().tan();
        assert_eq!(t.height(0.5, 0.0), 0.0);
        assert!((t.height(1.5, 0.0) - 0.5 * rise).abs() < 1e-12);
        assert!((t.height(2.5, 0.3) - rise).abs() < 1e-12);
        assert!((t.height(3.5, 0.0) - 0.5 * rise).abs() < 1e-12);
        assert_eq!(t.height(4.5, 0.0), 0.0);
        assert_eq!(t.height(1.5, 2.0), 0.0, "outside the width");
    }

    #[test]
    fn steps_go_up_and_down_by_their_height() {
        let t = Terrain {
            kind: TerrainKind::Steps,
            ..Terrain::default()
        };
        // Up at x = 1.0, 1.3, 1.6; landing 1.9–2.9; down at 2.9, 3.2, 3.5.
        let levels: Vec<f64> = [0.9, 1.1, 1.4, 1.7, 2.3, 2.8, 3.0, 3.3, 3.6, 4.0]
            .iter()
            .map(|&x| (t.height(x, 0.0) / 0.08).round())
            .collect();
        assert_eq!(levels, [0.0, 1.0, 2.0, 3.0, 3.0, 3.0, 2.0, 1.0, 0.0, 0.0]);
    }

    #[test]
    fn footholds_near_an_edge_move_onto_one_level() {
        let t = Terrain {
            kind: TerrainKind::Steps,
            ..Terrain::default()
        };
        // The first riser is at x = 1.3; 1 cm before it moves back to 1.26, 1 cm after it
        // moves on to 1.34; 10 cm away nothing moves.
        let (x, _) = t.off_edges(1.29, 0.0, 0.04);
        assert!((x - 1.26).abs() < 1e-9, "{x}");
        let (x, _) = t.off_edges(1.31, 0.0, 0.04);
        assert!((x - 1.34).abs() < 1e-9, "{x}");
        assert_eq!(t.off_edges(1.2, 0.1, 0.04), (1.2, 0.1));
    }

    #[test]
    fn the_rough_field_has_its_amplitude_and_is_seeded() {
        let mut t = Terrain {
            kind: TerrainKind::Rough,
            ..Terrain::default()
        };
        t.resolve(3);
        // From 0 to 2 a = 6 cm; its highest sample is the peak.
        let peak = t.field().iter().fold(0.0f64, |m, v| m.max(*v));
        let low = t.field().iter().fold(f64::INFINITY, |m, v| m.min(*v));
        assert!((peak - 0.06).abs() < 1e-12 && low >= 0.0, "{low} … {peak}");
        // On a grid point the query returns the sample itself.
        let (nx, _) = t.grid();
        let (r, c) = (5, 20);
        let (x, y) = (
            1.0 + c as f64 * t.cell(),
            r as f64 * t.cell() - t.half_width,
        );
        assert!((t.height(x, y) - t.field()[r * nx + c]).abs() < 1e-12);
        // Faded in at the start, zero beyond the patch.
        assert!(t.height(1.0 + 1e-9, 0.0).abs() < 1e-6);
        assert_eq!(t.height(5.5, 0.0), 0.0);
        let mut same = t.clone();
        same.resolve(3);
        assert_eq!(same.field(), t.field());
        let mut other = t.clone();
        other.resolve(4);
        assert_ne!(other.field(), t.field());
    }
}
