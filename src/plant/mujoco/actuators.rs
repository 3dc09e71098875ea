//! The joints' actuators as torque sources. A torque `<motor>` is used as the model has it;
//! a servo — `<position kp=…>` or `<velocity kv=…>`, an affine bias on the joint — is turned
//! into a torque source in the plant's (and the nominal model's) copy of the model: gain 1,
//! no bias, no activation dynamics, the control unbounded, its `forcerange` the torque limit.
//! So the leg stack commands torques on any Unitree-style model, as authors ship it. A motor
//! model's torque–speed line ([`speed_limited`]) narrows the range at speed.

use std::path::Path;

use mujoco_rs::mujoco_c::{mjNBIAS, mjNGAIN, mjtBias, mjtDyn, mjtGain};
use mujoco_rs::prelude::*;

use crate::plant::PlantError;

/// What drove a joint in the model file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ActuatorKind {
    /// A torque motor.
    Motor,
    /// A position or velocity servo, converted to a torque source at load.
    Servo,
}

impl std::fmt::Display for ActuatorKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.pad(match self {
            ActuatorKind::Motor => "motor",
            ActuatorKind::Servo => "servo → torque",
        })
    }
}

fn bad(path: &Path, message: String) -> PlantError {
    PlantError::BadObject {
        path: path.to_path_buf(),
        message,
    }
}

/// Makes actuator `act`, which drives joint `joint`, a torque source and returns its kind
/// and its torque range `[min, max]` at the joint (N·m, gear applied).
pub(super) fn torque_source(
    model: &mut MjModel,
    act: usize,
    joint: &str,
    path: &Path,
) -> Result<(ActuatorKind, [f64; 2]), PlantError> {
    let kind = match model.actuator_biastype()[act] {
        mjtBias::mjBIAS_NONE => ActuatorKind::Motor,
        mjtBias::mjBIAS_AFFINE if model.actuator_gaintype()[act] == mjtGain::mjGAIN_FIXED => {
            ActuatorKind::Servo
        }
        _ => {
            return Err(bad(
                path,
                format!("the actuator of joint `{joint}` is neither a torque motor nor a position or velocity servo"),
            ))
        }
    };
    let gear = model.actuator_gear()[act][0];
    let range = match kind {
        ActuatorKind::Motor if model.actuator_ctrllimited()[act] => model.actuator_ctrlrange()[act],
        _ if model.actuator_forcelimited()[act] => model.actuator_forcerange()[act],
        ActuatorKind::Motor => {
            return Err(bad(
                path,
                format!("the actuator of joint `{joint}` has no torque limit (set ctrllimited=\"true\" and ctrlrange, or forcerange)"),
            ))
        }
        ActuatorKind::Servo => {
            return Err(bad(
                path,
                format!("the servo of joint `{joint}` has no forcerange: it is the torque limit a torque-controlled leg needs"),
            ))
        }
    };
    // A motor's control is its torque over the gear; a servo's force is already the
    // actuator's, so its range is in the actuator's units too.
    let (a, b) = (range[0] * gear, range[1] * gear);
    let (lo, hi) = (a.min(b), a.max(b));
    if !(gear.is_finite()
        && gear != 0.0
        && lo.is_finite()
        && hi.is_finite()
        && lo < 0.0
        && hi > 0.0)
    {
        return Err(bad(
            path,
            format!("the actuator of joint `{joint}` has torque range [{lo}, {hi}] N m (gear {gear}); it must be finite and contain 0 strictly inside"),
        ));
    }
    if kind == ActuatorKind::Servo {
        // SAFETY: values of actuator `act` only (types, parameters, flags); no size, count
        // or address changes. `act < nu` and the parameter arrays hold mjNGAIN / mjNBIAS
        // numbers per actuator.
        unsafe {
            let m = model.ffi_mut();
            *m.actuator_dyntype.add(act) = mjtDyn::mjDYN_NONE as i32;
            *m.actuator_gaintype.add(act) = mjtGain::mjGAIN_FIXED as i32;
            *m.actuator_biastype.add(act) = mjtBias::mjBIAS_NONE as i32;
            let gain = m.actuator_gainprm.add(act * mjNGAIN as usize);
            let bias = m.actuator_biasprm.add(act * mjNBIAS as usize);
            for k in 0..mjNGAIN as usize {
                *gain.add(k) = if k == 0 { 1.0 } else { 0.0 };
            }
            for k in 0..mjNBIAS as usize {
                *bias.add(k) = 0.0;
            }
            *m.actuator_ctrllimited.add(act) = false;
        }
    }
    Ok((kind, [lo, hi]))
}

/// The torque range `[lo, hi]` of a motor turning at `speed` under the DC motor's
/// torque–speed line: the torque that drives the joint along its motion falls linearly from
/// the full limit at rest to zero at `limit`; braking torque keeps the full limit.
pub fn speed_limited([lo, hi]: [f64; 2], speed: f64, limit: Option<f64>) -> [f64; 2] {
    let Some(limit) = limit else {
        return [lo, hi];
    };
    let left = (1.0 - speed.abs() / limit).max(0.0);
    if speed > 0.0 {
        [lo, hi * left]
    } else if speed < 0.0 {
        [lo * left, hi]
    } else {
        [lo, hi]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn torque_along_the_motion_falls_linearly_to_zero_at_the_speed_limit() {
        let range = [-33.5, 33.5];
        assert_eq!(speed_limited(range, 30.0, None), range);
        assert_eq!(speed_limited(range, 0.0, Some(21.0)), range);
        let [lo, hi] = speed_limited(range, 10.5, Some(21.0));
        assert_eq!(
            (lo, hi),
            (-33.5, 33.5 * 0.5),
            "braking keeps the full limit"
        );
        let [lo, hi] = speed_limited(range, -15.75, Some(21.0));
        assert!((lo + 33.5 * 0.25).abs() < 1e-12 && hi == 33.5, "{lo} {hi}");
        assert_eq!(speed_limited(range, 25.0, Some(21.0)), [-33.5, 0.0]);
    }
}
