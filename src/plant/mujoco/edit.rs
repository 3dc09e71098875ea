//! Model mismatch applied to the loaded MuJoCo model: payload, link mass and inertia
//! scaling, joint damping and friction scaling, foot and floor friction, torque-limit
//! scaling and the motors' speed limit.

use std::path::Path;

use mujoco_rs::mujoco_c::mjtGeom;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

use super::MujocoPlant;
use crate::model::params::SrbParams;
use crate::plant::mismatch::{add_point_mass, Inertial, Mismatch};
use crate::plant::terrain::Terrain;
use crate::plant::PlantError;

impl MujocoPlant {
    /// Loads `path` (starting from `keyframe`, see [`MujocoPlant::load_keyed`]) with
    /// `mismatch` applied to the simulated robot. [`Plant::srb_params`]
    /// stays the nominal model's (what a controller that does not know of the mismatch plans
    /// with); [`MujocoPlant::actual_srb_params`] gives the changed robot's.
    pub fn load_with(
        path: impl AsRef<Path>,
        mismatch: &Mismatch,
        terrain: &Terrain,
        keyframe: Option<&str>,
    ) -> Result<Self, PlantError> {
        let mut plant = Self::load_keyed(path, terrain, keyframe)?;
        if mismatch.is_nominal_plant() {
            return Ok(plant);
        }
        if let Err(e) = mismatch.check() {
            return Err(PlantError::InvalidInput {
                what: "mismatch",
                detail: e.to_string(),
            });
        }
        let trunk = plant.trunk;
        let legs: Vec<usize> = plant
            .robot_bodies()
            .into_iter()
            .filter(|&b| b != trunk)
            .collect();
        let feet: Vec<usize> = plant.legs.iter().map(|l| l.foot_geom).collect();
        let dofs: Vec<usize> = plant.legs.iter().flat_map(|l| l.dof).collect();
        // SAFETY: only values change (masses, inertias, CoM positions and frames, friction);
        // no size, count, index or address, as `model_mut` requires.
        let model = unsafe { plant.data.model_mut() };
        for &b in &legs {
            model.body_mass_mut()[b] *= mismatch.link_mass_scale;
            for k in 0..3 {
                model.body_inertia_mut()[b][k] *=
                    mismatch.link_inertia_scale * mismatch.link_mass_scale;
            }
        }
        for &dof in &dofs {
            model.dof_damping_mut()[dof] *= mismatch.joint_damping_scale;
            model.dof_frictionloss_mut()[dof] *= mismatch.joint_friction_scale;
        }
        if mismatch.payload_mass > 0.0 {
            let q = model.body_iquat()[trunk];
            let body = Inertial {
                mass: model.body_mass()[trunk],
                com: Vector3::from(model.body_ipos()[trunk]),
                principal: Vector3::from(model.body_inertia()[trunk]),
                axes: UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3])),
            };
            let out = add_point_mass(
                &body,
                mismatch.payload_mass,
                &Vector3::from(mismatch.payload_offset),
            );
            model.body_mass_mut()[trunk] = out.mass;
            model.body_ipos_mut()[trunk] = out.com.into();
            model.body_inertia_mut()[trunk] = out.principal.into();
            let a = out.axes.quaternion();
            model.body_iquat_mut()[trunk] = [a.w, a.i, a.j, a.k];
        }
        // MuJoCo uses the larger of two geoms' sliding friction: a floor (or foot) friction
        // set below the other side's would silently change nothing (checked below).
        let (mut foot_mu, mut floor_mu) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
        for g in 0..model.ffi().ngeom as usize {
            let is_foot = feet.contains(&g);
            let is_floor = model.geom_bodyid()[g] == 0
                && model.geom_type()[g] as i32 == mjtGeom::mjGEOM_PLANE as i32;
            let mu = if is_foot {
                mismatch.foot_friction
            } else if is_floor {
                mismatch.floor_friction
            } else {
                None
            };
            if let Some(mu) = mu {
                model.geom_friction_mut()[g][0] = mu;
            }
            let now = model.geom_friction()[g][0];
            if is_foot {
                foot_mu = foot_mu.max(now);
            } else if is_floor {
                floor_mu = floor_mu.max(now);
            }
        }
        for (field, set, other_side, other) in [
            ("floor_friction", mismatch.floor_friction, "feet's", foot_mu),
            ("foot_friction", mismatch.foot_friction, "floor's", floor_mu),
        ] {
            if let Some(mu) = set {
                if other > mu {
                    return Err(PlantError::InvalidInput {
                        what: "mismatch",
                        detail: format!(
                            "`{field}` = {mu} has no effect: MuJoCo uses the larger of two geoms' friction and the {other_side} is {other}; set both `floor_friction` and `foot_friction`"
                        ),
                    });
                }
            }
        }
        plant.motor_speed_limit = mismatch.motor_speed_limit;
        for limit in plant.torque_limits.iter_mut() {
            limit[0] *= mismatch.torque_limit_scale;
            limit[1] *= mismatch.torque_limit_scale;
        }
        plant.data.set_const();
        plant.reset()?;
        Ok(plant)
    }

    /// SRB parameters of the simulated robot (with any mismatch) at the current pose (the
    /// `stand` pose right after loading).
    pub fn actual_srb_params(&self) -> SrbParams {
        self.composite_params()
    }
}
