//! The per-contact-pattern solver cache: its key and entries.

use super::*;
use crate::control::qp::QpSolver;

/// A solver-cache key: the contact schedule, 4 bits per step, and the last step's cost
/// pattern (a fixed-size value: looking a pattern up allocates nothing).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(super) struct CacheKey {
    pub(super) bits: [u64; KEY_WORDS],
    pub(super) horizon: usize,
    pub(super) terminal: u8,
}

pub(super) const KEY_WORDS: usize = (NLEGS * MAX_HORIZON).div_ceil(64);

impl CacheKey {
    pub(super) fn new(contacts: &[[bool; NLEGS]], terminal: u8) -> Self {
        let mut bits = [0u64; KEY_WORDS];
        for (i, c) in contacts.iter().enumerate() {
            for (leg, &stance) in c.iter().enumerate() {
                if stance {
                    let b = NLEGS * i + leg;
                    bits[b / 64] |= 1 << (b % 64);
                }
            }
        }
        Self {
            bits,
            horizon: contacts.len(),
            terminal,
        }
    }
}

/// What a QP solve reports back to the SQP loop.
pub(super) struct Solved {
    pub(super) status: QpStatus,
    pub(super) iterations: u32,
}

pub(super) struct Cached {
    pub(super) layout: Rc<Layout>,
    pub(super) owners: ForceOwners,
    /// Clarabel, built at the first tick that needs it for this pattern.
    pub(super) solver: Option<QpSolver>,
}
