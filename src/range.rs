//! One typed error for a value outside its allowed range, named by its key path.

use thiserror::Error;

/// A value out of range: the field's key path, the allowed range and the value given.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[error("`{field}` = {value} is out of range (allowed: {range})")]
pub struct RangeError {
    /// The field's key path (e.g. `mismatch.payload_mass`).
    pub field: String,
    /// The allowed range, in words.
    pub range: String,
    /// The value given, as written.
    pub value: String,
}

impl RangeError {
    /// `field` = `value` is not in `range`.
    pub fn new(field: impl Into<String>, range: impl Into<String>, value: impl ToString) -> Self {
        Self {
            field: field.into(),
            range: range.into(),
            value: value.to_string(),
        }
    }

    /// The same error with its field under `section` (`payload_mass` under `mismatch` is
    /// `mismatch.payload_mass`).
    pub fn under(mut self, section: &str) -> Self {
        self.field = format!("{section}.{}", self.field);
        self
    }
}

/// Whether an interval's end belongs to it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum End {
    /// The end is allowed (`[` or `]`).
    Closed,
    /// The end is excluded (`(` or `)`).
    Open,
}

/// The allowed values of a real key: an interval of finite numbers (`hi` infinite: no upper
/// end).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    lo: f64,
    hi: f64,
    lo_end: End,
    hi_end: End,
}

impl Bounds {
    /// `lo .. hi` with the given ends.
    pub const fn new(lo: f64, hi: f64, lo_end: End, hi_end: End) -> Self {
        Self {
            lo,
            hi,
            lo_end,
            hi_end,
        }
    }

    /// Whether `v` is finite and inside (NaN is not).
    pub fn contains(&self, v: f64) -> bool {
        let above = match self.lo_end {
            End::Closed => v >= self.lo,
            End::Open => v > self.lo,
        };
        let below = match self.hi_end {
            End::Closed => v <= self.hi,
            End::Open => v < self.hi,
        };
        v.is_finite() && above && below
    }

    /// The interval as written: `(0, 100]`, `[0, π]`; `> 0` when it has no upper end.
    pub fn interval(&self) -> String {
        let number = |x: f64| {
            if x == std::f64::consts::PI {
                "π".to_string()
            } else {
                x.to_string()
            }
        };
        if self.hi == f64::INFINITY {
            // Any finite number above `lo`.
            let above = if self.lo_end == End::Open { '>' } else { '≥' };
            return format!("{above} {}", number(self.lo));
        }
        let open = if self.lo_end == End::Open { '(' } else { '[' };
        let close = if self.hi_end == End::Open { ')' } else { ']' };
        format!("{open}{}, {}{close}", number(self.lo), number(self.hi))
    }

    /// `v` against these bounds, for the key `field` in `unit` (`—`: none).
    pub fn check(&self, field: &str, unit: &str, v: f64) -> Result<(), RangeError> {
        if self.contains(v) {
            return Ok(());
        }
        Err(RangeError::new(field, self.in_unit(unit), v))
    }

    /// The interval with its unit, as errors print it (`(0, 1] s`; `—`: none).
    pub fn in_unit(&self, unit: &str) -> String {
        match unit {
            "—" | "" => self.interval(),
            unit => format!("{} {unit}", self.interval()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_print_their_ends_and_reject_nan() {
        let b = Bounds::new(0.0, std::f64::consts::PI, End::Open, End::Closed);
        assert_eq!(b.interval(), "(0, π]");
        assert!(!b.contains(0.0) && b.contains(1.0) && !b.contains(f64::NAN));
        let e = Bounds::new(0.0, 10.0, End::Closed, End::Closed)
            .check("swing.kd", "N·s/m", 11.0)
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "`swing.kd` = 11 is out of range (allowed: [0, 10] N·s/m)"
        );
    }

    #[test]
    fn names_the_key_path_the_value_and_the_range() {
        let e = RangeError::new("payload_mass", "[0, 50] kg", -1.0).under("mismatch");
        assert_eq!(
            e.to_string(),
            "`mismatch.payload_mass` = -1 is out of range (allowed: [0, 50] kg)"
        );
    }
}
