//! Gaits as data: a period, a duty factor and per-leg phase offsets.
//!
//! Leg i's phase at time t is `φᵢ(t) = frac((t − t₀)/T + oᵢ)`; it is in stance while
//! `φᵢ < duty`. Before the gait's start time `t₀` every leg stands.

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::model::srb::NLEGS;

/// A periodic gait.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gait {
    /// Name (a built-in name or the scenario's own).
    pub name: String,
    /// Cycle period T (s).
    pub period: f64,
    /// Fraction of the cycle each leg is in stance, in (0, 1].
    pub duty: f64,
    /// Phase offsets per leg (FR, FL, RR, RL), in [0, 1).
    pub offsets: [f64; NLEGS],
}

/// Gait errors.
#[derive(Debug, Error, PartialEq)]
pub enum GaitError {
    /// Unknown built-in name.
    #[error("unknown gait `{0}` (built in: stand, trot, pace, bound, walk, pronk)")]
    Unknown(String),
    /// A field is out of range.
    #[error("gait `{name}`: `{field}` = {value} is out of range (allowed: {range})")]
    Range {
        /// Gait name.
        name: String,
        /// Field.
        field: &'static str,
        /// Value given.
        value: String,
        /// Allowed range.
        range: &'static str,
    },
}

/// The names of the built-in gaits.
pub const BUILT_IN: [&str; 6] = ["stand", "trot", "pace", "bound", "walk", "pronk"];

impl Gait {
    /// A built-in gait: `stand`, `trot`, `pace`, `bound`, `walk` (crawl) or `pronk`.
    pub fn built_in(name: &str) -> Result<Self, GaitError> {
        let (period, duty, offsets) = match name {
            "stand" => (1.0, 1.0, [0.0; NLEGS]),
            // Diagonal pairs FR+RL, FL+RR.
            "trot" => (0.3, 0.5, [0.0, 0.5, 0.5, 0.0]),
            // Lateral pairs FR+RR, FL+RL.
            "pace" => (0.3, 0.5, [0.0, 0.5, 0.0, 0.5]),
            // Front pair, then rear pair.
            "bound" => (0.3, 0.5, [0.0, 0.0, 0.5, 0.5]),
            // One leg at a time: RR, FR, RL, FL.
            "walk" => (0.8, 0.75, [0.25, 0.75, 0.0, 0.5]),
            // All four together, with a flight phase.
            "pronk" => (0.3, 0.6, [0.0; NLEGS]),
            other => return Err(GaitError::Unknown(other.to_string())),
        };
        Ok(Self {
            name: name.to_string(),
            period,
            duty,
            offsets,
        })
    }

    /// Checks the ranges.
    pub fn validate(&self) -> Result<(), GaitError> {
        let range = |field, value: String, range| GaitError::Range {
            name: self.name.clone(),
            field,
            value,
            range,
        };
        if !(self.period > 0.0 && self.period.is_finite()) {
            return Err(range("period", self.period.to_string(), "> 0 s"));
        }
        if !(self.duty > 0.0 && self.duty <= 1.0) {
            return Err(range("duty", self.duty.to_string(), "(0, 1]"));
        }
        if self.offsets.iter().any(|o| !(*o >= 0.0 && *o < 1.0)) {
            return Err(range(
                "offsets",
                format!("{:?}", self.offsets),
                "each in [0, 1)",
            ));
        }
        Ok(())
    }

    /// Leg `leg`'s phase in [0, 1) at time `t` (relative to the gait start).
    pub fn phase(&self, leg: usize, t: f64) -> f64 {
        (t / self.period + self.offsets[leg]).rem_euclid(1.0)
    }

    /// Whether leg `leg` is in stance at `t` (relative to the gait start; always for t < 0).
    pub fn in_stance(&self, leg: usize, t: f64) -> bool {
        t < 0.0 || self.duty >= 1.0 || self.phase(leg, t) < self.duty
    }

    /// Stance duration `duty · T` (s).
    pub fn stance_time(&self) -> f64 {
        self.duty * self.period
    }

    /// Swing duration `(1 − duty) · T` (s).
    pub fn swing_time(&self) -> f64 {
        (1.0 - self.duty) * self.period
    }

    /// The contact schedule `C(i)` for i = 0..n−1, leg stance sampled at the middle of each
    /// prediction interval `[t + i δ, t + (i+1) δ]`.
    pub fn schedule(&self, t: f64, delta: f64, n: usize) -> Vec<[bool; NLEGS]> {
        let mut out = Vec::with_capacity(n);
        self.schedule_into(t, delta, n, &mut out);
        out
    }

    /// [`Gait::schedule`] into a reused vector.
    pub fn schedule_into(&self, t: f64, delta: f64, n: usize, out: &mut Vec<[bool; NLEGS]>) {
        out.clear();
        out.extend((0..n).map(|i| {
            let s = t + (i as f64 + 0.5) * delta;
            std::array::from_fn(|leg| self.in_stance(leg, s))
        }));
    }

    /// Progress through the current swing, in [0, 1], or `None` in stance.
    pub fn swing_progress(&self, leg: usize, t: f64) -> Option<f64> {
        if self.in_stance(leg, t) {
            return None;
        }
        Some(((self.phase(leg, t) - self.duty) / (1.0 - self.duty)).clamp(0.0, 1.0))
    }

    /// Progress through the current stance, in [0, 1), or `None` in swing; standing (before
    /// the gait starts, or a duty of 1) counts as mid-stance, 0.5.
    pub fn stance_progress(&self, leg: usize, t: f64) -> Option<f64> {
        if t < 0.0 || self.duty >= 1.0 {
            return Some(0.5);
        }
        self.in_stance(leg, t)
            .then(|| self.phase(leg, t) / self.duty)
    }

    /// Time from `t` to leg `leg`'s next touchdown (0 in stance).
    pub fn time_to_touchdown(&self, leg: usize, t: f64) -> f64 {
        if self.in_stance(leg, t) {
            return 0.0;
        }
        (1.0 - self.phase(leg, t)) * self.period
    }

    /// Start time of the stance phase that contains `t` (for a leg in stance at `t`).
    pub fn stance_start(&self, leg: usize, t: f64) -> f64 {
        if t < 0.0 || self.duty >= 1.0 {
            return f64::NEG_INFINITY;
        }
        t - self.phase(leg, t) * self.period
    }
}

/// Phases closer than this to a boundary count as on it (gaits are sampled at the physics
/// step, so exact instants are met only to round-off).
const PHASE_EPS: f64 = 1e-6;

/// Whether a leg at `phase` of `gait` is in mid-swing (off the ground and not just lifting
/// or just landing).
fn mid_swing(gait: &Gait, phase: f64) -> bool {
    gait.duty < 1.0 && phase > gait.duty + PHASE_EPS && phase < 1.0 - PHASE_EPS
}

/// When a gait change asked for at `t` takes effect, and the new gait's start time:
///
/// - the switch time `t_s` is the first instant from `t` on at which no leg of the old gait
///   (started at `old_start`) is in mid-swing: every leg stands, or is just lifting or just
///   landing (for trot, pace and bound: a pair's touchdown; for walk: any touchdown; for
///   stand or before the old gait starts: `t` itself);
/// - the new gait is started so that at `t_s` it, too, has no leg in mid-swing: one leg is
///   just lifting and the others stand (its phase τ = duty − oⱼ for the first leg j that
///   allows it), so no leg is asked to be part-way through a swing it never began.
pub fn switch_time(old: &Gait, old_start: f64, new: &Gait, t: f64) -> (f64, f64) {
    let clear = |g: &Gait, start: f64, at: f64| {
        at < start || (0..NLEGS).all(|leg| !mid_swing(g, g.phase(leg, at - start)))
    };
    let t_s = if clear(old, old_start, t) {
        t
    } else {
        // Touchdown and lift-off instants of every leg within one period after t.
        let mut candidates: Vec<f64> = (0..NLEGS)
            .flat_map(|leg| {
                [0.0, old.duty].map(|phase| {
                    let cycles = (t - old_start) / old.period + old.offsets[leg] - phase;
                    old_start + (cycles.ceil() - old.offsets[leg] + phase) * old.period
                })
            })
            .collect();
        candidates.sort_by(f64::total_cmp);
        candidates
            .into_iter()
            .find(|&at| at >= t - 1e-12 && clear(old, old_start, at))
            .unwrap_or(t)
    };
    let tau = if new.duty >= 1.0 {
        0.0
    } else {
        (0..NLEGS)
            .map(|j| (new.duty - new.offsets[j]).rem_euclid(1.0))
            .find(|&tau| {
                (0..NLEGS).all(|leg| !mid_swing(new, (tau + new.offsets[leg]).rem_euclid(1.0)))
            })
            .unwrap_or(0.0)
    };
    (t_s, t_s - tau * new.period)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trot_alternates_diagonal_pairs() {
        let g = Gait::built_in("trot").unwrap();
        let s = g.schedule(0.0, 0.03, 10);
        assert_eq!(s[0], [true, false, false, true]);
        assert_eq!(s[4], [true, false, false, true]);
        assert_eq!(s[5], [false, true, true, false]);
        assert_eq!(s[9], [false, true, true, false]);
        // Every leg is in stance half the time.
        let s = g.schedule(0.0, 0.003, 1000);
        for leg in 0..4 {
            let n = s.iter().filter(|c| c[leg]).count();
            assert!((n as f64 / 1000.0 - 0.5).abs() < 0.01);
        }
    }

    #[test]
    fn walk_keeps_three_feet_down() {
        let g = Gait::built_in("walk").unwrap();
        for c in g.schedule(0.0, 0.01, 200) {
            assert!(c.iter().filter(|s| **s).count() >= 3, "{c:?}");
        }
    }

    #[test]
    fn pronk_has_a_flight_phase_and_stand_never_lifts() {
        let g = Gait::built_in("pronk").unwrap();
        assert!(g
            .schedule(0.0, 0.01, 30)
            .iter()
            .any(|c| c.iter().all(|s| !s)));
        let g = Gait::built_in("stand").unwrap();
        assert!(g
            .schedule(0.3, 0.03, 50)
            .iter()
            .all(|c| c.iter().all(|s| *s)));
    }

    #[test]
    fn swing_progress_and_touchdown_agree() {
        let g = Gait::built_in("trot").unwrap();
        // FL swings during [0, 0.15): at t = 0.075 it is halfway.
        assert!((g.swing_progress(1, 0.075).unwrap() - 0.5).abs() < 1e-12);
        assert!((g.time_to_touchdown(1, 0.075) - 0.075).abs() < 1e-12);
        assert_eq!(g.swing_progress(0, 0.075), None);
        assert!((g.stance_start(0, 0.1) - 0.0).abs() < 1e-12);
        // Before the start every leg stands.
        assert!(g.in_stance(1, -0.01));
    }

    #[test]
    fn bad_gaits_are_named() {
        assert_eq!(
            Gait::built_in("gallop").unwrap_err().to_string(),
            "unknown gait `gallop` (built in: stand, trot, pace, bound, walk, pronk)"
        );
        let mut g = Gait::built_in("trot").unwrap();
        g.duty = 1.5;
        assert_eq!(
            g.validate().unwrap_err().to_string(),
            "gait `trot`: `duty` = 1.5 is out of range (allowed: (0, 1])"
        );
    }

    #[test]
    fn a_gait_change_waits_for_no_leg_in_mid_swing_and_starts_the_new_gait_on_a_lift_off() {
        let trot = Gait::built_in("trot").unwrap();
        let walk = Gait::built_in("walk").unwrap();
        let stand = Gait::built_in("stand").unwrap();
        // Trot started at 0: at 0.2 s FR and RL swing (phase 0.67); the pair lands at 0.3.
        let (ts, start) = switch_time(&trot, 0.0, &walk, 0.2);
        assert!((ts - 0.3).abs() < 1e-9, "{ts}");
        // At the switch the walk has exactly one leg lifting and none in mid-swing.
        let phases: Vec<f64> = (0..4).map(|l| walk.phase(l, ts - start)).collect();
        assert!(phases.iter().all(|p| !mid_swing(&walk, *p)), "{phases:?}");
        assert_eq!(
            phases
                .iter()
                .filter(|p| (**p - walk.duty).abs() < 1e-9)
                .count(),
            1
        );
        // From stand the change is immediate; to stand it waits for a touchdown.
        assert_eq!(switch_time(&stand, 0.0, &trot, 1.234).0, 1.234);
        let (ts, _) = switch_time(&trot, 0.0, &stand, 0.01);
        assert!((ts - 0.15).abs() < 1e-9, "{ts}");
        // Before the old gait starts every leg stands.
        assert_eq!(switch_time(&trot, 5.0, &walk, 1.0).0, 1.0);
    }
}
