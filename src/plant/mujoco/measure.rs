//! What the loaded robot is: its bodies, its composite SRB mass and inertia, and its size as
//! the scale rules read it ([`crate::model::scale`]: mass, leg length, standing height and
//! foot radius), measured on the nominal model at its start pose.

use mujoco_rs::prelude::*;
use nalgebra::{Matrix3, Vector3};

use super::{mat3, shipped, LegBinding, MujocoPlant};
use crate::model::params::{BodyInertial, SrbParams};
use crate::model::scale::RobotScale;

impl MujocoPlant {
    /// Measures the loaded model at its current (start) pose: the composite mass, the mean
    /// of each leg's hip-to-knee plus knee-to-foot-centre length, the CoM's height above the
    /// lowest sole and the largest foot radius.
    pub(super) fn measure(&self) -> RobotScale {
        let model = self.data.model();
        let leg_length: f64 = self.legs.iter().map(|b| self.leg_length(b)).sum();
        let foot_radius = self
            .legs
            .iter()
            .map(|b| model.geom_size()[b.foot_geom][0])
            .fold(0.0, f64::max);
        RobotScale {
            mass: self.srb.mass,
            leg_length: leg_length / self.legs.len() as f64,
            stand_height: self.state.com_position.z - self.lowest_sole(),
            foot_radius,
        }
    }

    /// The world position of joint `k` of leg `b` (0 abduction, 1 thigh, 2 knee).
    pub(super) fn joint_anchor(&self, b: &LegBinding, k: usize) -> Vector3<f64> {
        let joint = self.data.model().dof_jntid()[b.dof[k]] as usize;
        Vector3::from(self.data.xanchor()[joint])
    }

    /// Leg `b`'s length now: thigh joint to knee plus knee to the foot point (m).
    pub(super) fn leg_length(&self, b: &LegBinding) -> f64 {
        let (hip, knee) = (self.joint_anchor(b, 1), self.joint_anchor(b, 2));
        (knee - hip).norm() + (b.foot.position(&self.data) - knee).norm()
    }

    /// Bodies of the robot: the trunk's subtree.
    pub(super) fn robot_bodies(&self) -> Vec<usize> {
        let model = self.data.model();
        let root = model.body_rootid()[self.trunk];
        (1..model.ffi().nbody as usize)
            .filter(|&b| model.body_rootid()[b] == root)
            .collect()
    }

    /// Composite SRB parameters at the current (stand) pose.
    pub(super) fn composite_params(&self) -> SrbParams {
        let model = self.data.model();
        let bodies: Vec<BodyInertial> = self
            .robot_bodies()
            .into_iter()
            .map(|b| {
                let frame = mat3(&self.data.ximat()[b]);
                let principal = Matrix3::from_diagonal(&Vector3::from(model.body_inertia()[b]));
                BodyInertial {
                    name: model
                        .id_to_name(MjtObjBase::mjOBJ_BODY, b)
                        .unwrap_or_default()
                        .to_string(),
                    mass: model.body_mass()[b],
                    com: Vector3::from(self.data.xipos()[b]),
                    inertia: frame * principal * frame.transpose(),
                }
            })
            .collect();
        let mut params = SrbParams::composite(&bodies, &self.state.rotation);
        params.gravity = -model.ffi().opt.gravity[2];
        params
    }

    /// What the scale rules read off this robot (the nominal model at its start pose).
    pub fn robot_scale(&self) -> RobotScale {
        self.scale
    }
}

/// The reference of the scale rules: the shipped A1's [`RobotScale`], measured once.
pub fn a1_scale() -> RobotScale {
    RobotScale::a1_with(|| {
        MujocoPlant::load(shipped::default_scene())
            .map(|a1| a1.robot_scale())
            .expect("the shipped A1 scene loads")
    })
}
