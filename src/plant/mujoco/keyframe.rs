//! The start pose: a keyframe of the model, chosen by name (`[plant] keyframe`), else
//! `stand`, else the model's only or first one. A pose that puts a foot below the floor is
//! raised until the lowest foot rests on it (published keyframes often sit a centimetre or
//! two low; MuJoCo's users just start from them); a pose with the trunk out of its legs'
//! reach is refused.

use std::path::Path;

use mujoco_rs::prelude::*;

use super::{MujocoPlant, STAND_KEY};
use crate::plant::{PlantError, StartPose, LEG_NAMES};

/// How far a foot may start below the floor (m): a keyframe's round-off, not a penetration.
const BELOW_FLOOR: f64 = 0.005;

/// The keyframe to start from: its index and name.
pub(super) fn choose(
    model: &MjModel,
    name: Option<&str>,
    path: &Path,
) -> Result<(usize, String), PlantError> {
    let names: Vec<String> = (0..model.ffi().nkey as usize)
        .map(|k| {
            model
                .id_to_name(MjtObjBase::mjOBJ_KEY, k)
                .map(str::to_string)
                .unwrap_or_else(|| format!("#{k}"))
        })
        .collect();
    let bad = |message: String| PlantError::BadObject {
        path: path.to_path_buf(),
        message,
    };
    match name {
        Some(name) => names
            .iter()
            .position(|n| n == name)
            .map(|k| (k, name.to_string()))
            .ok_or_else(|| {
                bad(format!(
                    "no keyframe named `{name}` (the model has: {})",
                    if names.is_empty() { "none".to_string() } else { names.join(", ") }
                ))
            }),
        None if names.is_empty() => Err(bad(
            "the model has no keyframe to start from; add one (e.g. <key name=\"stand\" qpos=\"…\"/>)".into(),
        )),
        None => {
            let k = names.iter().position(|n| n == STAND_KEY).unwrap_or(0);
            Ok((k, names[k].clone()))
        }
    }
}

impl MujocoPlant {
    /// Puts the freshly bound robot at its start pose: the keyframe, replaced by a stand
    /// pose made from the model if it cannot be stood on, raised onto the floor if a foot is
    /// below it, then checked for reach.
    pub(super) fn settle_start_pose(&mut self) -> Result<(), PlantError> {
        self.reset()?;
        if let Some(why) = self.unstandable() {
            let qpos = self.make_stand_pose();
            self.made_pose = Some((qpos, why));
            self.reset()?;
        }
        self.lift = self.floor_lift();
        if self.lift > 0.0 {
            self.reset()?;
        }
        self.check_start_pose()
    }

    /// The start keyframe's name.
    pub fn keyframe(&self) -> &str {
        &self.key_name
    }

    /// How far the start keyframe was raised so that its lowest foot rests on the floor (m;
    /// zero when no foot started below it).
    pub fn keyframe_lift(&self) -> f64 {
        self.lift
    }

    /// The start pose: the keyframe, how far it was raised, and why it was replaced by a
    /// stand pose made from the model, if it was.
    pub fn start_pose(&self) -> StartPose {
        StartPose {
            keyframe: self.key_name.clone(),
            lift: self.lift,
            replaced: self.made_pose.as_ref().map(|(_, why)| why.clone()),
        }
    }

    /// How far the current pose must rise for its lowest foot to rest on the floor (z = 0):
    /// zero unless a foot's sole is more than [`BELOW_FLOOR`] below it.
    pub(super) fn floor_lift(&self) -> f64 {
        let lowest = self.lowest_sole();
        if lowest < -BELOW_FLOOR {
            -lowest
        } else {
            0.0
        }
    }

    /// The height of the lowest foot's sole (its geom's centre less its radius) now (m).
    pub(super) fn lowest_sole(&self) -> f64 {
        let model = self.data.model();
        self.legs
            .iter()
            .map(|b| b.foot.position(&self.data).z - model.geom_size()[b.foot_geom][0])
            .fold(f64::INFINITY, f64::min)
    }

    /// Checks the start pose (positions current, raised by [`MujocoPlant::floor_lift`]): at
    /// least one hip within its leg's reach of the floor.
    pub(super) fn check_start_pose(&self) -> Result<(), PlantError> {
        let model = self.data.model();
        let key = &self.key_name;
        let bad = |message: String| PlantError::BadObject {
            path: self.path.clone(),
            message,
        };
        let mut reachable = false;
        let mut lowest_hip = (f64::INFINITY, 0.0, "");
        for (leg, b) in self.legs.iter().enumerate() {
            let radius = model.geom_size()[b.foot_geom][0];
            let hip = self.joint_anchor(b, 1);
            let reach = self.leg_length(b) + radius;
            reachable |= hip.z <= reach + BELOW_FLOOR;
            if hip.z < lowest_hip.0 {
                lowest_hip = (hip.z, reach, LEG_NAMES[leg]);
            }
        }
        if !reachable {
            let (z, reach, leg) = lowest_hip;
            return Err(bad(format!(
                "keyframe `{key}` puts the trunk out of its legs' reach: the lowest hip (`{leg}`) is {z:.3} m above the floor, its leg reaches {reach:.3} m"
            )));
        }
        Ok(())
    }
}
