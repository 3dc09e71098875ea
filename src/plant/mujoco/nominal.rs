//! The controller's nominal model: a second copy of the robot's MJCF, loaded without any
//! mismatch, evaluated at the base and joint states the controller believes. It runs the
//! same MuJoCo functions the plant's step does for its state (`mj_kinematics`,
//! `mj_comPos`, `mj_comVel`, `mj_rne`), so on the nominal plant and the true state it gives
//! bit-identical numbers.

use crate::model::legs;
use std::path::Path;

use super::MujocoPlant;
use crate::plant::{BaseState, PlantError, RobotModel, RobotState};

/// The nominal robot, evaluated on demand.
pub struct NominalModel {
    model: MujocoPlant,
    /// Whether its parameters are the plant's ([`RobotModel::matches_plant`]).
    matches: bool,
}

impl NominalModel {
    /// Loads the model at `path` (no terrain, no mismatch), posed at `keyframe` until its
    /// first evaluation (none: the model's default start keyframe).
    pub fn load(path: &Path, keyframe: Option<&str>) -> Result<Self, PlantError> {
        Ok(Self {
            model: MujocoPlant::load_keyed(path, &Default::default(), keyframe)?,
            matches: false,
        })
    }

    /// The nominal model of `plant`, which it matches when their parameters agree bit for
    /// bit ([`MujocoPlant::parameters`]).
    pub fn of(plant: &MujocoPlant) -> Result<Self, PlantError> {
        let mut nominal = Self::load(&plant.path, Some(&plant.key_name))?;
        let bits = |p: Vec<f64>| p.into_iter().map(f64::to_bits).collect::<Vec<_>>();
        nominal.matches = bits(nominal.model.parameters()) == bits(plant.parameters());
        Ok(nominal)
    }
}

impl RobotModel for NominalModel {
    fn evaluate(&mut self, base: &BaseState) -> &RobotState {
        let m = &mut self.model;
        m.write_pose(&base.position, &base.quaternion, &base.joint_positions);
        let dof = m.trunk_dof;
        let qvel = m.data.qvel_mut();
        qvel[dof..dof + 3].copy_from_slice(base.velocity.as_slice());
        qvel[dof + 3..dof + 6].copy_from_slice(base.omega_body.as_slice());
        for (leg, b) in m.legs.iter().enumerate() {
            for k in 0..3 {
                qvel[b.dof[k]] = base.joint_velocities[legs::index(leg, k)];
            }
        }
        // SAFETY: model and data belong together and are valid; these are the stages of
        // mj_step1 that the state reads, and `qfrc_bias` is the data's own nv-long array
        // (as mj_fwdVelocity passes it).
        unsafe {
            let model = m.data.model().ffi() as *const _;
            let data = m.data.ffi_mut();
            data.time = base.time;
            mujoco_rs::mujoco_c::mj_kinematics(model, data);
            mujoco_rs::mujoco_c::mj_comPos(model, data);
            mujoco_rs::mujoco_c::mj_comVel(model, data);
            let bias = data.qfrc_bias;
            mujoco_rs::mujoco_c::mj_rne(model, data, 0, bias);
        }
        m.read_kinematics();
        &m.state
    }

    fn foot_radii(&self) -> [f64; 4] {
        let model = self.model.data.model();
        self.model
            .legs
            .each_ref()
            .map(|b| model.geom_size()[b.foot_geom][0])
    }

    fn matches_plant(&self) -> bool {
        self.matches
    }
}
