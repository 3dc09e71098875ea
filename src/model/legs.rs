//! Where each leg's three entries sit in the robot's leg-major vectors: the joints (hip
//! abduction, hip flexion, knee) of the joint positions, velocities, torques and limits, the
//! ground reaction force's components (x, y, z) in the SRB input `u`, and any other per-leg
//! block of three (the Kalman filter's foot positions, after its trunk states). Leg `leg`'s
//! entry `k` is at `3 · leg + k` of the block; these helpers name that arithmetic once.

use std::ops::Range;

/// Entries per leg: three joints, or a force's three components.
pub const PER_LEG: usize = 3;

/// The knee's entry within a leg's joints.
pub const KNEE: usize = 2;

/// The normal (z) component's entry within a leg's force.
pub const Z: usize = 2;

/// The index of entry `k` (joint `k`, or force component `k`) of leg `leg`.
pub const fn index(leg: usize, k: usize) -> usize {
    PER_LEG * leg + k
}

/// The first index of leg `leg`'s block.
pub const fn start(leg: usize) -> usize {
    PER_LEG * leg
}

/// Leg `leg`'s block of three.
pub const fn range(leg: usize) -> Range<usize> {
    start(leg)..start(leg) + PER_LEG
}

/// The index of leg `leg`'s normal force, `u[normal(leg)] = f_z`.
pub const fn normal(leg: usize) -> usize {
    index(leg, Z)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_blocks_tile_the_twelve_entries_in_leg_order() {
        let all: Vec<usize> = (0..4).flat_map(range).collect();
        assert_eq!(all, (0..12).collect::<Vec<_>>());
        assert_eq!(index(2, 1), 7);
        assert_eq!(normal(3), 11);
        assert_eq!(index(1, KNEE), 5);
    }
}
