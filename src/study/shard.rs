//! Shards: splitting a study's cases between processes (`--shard i/n`).

use super::{Case, StudyError};

/// Parses `i/n`.
pub fn parse_shard(text: &str) -> Result<(usize, usize), StudyError> {
    let bad = || StudyError::Shard(text.to_string());
    let (i, n) = text.split_once('/').ok_or_else(bad)?;
    let (i, n): (usize, usize) = (
        i.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if i == 0 || n == 0 || i > n {
        return Err(bad());
    }
    Ok((i, n))
}

/// The cases of shard `i` of `n` (1-based): those with `index mod n = i − 1`.
pub fn shard(cases: &[Case], i: usize, n: usize) -> Vec<Case> {
    cases
        .iter()
        .filter(|c| c.index % n == i - 1)
        .cloned()
        .collect()
}
