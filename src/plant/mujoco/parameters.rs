//! The robot's parameters that its state depends on, as one list of numbers: what the
//! plant and its nominal model must share for the model's state at the true base and joints
//! to be the plant's (`NominalModel::of`). The state's kinematics depend on the bodies'
//! frames and the joints' axes, its feet on their points and radii, its velocities and bias
//! forces (`mj_comVel`, `mj_rne`) on the bodies' masses and inertias and on gravity, and
//! `joint_damping` / `joint_frictionloss` are the joints' own. Terrain is not among them:
//! it adds geoms to the world body, never bodies or joints of the robot.

use super::feet::FootPoint;
use super::MujocoPlant;

impl MujocoPlant {
    /// The parameters, in a fixed order (counts first, so models of different sizes differ).
    pub(super) fn parameters(&self) -> Vec<f64> {
        let m = self.data.model();
        let ffi = m.ffi();
        let mut p = vec![ffi.nbody as f64, ffi.njnt as f64, ffi.nv as f64];
        p.extend_from_slice(&ffi.opt.gravity);
        p.extend_from_slice(m.body_mass());
        for b in 0..ffi.nbody as usize {
            p.extend_from_slice(&m.body_inertia()[b]);
            p.extend_from_slice(&m.body_ipos()[b]);
            p.extend_from_slice(&m.body_iquat()[b]);
            p.extend_from_slice(&m.body_pos()[b]);
            p.extend_from_slice(&m.body_quat()[b]);
            p.push(m.body_parentid()[b] as f64);
        }
        for j in 0..ffi.njnt as usize {
            p.extend_from_slice(&m.jnt_axis()[j]);
            p.extend_from_slice(&m.jnt_pos()[j]);
            p.push(m.jnt_bodyid()[j] as f64);
        }
        p.extend_from_slice(m.dof_damping());
        p.extend_from_slice(m.dof_frictionloss());
        p.extend_from_slice(m.dof_armature());
        for leg in &self.legs {
            let (body, pos) = match leg.foot {
                FootPoint::Site(s) => (m.site_bodyid()[s], m.site_pos()[s]),
                FootPoint::Geom(g) => (m.geom_bodyid()[g], m.geom_pos()[g]),
            };
            p.push(body as f64);
            p.extend_from_slice(&pos);
            p.extend_from_slice(&m.geom_size()[leg.foot_geom]);
            p.extend_from_slice(&m.geom_pos()[leg.foot_geom]);
        }
        p
    }
}
