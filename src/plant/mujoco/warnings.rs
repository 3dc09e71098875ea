//! Divergence detection: MuJoCo's warning counters, compared with their values at the last
//! reset, turn an unstable simulation into [`PlantError::Diverged`].

use mujoco_rs::mujoco_c::mjtWarning;

use super::MujocoPlant;
use crate::plant::PlantError;

/// The warnings that mean the simulation can no longer be trusted, in MuJoCo's order.
pub(super) const WARNING_NAMES: [&str; mjtWarning::mjNWARNING as usize] = [
    "mjWARN_INERTIA",
    "mjWARN_CONTACTFULL",
    "mjWARN_CNSTRFULL",
    "mjWARN_BADQPOS",
    "mjWARN_BADQVEL",
    "mjWARN_BADQACC",
    "mjWARN_BADCTRL",
];

impl MujocoPlant {
    pub(super) fn warning_counts(&self) -> Vec<i32> {
        self.data.warning()[..WARNING_NAMES.len()]
            .iter()
            .map(|w| w.number)
            .collect()
    }

    pub(super) fn check_warnings(&self) -> Result<(), PlantError> {
        self.check_warnings_at(self.data.time())
    }

    pub(super) fn check_warnings_at(&self, time: f64) -> Result<(), PlantError> {
        let warnings = self.data.warning();
        for (i, name) in WARNING_NAMES.iter().enumerate() {
            if warnings[i].number > self.warning_baseline[i] {
                return Err(PlantError::Diverged {
                    time,
                    warning: name,
                    info: warnings[i].lastinfo,
                });
            }
        }
        Ok(())
    }
}
