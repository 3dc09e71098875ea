//! The robot's size as the scale rules read it ([`crate::model::scale`]): mass, leg
//! length, standing height and foot radius, measured on the nominal model at its start pose.

use nalgebra::Vector3;

use super::{shipped, MujocoPlant};
use crate::model::scale::RobotScale;

impl MujocoPlant {
    /// Measures the loaded model at its current (start) pose: the composite mass, the mean
    /// of each leg's hip-to-knee plus knee-to-foot-centre length, the CoM's height above the
    /// lowest sole and the largest foot radius.
    pub(super) fn measure(&self) -> RobotScale {
        let model = self.data.model();
        let d = &self.data;
        let mut leg_length = 0.0;
        let mut lowest_sole = f64::INFINITY;
        let mut foot_radius: f64 = 0.0;
        for b in &self.legs {
            let anchor =
                |k: usize| Vector3::from(d.xanchor()[model.dof_jntid()[b.dof[k]] as usize]);
            let foot = b.foot.position(d);
            leg_length += (anchor(2) - anchor(1)).norm() + (foot - anchor(2)).norm();
            let radius = model.geom_size()[b.foot_geom][0];
            lowest_sole = lowest_sole.min(foot.z - radius);
            foot_radius = foot_radius.max(radius);
        }
        RobotScale {
            mass: self.srb.mass,
            leg_length: leg_length / self.legs.len() as f64,
            stand_height: self.state.com_position.z - lowest_sole,
            foot_radius,
        }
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
