//! The model's facts for `quadlab inspect` and tests: bodies and masses, joints, actuators,
//! feet, contacts.

use crate::model::legs;
use std::path::PathBuf;

use mujoco_rs::mujoco_c::mjtJoint;
use mujoco_rs::prelude::*;
use nalgebra::Vector3;

use super::feet::FootPoint;
use super::{ActuatorKind, FootRule, MujocoPlant};
use crate::model::params::SrbParams;
use crate::plant::{PlantError, JOINT_SUFFIXES, LEG_NAMES};

/// One foot as `quadlab inspect` reports it.
#[derive(Clone, Debug)]
pub struct FootInfo {
    /// The leg (`FR`, `FL`, `RR`, `RL`).
    pub leg: &'static str,
    /// The point read as the foot: ``site `FR_foot` `` or ``geom `FR` ``.
    pub point: String,
    /// The discovery rule that found it.
    pub rule: FootRule,
    /// Position at the start pose (world, m).
    pub position: Vector3<f64>,
}

/// A model fact sheet for `quadlab inspect`.
#[derive(Clone, Debug)]
pub struct ModelInfo {
    /// The model file.
    pub path: PathBuf,
    /// Bodies of the robot: name and mass (kg).
    pub bodies: Vec<(String, f64)>,
    /// SRB parameters at the start pose.
    pub srb: SrbParams,
    /// Joints: name and range (rad).
    pub joints: Vec<(String, [f64; 2])>,
    /// Actuators: name, joint, what the model file made it, and the torque limits the
    /// plant applies (N·m).
    pub actuators: Vec<(String, String, ActuatorKind, [f64; 2])>,
    /// The keyframe the robot starts from.
    pub keyframe: String,
    /// Feet: how each was found and where it is at the start pose.
    pub feet: Vec<FootInfo>,
    /// Physics timestep (s).
    pub timestep: f64,
    /// Trunk height at the start pose (m).
    pub stand_height: f64,
}

impl MujocoPlant {
    /// Pairs of geom names in contact, for checking what touches the floor.
    pub fn contact_pairs(&self) -> Vec<(String, String)> {
        let model = self.data.model();
        let name = |g: i32| {
            model
                .id_to_name(MjtObjBase::mjOBJ_GEOM, g as usize)
                .map(str::to_string)
                .unwrap_or_else(|| format!("geom#{g}"))
        };
        self.data
            .contact()
            .iter()
            .map(|c| (name(c.geom1), name(c.geom2)))
            .collect()
    }

    /// Names of the foot geoms, in [`LEG_NAMES`] order.
    pub fn foot_geom_names(&self) -> Vec<String> {
        let model = self.data.model();
        self.legs
            .iter()
            .map(|l| {
                model
                    .id_to_name(MjtObjBase::mjOBJ_GEOM, l.foot_geom)
                    .map(str::to_string)
                    .unwrap_or_else(|| format!("geom#{}", l.foot_geom))
            })
            .collect()
    }

    /// The model's facts, for `quadlab inspect`.
    pub fn info(&mut self) -> Result<ModelInfo, PlantError> {
        self.reset()?;
        let model = self.data.model();
        let name_of = |kind: MjtObjBase, id: usize| {
            model
                .id_to_name(kind, id)
                .map(str::to_string)
                .unwrap_or_else(|| format!("#{id}"))
        };
        let bodies = self
            .robot_bodies()
            .into_iter()
            .map(|b| (name_of(MjtObjBase::mjOBJ_BODY, b), model.body_mass()[b]))
            .collect();
        let joints = (0..model.ffi().njnt as usize)
            .filter(|&j| model.jnt_type()[j] == mjtJoint::mjJNT_HINGE)
            .map(|j| (name_of(MjtObjBase::mjOBJ_JOINT, j), model.jnt_range()[j]))
            .collect();
        let actuators = self
            .legs
            .iter()
            .enumerate()
            .flat_map(|(leg, b)| (0..3).map(move |k| (leg, k, b.actuator[k])))
            .map(|(leg, k, a)| {
                (
                    name_of(MjtObjBase::mjOBJ_ACTUATOR, a),
                    format!("{}_{}", LEG_NAMES[leg], JOINT_SUFFIXES[k]),
                    self.actuator_kinds[legs::index(leg, k)],
                    self.torque_limits[legs::index(leg, k)],
                )
            })
            .collect();
        let feet = self
            .legs
            .iter()
            .enumerate()
            .map(|(leg, b)| {
                let point = match b.foot {
                    FootPoint::Site(site) => {
                        format!("site `{}`", name_of(MjtObjBase::mjOBJ_SITE, site))
                    }
                    FootPoint::Geom(geom) => {
                        format!("geom `{}`", name_of(MjtObjBase::mjOBJ_GEOM, geom))
                    }
                };
                FootInfo {
                    leg: LEG_NAMES[leg],
                    point,
                    rule: b.foot_rule,
                    position: self.state.feet[leg].position,
                }
            })
            .collect();
        Ok(ModelInfo {
            path: self.path.clone(),
            bodies,
            srb: self.srb.clone(),
            joints,
            actuators,
            feet,
            keyframe: self.key_name.clone(),
            timestep: self.timestep(),
            stand_height: self.state.trunk_position.z,
        })
    }
}
