//! State extraction: the plain [`RobotState`] read from `mjData` after every step.

use crate::model::legs;
use nalgebra::{Matrix3, Vector3};

use super::feet::FootPoint;
use mujoco_rs::prelude::*;

use super::{mat3, LegBinding, MujocoPlant};
use crate::model::rotation::euler_zyx;
use crate::plant::{FootState, RobotState};

/// The feet's contact sensor threshold until [`MujocoPlant::set_contact_threshold`] (N; the
/// scenario default, `plant.contact_threshold`).
pub const CONTACT_THRESHOLD: f64 = 6.0;

impl MujocoPlant {
    /// The feet's contact sensor: a foot reports contact while the vertical ground force on
    /// it exceeds `newtons` (the state is re-read at once).
    pub fn set_contact_threshold(&mut self, newtons: f64) {
        self.contact_threshold = newtons;
        self.refresh_state();
    }

    /// Re-reads the plain state from `mjData` (positions and velocities must be current),
    /// with the feet's last forces and the contact sensor on them.
    pub(super) fn refresh_state(&mut self) {
        self.read_kinematics();
        for (leg, foot) in self.state.feet.iter_mut().enumerate() {
            foot.force = self.foot_forces[leg];
        }
        // The foot's contact sensor: what a real robot has, a threshold on the foot force.
        for foot in self.state.feet.iter_mut() {
            foot.contact = foot.force.z > self.contact_threshold;
        }
    }

    /// Reads everything but the feet's forces and contacts from `mjData`: kinematics
    /// (`mj_kinematics`, `mj_comPos`), velocities (`mj_comVel`) and the bias forces
    /// (`mj_rne`) must be current, as after `mj_step1` or `mj_forward`.
    pub(super) fn read_kinematics(&mut self) {
        self.data.subtree_vel();
        let trunk = self.trunk;
        let jacp = &mut self.jacp;
        let d = &self.data;
        let rotation = mat3(&d.xmat()[trunk]);
        let qpos = d.qpos();
        let qvel = d.qvel();
        let bias = d.qfrc_bias();
        let damping = d.model().dof_damping();
        let frictionloss = d.model().dof_frictionloss();
        let (free, dof) = (self.free_qpos, self.trunk_dof);
        let mut state = RobotState {
            time: d.time(),
            com_position: Vector3::from(d.subtree_com()[trunk]),
            com_velocity: Vector3::from(d.subtree_linvel()[trunk]),
            trunk_position: Vector3::from(d.xpos()[trunk]),
            trunk_velocity: Vector3::new(qvel[dof], qvel[dof + 1], qvel[dof + 2]),
            trunk_quaternion: [
                qpos[free + 3],
                qpos[free + 4],
                qpos[free + 5],
                qpos[free + 6],
            ],
            euler: euler_zyx(&rotation),
            rotation,
            omega_body: Vector3::new(qvel[dof + 3], qvel[dof + 4], qvel[dof + 5]),
            ..RobotState::default()
        };
        for (leg, b) in self.legs.iter().enumerate() {
            for k in 0..3 {
                state.joint_positions[legs::index(leg, k)] = qpos[b.qpos[k]];
                state.joint_velocities[legs::index(leg, k)] = qvel[b.dof[k]];
                state.joint_bias[legs::index(leg, k)] = bias[b.dof[k]];
                state.joint_damping[legs::index(leg, k)] = damping[b.dof[k]];
                state.joint_frictionloss[legs::index(leg, k)] = frictionloss[b.dof[k]];
            }
        }
        for (leg, b) in self.legs.iter().enumerate() {
            state.feet[leg] = read_foot(d, b, jacp, qvel);
        }
        self.state = state;
    }

    /// Reads the ground reaction force on each foot from the contacts and their solved
    /// forces. Only valid where `efc_force` belongs to `contact` — after `mj_forward` or
    /// after `mj_step2` (before the next `mj_step1` finds new contacts, whose rows would
    /// index last step's forces): the forces the feet felt over that step.
    pub(super) fn read_foot_forces(&mut self) {
        let d = &self.data;
        let mut forces = [Vector3::zeros(); 4];
        for (i, c) in d.contact().iter().enumerate() {
            let leg = self
                .legs
                .iter()
                .position(|b| b.foot_geom as i32 == c.geom1 || b.foot_geom as i32 == c.geom2);
            let Some(leg) = leg else { continue };
            let local = d.contact_force(i);
            let frame = &c.frame;
            let mut world = Vector3::zeros();
            for axis in 0..3 {
                world += Vector3::new(frame[3 * axis], frame[3 * axis + 1], frame[3 * axis + 2])
                    * local[axis];
            }
            // mj_contactForce gives the force geom1 exerts on geom2 along the normal
            // (which points from geom1 to geom2).
            let on_foot = if c.geom2 == self.legs[leg].foot_geom as i32 {
                world
            } else {
                -world
            };
            forces[leg] += on_foot;
        }
        self.foot_forces = forces;
    }
}

/// Leg `b`'s foot from `mjData` `d` at joint speeds `qvel`: its point, velocity, the lowest
/// point's velocity and the 3×3 Jacobian of its leg's joints (`jacp`: a buffer kept between
/// steps); no force or contact yet.
fn read_foot(
    d: &MjData<Box<MjModel>>,
    b: &LegBinding,
    jacp: &mut Vec<f64>,
    qvel: &[f64],
) -> FootState {
    let nv = qvel.len();
    // Translational Jacobian of the foot site, 3 × nv, row-major, into a buffer kept
    // between steps (`MjData::jac_site` returns new vectors every call).
    jacp.resize(3 * nv, 0.0);
    // SAFETY: model and data are valid and belong together; `jacp` holds 3 nv
    // numbers; the site or geom id was resolved from this model at bind time; no
    // rotational Jacobian is asked for.
    unsafe {
        let (m, dd, jp, jr) = (
            d.model().ffi(),
            d.ffi(),
            jacp.as_mut_ptr(),
            std::ptr::null_mut(),
        );
        match b.foot {
            FootPoint::Site(site) => mujoco_rs::mujoco_c::mj_jacSite(m, dd, jp, jr, site as i32),
            FootPoint::Geom(geom) => mujoco_rs::mujoco_c::mj_jacGeom(m, dd, jp, jr, geom as i32),
        }
    }
    let mut velocity = Vector3::zeros();
    for r in 0..3 {
        velocity[r] = (0..nv).map(|c| jacp[r * nv + c] * qvel[c]).sum();
    }
    let mut jacobian = Matrix3::zeros();
    for r in 0..3 {
        for k in 0..3 {
            jacobian[(r, k)] = jacp[r * nv + b.dof[k]];
        }
    }
    // The lowest point of the foot sphere, on the foot's body: v + ω × (−ρ e_z).
    let cvel = d.cvel()[d.model().geom_bodyid()[b.foot_geom] as usize];
    let omega = Vector3::new(cvel[0], cvel[1], cvel[2]);
    let radius = d.model().geom_size()[b.foot_geom][0];
    FootState {
        position: b.foot.position(d),
        ground_velocity: velocity + omega.cross(&Vector3::new(0.0, 0.0, -radius)),
        velocity,
        jacobian,
        contact: false,
        force: Vector3::zeros(),
    }
}
