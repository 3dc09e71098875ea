//! A small work queue: independent runs spread over a few threads.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

/// Runs `f(i)` for `i` in `0..n` on `jobs` threads, each thread taking the next index when
/// it is free, and returns the results in index order. When `f` returns `Err`, threads take
/// no new work; the indices not run are `None`.
pub fn map_parallel<T: Send, E: Send>(
    n: usize,
    jobs: usize,
    f: impl Fn(usize) -> Result<T, E> + Sync,
) -> Vec<Option<Result<T, E>>> {
    let results: Mutex<Vec<Option<Result<T, E>>>> = Mutex::new((0..n).map(|_| None).collect());
    let next = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    std::thread::scope(|scope| {
        for _ in 0..jobs.clamp(1, n.max(1)) {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::SeqCst);
                if i >= n || failed.load(Ordering::SeqCst) {
                    break;
                }
                let r = f(i);
                if r.is_err() {
                    failed.store(true, Ordering::SeqCst);
                }
                results.lock().expect("results lock")[i] = Some(r);
            });
        }
    });
    results.into_inner().expect("results lock")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_come_back_in_order_and_a_failure_stops_new_work() {
        let out = map_parallel(50, 3, |i| Ok::<_, ()>(i * i));
        assert_eq!(
            out.iter()
                .map(|r| *r.as_ref().unwrap().as_ref().unwrap())
                .collect::<Vec<_>>(),
            (0..50).map(|i| i * i).collect::<Vec<_>>()
        );
        let out = map_parallel(1000, 1, |i| if i == 3 { Err(i) } else { Ok(i) });
        assert_eq!(out[3], Some(Err(3)));
        assert!(
            out[4..].iter().all(Option::is_none),
            "no work after the failure on one thread"
        );
    }
}
