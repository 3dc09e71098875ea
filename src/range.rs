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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_the_key_path_the_value_and_the_range() {
        let e = RangeError::new("payload_mass", "[0, 50] kg", -1.0).under("mismatch");
        assert_eq!(
            e.to_string(),
            "`mismatch.payload_mass` = -1 is out of range (allowed: [0, 50] kg)"
        );
    }
}
