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

/// A shard chosen from the scheduler's environment, and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EnvShard {
    /// Shard `i` (1-based) …
    pub index: usize,
    /// … of `count`.
    pub count: usize,
    /// The variables it came from.
    pub why: String,
}

/// The shard a scheduler assigns, from environment variables (`var` looks one up):
/// a Slurm job array (`SLURM_ARRAY_TASK_ID`, with `SLURM_ARRAY_TASK_MIN` and
/// `SLURM_ARRAY_TASK_COUNT`; arrays may start at 0 or 1, contiguous ids), or a Kubernetes
/// Indexed Job (`JOB_COMPLETION_INDEX`, 0-based, with the count from `count` or
/// `QUADLAB_SHARD_COUNT`). `None` when neither is set.
pub fn from_env(
    var: &dyn Fn(&str) -> Option<String>,
    count: Option<usize>,
) -> Result<Option<EnvShard>, StudyError> {
    let num =
        |name: &str| -> Result<Option<usize>, StudyError> {
            match var(name) {
                None => Ok(None),
                Some(v) => v.trim().parse().map(Some).map_err(|_| {
                    StudyError::Shard(format!("{name}={v}: not a non-negative integer"))
                }),
            }
        };
    if let Some(id) = num("SLURM_ARRAY_TASK_ID")? {
        let min = num("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
        let n = match (count, num("SLURM_ARRAY_TASK_COUNT")?) {
            (Some(n), _) | (None, Some(n)) => n,
            (None, None) => {
                let max = num("SLURM_ARRAY_TASK_MAX")?.ok_or_else(|| {
                    StudyError::Shard(
                        "SLURM_ARRAY_TASK_ID is set but neither SLURM_ARRAY_TASK_COUNT nor SLURM_ARRAY_TASK_MAX".into(),
                    )
                })?;
                max.saturating_sub(min) + 1
            }
        };
        let i = id.checked_sub(min).map(|k| k + 1);
        return match i {
            Some(i) if (1..=n).contains(&i) => Ok(Some(EnvShard {
                index: i,
                count: n,
                why: format!(
                    "Slurm array task SLURM_ARRAY_TASK_ID={id} (min {min}, {n} tasks)"
                ),
            })),
            _ => Err(StudyError::Shard(format!(
                "SLURM_ARRAY_TASK_ID={id} with min {min} and {n} tasks: use a contiguous array (--array=1-{n})"
            ))),
        };
    }
    if let Some(k) = num("JOB_COMPLETION_INDEX")? {
        let n = match count {
            Some(n) => n,
            None => num("QUADLAB_SHARD_COUNT")?.ok_or_else(|| {
                StudyError::Shard(
                    "JOB_COMPLETION_INDEX is set: give the number of shards with --shard-count or QUADLAB_SHARD_COUNT".into(),
                )
            })?,
        };
        if k >= n {
            return Err(StudyError::Shard(format!(
                "JOB_COMPLETION_INDEX={k} is not below the shard count {n}"
            )));
        }
        return Ok(Some(EnvShard {
            index: k + 1,
            count: n,
            why: format!("Kubernetes JOB_COMPLETION_INDEX={k} of {n}"),
        }));
    }
    Ok(None)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env<'a>(pairs: &'a [(&'a str, &'a str)]) -> impl Fn(&str) -> Option<String> + 'a {
        move |k| {
            pairs
                .iter()
                .find(|(n, _)| *n == k)
                .map(|(_, v)| v.to_string())
        }
    }

    #[test]
    fn slurm_arrays_from_zero_or_one_map_to_shards() {
        let s = from_env(
            &env(&[
                ("SLURM_ARRAY_TASK_ID", "3"),
                ("SLURM_ARRAY_TASK_MIN", "1"),
                ("SLURM_ARRAY_TASK_COUNT", "3"),
            ]),
            None,
        )
        .unwrap()
        .unwrap();
        assert_eq!((s.index, s.count), (3, 3));
        let s = from_env(
            &env(&[
                ("SLURM_ARRAY_TASK_ID", "0"),
                ("SLURM_ARRAY_TASK_MIN", "0"),
                ("SLURM_ARRAY_TASK_MAX", "4"),
            ]),
            None,
        )
        .unwrap()
        .unwrap();
        assert_eq!((s.index, s.count), (1, 5));
        let e = from_env(
            &env(&[
                ("SLURM_ARRAY_TASK_ID", "9"),
                ("SLURM_ARRAY_TASK_MIN", "1"),
                ("SLURM_ARRAY_TASK_COUNT", "3"),
            ]),
            None,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("use a contiguous array"), "{e}");
    }

    #[test]
    fn kubernetes_indexed_jobs_need_a_count() {
        let s = from_env(&env(&[("JOB_COMPLETION_INDEX", "0")]), Some(4))
            .unwrap()
            .unwrap();
        assert_eq!((s.index, s.count), (1, 4));
        let s = from_env(
            &env(&[("JOB_COMPLETION_INDEX", "3"), ("QUADLAB_SHARD_COUNT", "4")]),
            None,
        )
        .unwrap()
        .unwrap();
        assert_eq!(s.index, 4);
        assert!(from_env(&env(&[("JOB_COMPLETION_INDEX", "1")]), None).is_err());
        assert!(from_env(&env(&[("JOB_COMPLETION_INDEX", "4")]), Some(4)).is_err());
        assert_eq!(from_env(&env(&[]), None).unwrap(), None);
    }
}
