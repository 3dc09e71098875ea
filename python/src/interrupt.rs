//! Ctrl-C during a long call: Python runs its signal handlers only between bytecodes, so a
//! call that stays in Rust for seconds would sit out a KeyboardInterrupt. Long calls run
//! their work on a thread of their own while the calling thread, with the GIL released,
//! wakes every [`POLL`] to let Python's handlers run; a handler's exception asks the work
//! to stop, waits for it to end cleanly (a run ends `interrupted` with its outputs
//! written), and is raised.

use std::sync::mpsc::{channel, RecvTimeoutError};
use std::time::Duration;

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use quadlab::sim::StopToken;

/// How often a long call lets Python's signal handlers run.
pub const POLL: Duration = Duration::from_millis(50);

/// Runs `work` to its end on a thread of its own; when a signal handler raises meanwhile
/// (Ctrl-C: `KeyboardInterrupt`), requests `stop`, waits for `work` to return and raises
/// the handler's exception instead of `work`'s result.
pub fn interruptible<T: Send>(
    py: Python<'_>,
    stop: &StopToken,
    work: impl FnOnce() -> PyResult<T> + Send,
) -> PyResult<T> {
    std::thread::scope(|scope| {
        let (done_tx, mut done_rx) = channel::<()>();
        let handle = scope.spawn(move || {
            let out = work();
            let _ = done_tx.send(());
            out
        });
        let mut raised = None;
        while raised.is_none() {
            // The receiver goes into the GIL-free wait and comes back (it is not `Sync`).
            let (rx, waited) = py.detach(move || {
                let waited = done_rx.recv_timeout(POLL);
                (done_rx, waited)
            });
            done_rx = rx;
            match waited {
                Err(RecvTimeoutError::Timeout) => raised = py.check_signals().err(),
                Ok(()) | Err(RecvTimeoutError::Disconnected) => break,
            }
        }
        if raised.is_some() {
            stop.request();
        }
        let out = py
            .detach(|| handle.join())
            .map_err(|_| PyRuntimeError::new_err("quadlab: the run's thread panicked"))?;
        match raised {
            Some(e) => Err(e),
            None => out,
        }
    })
}
