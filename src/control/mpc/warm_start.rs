//! The MPC's warm start: the trajectory its first SQP iteration linearises at, and the plan
//! it keeps for the next tick.

use super::{rollout_into, static_forces, Mpc, MpcInput, MpcOutput};
use crate::model::legs;
use crate::model::srb::NLEGS;

impl Mpc {
    /// The initial guess of the trajectory into `out`, the point the first SQP iteration
    /// linearises at: the previous plan's forces and states shifted by one step (the last
    /// step repeated), else static forces and the reference states; swing feet zeroed.
    /// Returns whether it is the shifted plan.
    ///
    /// The states are *not* rolled out from the forces (single shooting): an open-loop
    /// rollout of a force guess drifts away quadratically (a torque imbalance of 1.5 N·m,
    /// the A1's 1.2 cm CoM offset under an even split, pitches the trunk by ~1 rad in
    /// 0.75 s), and linearising the SRB along such a trajectory (Euler angles towards
    /// gimbal lock, rotated gravity and levers) makes the QP plan nonsense beyond ~0.9 s
    /// of prediction. Each step's dynamics are linearised at its own guess instead
    /// (multiple shooting): the defects enter the QP's equality constraints.
    pub(super) fn initial_guess_into(&self, input: &MpcInput, out: &mut MpcOutput) -> bool {
        let weight = self.model.params().mg();
        let contacts = input.contacts;
        let n = contacts.len();
        let shifted = self.previous.len() == n && self.previous_states.len() == n;
        out.forces.clear();
        out.forces.extend((0..n).map(|i| {
            let mut u = if shifted {
                self.previous[(i + 1).min(n - 1)]
            } else {
                static_forces(&contacts[i], weight)
            };
            for leg in 0..NLEGS {
                if !contacts[i][leg] {
                    u.fixed_rows_mut::<3>(legs::start(leg)).fill(0.0);
                }
            }
            u
        }));
        out.states.clear();
        out.states.extend((0..n).map(|i| {
            if shifted {
                self.previous_states[(i + 1).min(n - 1)]
            } else {
                input.x_des[i]
            }
        }));
        shifted
    }

    /// `out.states` rolled out from `x₀` under `out.forces`.
    pub(super) fn predict(&self, input: &MpcInput, out: &mut MpcOutput) {
        let delta = self.settings.delta;
        rollout_into(
            &self.model,
            delta,
            input.x0,
            input.levers,
            &out.forces,
            &mut out.states,
        );
    }

    /// Keeps `out`'s plan (forces and states) as the next tick's warm start.
    pub(super) fn remember(&mut self, out: &MpcOutput) {
        self.previous.clear();
        self.previous.extend_from_slice(&out.forces);
        self.previous_states.clear();
        self.previous_states.extend_from_slice(&out.states);
    }
}
