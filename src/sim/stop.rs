//! A stop request shared between a simulation and whoever may ask it to stop (a Ctrl-C
//! handler, a study runner): cheap to clone, checked once per physics step.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// Asks running simulations to stop at their next physics step; a stopped run ends with
/// status `interrupted` and its sinks are finished normally.
#[derive(Clone, Debug, Default)]
pub struct StopToken(Arc<AtomicBool>);

impl StopToken {
    /// A token nobody has asked to stop yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Asks every holder of this token (and its clones) to stop.
    pub fn request(&self) {
        self.0.store(true, Ordering::SeqCst);
    }

    /// Whether a stop was asked for.
    pub fn requested(&self) -> bool {
        self.0.load(Ordering::SeqCst)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clones_share_the_request() {
        let a = StopToken::new();
        let b = a.clone();
        assert!(!b.requested());
        a.request();
        assert!(b.requested());
        assert!(!StopToken::new().requested());
    }
}
