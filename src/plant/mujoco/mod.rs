//! The MuJoCo plant: a Unitree-named quadruped MJCF simulated with full leg dynamics.
//!
//! Every object is bound by name once at load (`trunk` or `base`,
//! `{leg}_{hip,thigh,calf}_joint`, the actuator driving each joint, the foot by the rules of
//! [`feet`]), so any MJCF that follows the Unitree naming can serve as the plant.
//!
//! A step runs MuJoCo's `mj_step2` (actuation, constraints, integration) then `mj_step1`
//! (kinematics and velocities of the new state), so the state read after [`MujocoPlant::step`]
//! is consistent with the positions it reports at no extra `mj_forward`.
//!
//! Split by concern: this file binds the model and steps it; [`edit`] applies model
//! mismatch, [`state`] extracts the plain state, [`inspect`] lists the model's facts,
//! [`geometry`] gives the drawing geometry and body poses.

use crate::model::legs;
use std::path::{Path, PathBuf};

use mujoco_rs::mujoco_c::{mjtJoint, mjtTrn};
use mujoco_rs::prelude::*;
use nalgebra::{Matrix3, Vector3};

mod actuators;
mod cache;
mod edit;
mod feet;
mod geometry;
mod inspect;
mod keyframe;
mod measure;
mod nominal;
mod parameters;
mod sensors;
pub mod shipped;
mod stand_pose;
mod state;
mod terrain;
mod warnings;

use actuators::speed_limited;
pub use state::CONTACT_THRESHOLD;
use warnings::WARNING_NAMES;

pub use actuators::ActuatorKind;
pub use feet::FootRule;
pub use inspect::ModelInfo;
pub use measure::a1_scale;
pub use nominal::NominalModel;

use super::terrain::Terrain;
use super::visual::{BodyPose, Visual};
use super::{
    JointTorques, LegCommand, Plant, PlantError, RobotModel, RobotState, Sensors, JOINT_SUFFIXES,
    LEG_NAMES, NJOINTS,
};
use crate::model::params::SrbParams;
use crate::model::scale::RobotScale;

/// The version of the MuJoCo library loaded at run time (`mj_versionString`; quadlab is
/// built and fetched for 3.17.0: mujoco-rs 7.0.0, the mujoco 3.17.0 wheel).
pub fn mujoco_version() -> String {
    // SAFETY: MuJoCo returns a pointer to a static, NUL-terminated string.
    unsafe { std::ffi::CStr::from_ptr(mujoco_rs::mujoco_c::mj_versionString()) }
        .to_string_lossy()
        .into_owned()
}
/// Name of the trunk body.
pub const TRUNK: &str = "trunk";
/// Name of the keyframe a model starts from unless the scenario names one.
pub const STAND_KEY: &str = "stand";

/// Indices of one leg's objects.
#[derive(Clone, Debug)]
struct LegBinding {
    qpos: [usize; 3],
    dof: [usize; 3],
    actuator: [usize; 3],
    /// Where the foot is read (a site, or the foot geom's centre).
    foot: feet::FootPoint,
    /// The geom that touches the ground.
    foot_geom: usize,
    /// The rule that found the foot.
    foot_rule: FootRule,
}

/// The MuJoCo-simulated robot.
pub struct MujocoPlant {
    path: PathBuf,
    data: MjData<Box<MjModel>>,
    trunk: usize,
    trunk_dof: usize,
    /// Address of the trunk's free joint in `qpos`.
    free_qpos: usize,
    legs: [LegBinding; 4],
    torque_limits: [[f64; 2]; NJOINTS],
    model_torque_limits: [[f64; 2]; NJOINTS],
    /// The start keyframe: index and name.
    key: usize,
    key_name: String,
    /// How far the start keyframe is raised so that its lowest foot rests on the floor (m;
    /// zero for a keyframe whose feet are on or above it).
    lift: f64,
    /// The stand pose made from the model when the keyframe cannot be stood on (`qpos`), and
    /// why.
    made_pose: Option<(Vec<f64>, String)>,
    /// What drove each joint in the model file.
    actuator_kinds: [ActuatorKind; NJOINTS],
    warning_baseline: Vec<i32>,
    state: RobotState,
    srb: SrbParams,
    /// Workspace for the foot Jacobians (3 × nv).
    jacp: Vec<f64>,
    /// The feet's contact sensor threshold on the vertical ground force (N).
    contact_threshold: f64,
    /// The ground reaction force on each foot over the last step (world, N).
    foot_forces: [Vector3<f64>; 4],
    /// The sensors the estimator reads, or which one the model lacks.
    sensor_binding: Result<sensors::SensorBinding, sensors::MissingSensor>,
    /// Joint speed at which a motor's torque has fallen to zero (rad/s; none: no limit).
    motor_speed_limit: Option<f64>,
    /// The nominal model's size at its start pose, for the scale rules.
    scale: RobotScale,
}

/// The trunk body (`trunk`, Unitree's A1/Go1 naming, else `base`, Go2's), its free
/// joint's first degree of freedom and first `qpos` entry.
fn find_trunk(model: &MjModel, path: &Path) -> Result<(usize, usize, usize), PlantError> {
    let (trunk, name) = [TRUNK, "base"]
        .into_iter()
        .find_map(|name| Some((model.name_to_id(MjtObjBase::mjOBJ_BODY, name)?, name)))
        .ok_or_else(|| missing(path, "body", TRUNK))?;
    let trunk_joint = (0..model.ffi().njnt as usize)
        .find(|&j| {
            model.jnt_bodyid()[j] as usize == trunk && model.jnt_type()[j] == mjtJoint::mjJNT_FREE
        })
        .ok_or_else(|| PlantError::BadObject {
            path: path.to_path_buf(),
            message: format!("body `{name}` has no free joint"),
        })?;
    Ok((
        trunk,
        model.jnt_dofadr()[trunk_joint] as usize,
        model.jnt_qposadr()[trunk_joint] as usize,
    ))
}

/// What binding the legs finds: each leg's joints, actuators and foot, and per joint (in
/// leg-major order) its id, its actuator's kind and its torque limits.
struct BoundLegs {
    legs: [LegBinding; 4],
    joint_ids: [usize; NJOINTS],
    actuator_kinds: [ActuatorKind; NJOINTS],
    torque_limits: [[f64; 2]; NJOINTS],
}

/// Finds each leg's hinge joints `{leg}_{suffix}`, the actuator driving each (a position or
/// velocity servo becomes a torque source, `actuators::torque_source`) and the foot.
fn bind_legs(model: &mut MjModel, path: &Path) -> Result<BoundLegs, PlantError> {
    let mut torque_limits = [[0.0; 2]; NJOINTS];
    let mut actuator_kinds = [ActuatorKind::Motor; NJOINTS];
    let mut joint_ids = [0; NJOINTS];
    let mut bound = Vec::with_capacity(4);
    for (leg, leg_name) in LEG_NAMES.iter().enumerate() {
        let mut qpos = [0; 3];
        let mut dof = [0; 3];
        let mut actuator = [0; 3];
        for (k, suffix) in JOINT_SUFFIXES.iter().enumerate() {
            let name = format!("{leg_name}_{suffix}");
            let joint = model
                .name_to_id(MjtObjBase::mjOBJ_JOINT, &name)
                .ok_or_else(|| missing(path, "joint", &name))?;
            if model.jnt_type()[joint] != mjtJoint::mjJNT_HINGE {
                return Err(PlantError::BadObject {
                    path: path.to_path_buf(),
                    message: format!("joint `{name}` is not a hinge"),
                });
            }
            joint_ids[legs::index(leg, k)] = joint;
            qpos[k] = model.jnt_qposadr()[joint] as usize;
            dof[k] = model.jnt_dofadr()[joint] as usize;
            let act = (0..model.ffi().nu as usize)
                .find(|&a| {
                    model.actuator_trntype()[a] == mjtTrn::mjTRN_JOINT
                        && model.actuator_trnid()[a][0] as usize == joint
                })
                .ok_or_else(|| PlantError::BadObject {
                    path: path.to_path_buf(),
                    message: format!("no actuator drives joint `{name}`"),
                })?;
            let (kind, [lo, hi]) = actuators::torque_source(model, act, &name, path)?;
            actuator_kinds[legs::index(leg, k)] = kind;
            torque_limits[legs::index(leg, k)] = [lo, hi];
            actuator[k] = act;
        }
        let knee = joint_ids[legs::index(leg, legs::KNEE)];
        let foot = feet::find(model, leg_name, knee, path)?;
        bound.push(LegBinding {
            qpos,
            dof,
            actuator,
            foot: foot.point,
            foot_geom: foot.geom,
            foot_rule: foot.rule,
        });
    }
    Ok(BoundLegs {
        legs: bound.try_into().expect("four legs were bound"),
        joint_ids,
        actuator_kinds,
        torque_limits,
    })
}

fn missing(path: &Path, kind: &'static str, name: &str) -> PlantError {
    PlantError::MissingObject {
        path: path.to_path_buf(),
        kind,
        name: name.to_string(),
    }
}

impl MujocoPlant {
    /// Loads `path`, binds every object by name and resets to its start keyframe (`stand`,
    /// else the model's only or first one).
    ///
    /// A path `<shipped>/NAME` names a model compiled into the binary ([`shipped::FILES`]).
    pub fn load(path: impl AsRef<Path>) -> Result<Self, PlantError> {
        Self::load_keyed(path, &Terrain::default(), None)
    }

    /// Loads the scene at `path` with `terrain` added to it (see `terrain.rs`).
    pub fn load_on(path: impl AsRef<Path>, terrain: &Terrain) -> Result<Self, PlantError> {
        Self::load_keyed(path, terrain, None)
    }

    /// Loads the scene at `path` with `terrain` added to it, starting from the keyframe
    /// named `keyframe` (none: `stand`, else the model's only or first one).
    pub fn load_keyed(
        path: impl AsRef<Path>,
        terrain: &Terrain,
        keyframe: Option<&str>,
    ) -> Result<Self, PlantError> {
        let path = path.as_ref().to_path_buf();
        let builtin = path
            .to_str()
            .and_then(|p| p.strip_prefix(shipped::PREFIX))
            .map(str::to_string);
        if let Some(name) = &builtin {
            if !shipped::FILES.iter().any(|(f, _)| f == name) {
                return Err(PlantError::FileNotFound { path });
            }
        } else if !path.is_file() {
            return Err(PlantError::FileNotFound { path });
        }
        let terrain_key = terrain.key();
        let key = cache::key(&path, builtin.as_deref(), &terrain_key);
        let model = cache::get_or_compile(&key, || {
            let compiled = if !terrain.is_flat() {
                terrain::load(&path, terrain).map_err(|e| e.to_string())
            } else if let Some(name) = &builtin {
                shipped::load(name).map_err(|e| e.to_string())
            } else {
                MjModel::from_xml(&path).map_err(|e| e.to_string())
            };
            compiled.map_err(|message| PlantError::Load {
                path: path.clone(),
                message: one_line(&message),
            })
        })?;
        Self::bind(path, model, keyframe)
    }

    /// Binds a compiled model: finds the trunk, legs, feet and actuators.
    fn bind(path: PathBuf, mut model: MjModel, keyframe: Option<&str>) -> Result<Self, PlantError> {
        let timestep = model.ffi().opt.timestep;
        if !(timestep.is_finite() && timestep > 0.0 && timestep <= 0.1) {
            return Err(PlantError::BadObject {
                path: path.clone(),
                message: format!("option timestep = {timestep} s must be in (0, 0.1]"),
            });
        }
        let (trunk, trunk_dof, free_qpos) = find_trunk(&model, &path)?;
        let (key, key_name) = keyframe::choose(&model, keyframe, &path)?;
        let BoundLegs {
            legs,
            joint_ids,
            actuator_kinds,
            torque_limits,
        } = bind_legs(&mut model, &path)?;
        let sensor_binding = sensors::bind(&model, trunk, &legs, &joint_ids);
        let data = MjData::new(Box::new(model));
        let mut plant = Self {
            path,
            data,
            trunk,
            trunk_dof,
            free_qpos,
            legs,
            torque_limits,
            model_torque_limits: torque_limits,
            key,
            key_name,
            lift: 0.0,
            made_pose: None,
            actuator_kinds,
            warning_baseline: vec![0; WARNING_NAMES.len()],
            state: RobotState::default(),
            srb: SrbParams {
                mass: 0.0,
                inertia: Matrix3::zeros(),
                gravity: 0.0,
            },
            jacp: Vec::new(),
            contact_threshold: CONTACT_THRESHOLD,
            foot_forces: [Vector3::zeros(); 4],
            sensor_binding,
            motor_speed_limit: None,
            scale: RobotScale {
                mass: 0.0,
                leg_length: 0.0,
                stand_height: 0.0,
                foot_radius: 0.0,
            },
        };
        plant.settle_start_pose()?;
        plant.srb = plant.composite_params();
        plant.scale = plant.measure();
        Ok(plant)
    }

    /// Resets to the start keyframe, raised by [`MujocoPlant::keyframe_lift`] (time 0, no
    /// external forces).
    pub fn reset(&mut self) -> Result<(), PlantError> {
        self.data
            .reset_keyframe(self.key)
            .map_err(|e| PlantError::BadObject {
                path: self.path.clone(),
                message: format!("cannot reset to keyframe `{}`: {e}", self.key_name),
            })?;
        if let Some((qpos, _)) = &self.made_pose {
            self.data.qpos_mut().copy_from_slice(qpos);
        }
        if self.lift > 0.0 {
            let z = self.free_qpos + 2;
            self.data.qpos_mut()[z] += self.lift;
        }
        self.data.forward();
        self.read_foot_forces();
        self.warning_baseline = self.warning_counts();
        self.refresh_state();
        self.check_warnings()
    }

    /// The current state.
    pub fn state(&self) -> &RobotState {
        &self.state
    }

    /// SRB parameters of the loaded model at the `stand` pose: total mass and composite
    /// inertia about the CoM in the trunk frame.
    pub fn srb_params(&self) -> &SrbParams {
        &self.srb
    }

    /// Physics timestep (s).
    pub fn timestep(&self) -> f64 {
        self.data.model().ffi().opt.timestep
    }

    /// Joint torque limits `[min, max]` the plant applies, per joint, leg-major (N·m):
    /// the model's motor ranges times any mismatch scale.
    pub fn torque_limits(&self) -> &[[f64; 2]; NJOINTS] {
        &self.torque_limits
    }

    /// The motor ranges of the model file, before any mismatch scaling: what a controller
    /// that does not know of the mismatch clamps its commands to.
    pub fn model_torque_limits(&self) -> &[[f64; 2]; NJOINTS] {
        &self.model_torque_limits
    }

    /// Applies `torques` (clamped to the actuator limits) for one physics step.
    pub fn step_torques(&mut self, torques: &JointTorques) -> Result<(), PlantError> {
        if let Some(i) = torques.iter().position(|t| !t.is_finite()) {
            return Err(PlantError::InvalidInput {
                what: "joint torque",
                detail: format!("torque {i} is {}", torques[i]),
            });
        }
        let qd = self.state.joint_velocities;
        let ctrl = self.data.ctrl_mut();
        for (leg, binding) in self.legs.iter().enumerate() {
            for k in 0..3 {
                let j = legs::index(leg, k);
                let [lo, hi] = speed_limited(self.torque_limits[j], qd[j], self.motor_speed_limit);
                ctrl[binding.actuator[k]] = torques[j].clamp(lo, hi);
            }
        }
        let time = self.data.time();
        self.data.step2();
        self.check_warnings_at(time)?;
        // The contact forces solved in this step, before mj_step1 finds the next contacts.
        self.read_foot_forces();
        self.data.step1();
        self.check_warnings_at(time)?;
        self.refresh_state();
        Ok(())
    }

    /// Sets an external force (world frame, N) on the trunk, applied at `point` given in the
    /// trunk frame relative to the trunk origin; it stays until changed. Zero removes it.
    pub fn set_trunk_force(&mut self, force: Vector3<f64>, point: Vector3<f64>) {
        let trunk = self.trunk;
        let com = Vector3::from(self.data.xipos()[trunk]);
        let origin = Vector3::from(self.data.xpos()[trunk]);
        let arm = origin + self.state.rotation * point - com;
        let torque = arm.cross(&force);
        let wrench = &mut self.data.xfrc_applied_mut()[trunk];
        wrench[..3].copy_from_slice(force.as_slice());
        wrench[3..].copy_from_slice(torque.as_slice());
    }

    /// Moves the whole robot rigidly at rest-relative velocity: shifts the trunk by
    /// `position` (world, m), turns it by `yaw` about the world z axis (rad), and adds
    /// `velocity` (world, m/s) and `angular_velocity` (body frame, rad/s) to the trunk's
    /// free-joint velocity; joint angles and rates are kept. Recomputes the state without
    /// stepping time (used for seeded initial-state perturbations).
    pub fn perturb_base(
        &mut self,
        position: Vector3<f64>,
        yaw: f64,
        velocity: Vector3<f64>,
        angular_velocity: Vector3<f64>,
    ) {
        let (free, dof) = (self.free_qpos, self.trunk_dof);
        let qpos = self.data.qpos_mut();
        for k in 0..3 {
            qpos[free + k] += position[k];
        }
        let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            qpos[free + 3],
            qpos[free + 4],
            qpos[free + 5],
            qpos[free + 6],
        ));
        let turned = nalgebra::UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw) * q;
        qpos[free + 3] = turned.w;
        qpos[free + 4] = turned.i;
        qpos[free + 5] = turned.j;
        qpos[free + 6] = turned.k;
        let qvel = self.data.qvel_mut();
        for k in 0..3 {
            qvel[dof + k] += velocity[k];
            qvel[dof + 3 + k] += angular_velocity[k];
        }
        self.data.forward();
        self.read_foot_forces();
        self.refresh_state();
    }

    /// Overwrites the joint positions (leg-major) and base pose, keeping velocities, and
    /// recomputes the state without stepping time. For tests and tools.
    pub fn set_configuration(
        &mut self,
        base_position: Vector3<f64>,
        base_quaternion: [f64; 4],
        joints: &[f64; NJOINTS],
    ) {
        self.write_pose(&base_position, &base_quaternion, joints);
        self.data.forward();
        self.read_foot_forces();
        self.refresh_state();
    }

    /// Writes the trunk pose and the leg joints into `qpos` (nothing recomputed).
    pub(super) fn write_pose(
        &mut self,
        position: &Vector3<f64>,
        quaternion: &[f64; 4],
        joints: &[f64; NJOINTS],
    ) {
        let free = self.free_qpos;
        let qpos = self.data.qpos_mut();
        qpos[free..free + 3].copy_from_slice(position.as_slice());
        qpos[free + 3..free + 7].copy_from_slice(quaternion);
        for (leg, binding) in self.legs.iter().enumerate() {
            for k in 0..3 {
                qpos[binding.qpos[k]] = joints[legs::index(leg, k)];
            }
        }
    }
}

fn mat3(m: &[f64; 9]) -> Matrix3<f64> {
    Matrix3::from_row_slice(m)
}

/// MuJoCo's multi-line messages folded onto one line.
fn one_line(message: &str) -> String {
    message
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join("; ")
}

impl Plant for MujocoPlant {
    fn state(&self) -> &RobotState {
        &self.state
    }

    fn timestep(&self) -> f64 {
        MujocoPlant::timestep(self)
    }

    fn srb_params(&self) -> &SrbParams {
        &self.srb
    }

    fn sensors(&self) -> Result<Sensors, PlantError> {
        self.read_sensors()
    }

    fn nominal_model(&self) -> Result<Option<Box<dyn RobotModel>>, PlantError> {
        Ok(Some(Box::new(NominalModel::of(self)?)))
    }

    fn step(&mut self, command: &LegCommand) -> Result<(), PlantError> {
        self.step_torques(&command.torques)
    }

    fn set_external_force(&mut self, force: Vector3<f64>, point: Vector3<f64>) {
        self.set_trunk_force(force, point);
    }

    fn visual(&self) -> Visual {
        self.geometry()
    }

    fn body_poses(&self) -> Vec<BodyPose> {
        self.poses()
    }
}
