//! The robot's sensors in the MJCF, bound by what they measure rather than by name: an IMU
//! (`framequat`, `gyro`, `accelerometer`) on a site of the trunk, a `jointpos` and a
//! `jointvel` sensor on every leg joint, and a `touch` sensor on every foot site.
//!
//! MuJoCo computes the position and velocity sensors in `mj_step1` (the new state) and the
//! acceleration and force ones in `mj_step2` (over the step just taken), so after a plant
//! step the accelerometer and the touch sensors hold the step that led to the state.

use mujoco_rs::mujoco_c::mjtSensor;
use mujoco_rs::prelude::*;
use nalgebra::Vector3;

use super::feet::FootPoint;
use super::{LegBinding, MujocoPlant};
use crate::plant::{PlantError, Sensors, LEG_NAMES, NJOINTS};

/// Addresses in `sensordata` of every sensor the estimator reads.
#[derive(Clone, Debug)]
pub(super) struct SensorBinding {
    orientation: usize,
    gyro: usize,
    accelerometer: usize,
    joint_positions: [usize; NJOINTS],
    joint_velocities: [usize; NJOINTS],
    touch: [usize; 4],
}

/// The `sensordata` address of the first sensor of `kind` on object `id` of `objtype`,
/// with `dim` values.
fn find(
    model: &MjModel,
    kind: mjtSensor,
    objtype: MjtObjBase,
    accept: impl Fn(usize) -> bool,
    dim: i32,
) -> Option<usize> {
    (0..model.ffi().nsensor as usize)
        .find(|&s| {
            model.sensor_type()[s] == kind
                && model.sensor_objtype()[s] == objtype
                && model.sensor_dim()[s] == dim
                && accept(model.sensor_objid()[s] as usize)
        })
        .map(|s| model.sensor_adr()[s] as usize)
}

/// A sensor the estimator needs that the model lacks (reported when a run asks for it).
#[derive(Clone, Debug, thiserror::Error)]
#[error("{0}")]
pub(super) struct MissingSensor(String);

/// Binds the sensors, or says which is missing.
pub(super) fn bind(
    model: &MjModel,
    trunk: usize,
    legs: &[LegBinding],
    joint_ids: &[usize; NJOINTS],
) -> Result<SensorBinding, MissingSensor> {
    let on_trunk = |site: usize| model.site_bodyid()[site] as usize == trunk;
    let site = MjtObjBase::mjOBJ_SITE;
    let trunk_name = model
        .id_to_name(MjtObjBase::mjOBJ_BODY, trunk)
        .unwrap_or("trunk")
        .to_string();
    let imu = |kind, name: &str, dim| {
        find(model, kind, site, on_trunk, dim).ok_or_else(|| {
            MissingSensor(format!(
                "no `{name}` sensor on a site of body `{trunk_name}`"
            ))
        })
    };
    let orientation = imu(mjtSensor::mjSENS_FRAMEQUAT, "framequat", 4)?;
    let gyro = imu(mjtSensor::mjSENS_GYRO, "gyro", 3)?;
    let accelerometer = imu(mjtSensor::mjSENS_ACCELEROMETER, "accelerometer", 3)?;
    let joint = MjtObjBase::mjOBJ_JOINT;
    let on_joint = |kind, name: &str, j: usize| {
        find(model, kind, joint, |id| id == joint_ids[j], 1).ok_or_else(|| {
            let joint_name = model
                .id_to_name(joint, joint_ids[j])
                .unwrap_or_default()
                .to_string();
            MissingSensor(format!("no `{name}` sensor on joint `{joint_name}`"))
        })
    };
    let mut joint_positions = [0; NJOINTS];
    let mut joint_velocities = [0; NJOINTS];
    for j in 0..NJOINTS {
        joint_positions[j] = on_joint(mjtSensor::mjSENS_JOINTPOS, "jointpos", j)?;
        joint_velocities[j] = on_joint(mjtSensor::mjSENS_JOINTVEL, "jointvel", j)?;
    }
    let mut touch = [0; 4];
    for (leg, b) in legs.iter().enumerate() {
        // On the foot site; for a foot read at its geom, on any site of the geom's body.
        let foot_body = model.geom_bodyid()[b.foot_geom] as usize;
        let on_foot = |s: usize| match b.foot {
            FootPoint::Site(id) => s == id,
            FootPoint::Geom(_) => model.site_bodyid()[s] as usize == foot_body,
        };
        touch[leg] = find(model, mjtSensor::mjSENS_TOUCH, site, on_foot, 1).ok_or_else(|| {
            let name = |kind, id| model.id_to_name(kind, id).unwrap_or("#?").to_string();
            MissingSensor(match b.foot {
                FootPoint::Site(id) => format!(
                    "no `touch` sensor on site `{}`",
                    name(MjtObjBase::mjOBJ_SITE, id)
                ),
                FootPoint::Geom(_) => format!(
                    "no `touch` sensor on a site of body `{}` (leg {})",
                    name(MjtObjBase::mjOBJ_BODY, foot_body),
                    LEG_NAMES[leg]
                ),
            })
        })?;
    }
    Ok(SensorBinding {
        orientation,
        gyro,
        accelerometer,
        joint_positions,
        joint_velocities,
        touch,
    })
}

impl MujocoPlant {
    /// Every sensor's reading now, noise-free.
    pub fn read_sensors(&self) -> Result<Sensors, PlantError> {
        let b = self
            .sensor_binding
            .as_ref()
            .map_err(|missing| PlantError::BadObject {
                path: self.path.clone(),
                message: missing.to_string(),
            })?;
        let d = self.data.sensordata();
        let v3 = |a: usize| Vector3::new(d[a], d[a + 1], d[a + 2]);
        let o = b.orientation;
        Ok(Sensors {
            time: self.data.time(),
            orientation: [d[o], d[o + 1], d[o + 2], d[o + 3]],
            gyro: v3(b.gyro),
            accelerometer: v3(b.accelerometer),
            joint_positions: b.joint_positions.map(|a| d[a]),
            joint_velocities: b.joint_velocities.map(|a| d[a]),
            foot_forces: b.touch.map(|a| d[a]),
        })
    }
}
