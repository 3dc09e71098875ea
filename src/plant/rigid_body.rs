//! The rigid-body plant: the controllers' own SRB model `ẋ = f(x, ϑ, u)` integrated at the
//! physics rate with RK4 — the "no legs" side of a model-mismatch study.
//!
//! Stance feet stay pinned where they touched down; swing feet follow the targets they are
//! given. Commanded forces are applied after projecting each stance force onto the plant's
//! friction cone `‖(f_x, f_y)‖ ≤ μ f_z`, `f_z ≥ 0` (a foot can push, never pull); swing
//! feet apply nothing.

use super::visual::{BodyPose, Geom, Shape, Visual};
use super::{FootState, LegCommand, Plant, PlantError, RobotState};
use crate::model::friction::project_to_cone;
use crate::model::legs;
use crate::model::params::SrbParams;
use crate::model::rotation::rotation_zyx;
use crate::model::srb::{self, leg_force, Forces, SrbModel, State, NLEGS};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// The SRB simulated with its own model.
#[derive(Clone, Debug)]
pub struct RigidBodyPlant {
    model: SrbModel,
    x: State,
    time: f64,
    dt: f64,
    mu: f64,
    feet: [Vector3<f64>; NLEGS],
    contact: [bool; NLEGS],
    /// The height of the feet standing on the (flat) ground: where a swing foot touches.
    ground: f64,
    applied: Forces,
    external: (Vector3<f64>, Vector3<f64>),
    previous_feet: [Vector3<f64>; NLEGS],
    state: RobotState,
}

impl RigidBodyPlant {
    /// A plant at state `x0` with feet at `feet` (all in stance), timestep `dt` and ground
    /// friction `mu`.
    pub fn new(
        params: SrbParams,
        x0: State,
        feet: [Vector3<f64>; NLEGS],
        dt: f64,
        mu: f64,
    ) -> Result<Self, PlantError> {
        let model = SrbModel::new(params).ok_or(PlantError::InvalidInput {
            what: "SRB inertia",
            detail: "not invertible".into(),
        })?;
        Ok(Self {
            model,
            x: x0,
            time: 0.0,
            dt,
            mu,
            feet,
            contact: [true; NLEGS],
            ground: feet.iter().map(|f| f.z).fold(f64::INFINITY, f64::min),
            applied: Forces::zeros(),
            external: (Vector3::zeros(), Vector3::zeros()),
            previous_feet: feet,
            state: RobotState::default(),
        })
        .map(|mut plant: Self| {
            plant.state = plant.compute_state();
            plant
        })
    }

    /// The SRB state.
    pub fn srb_state(&self) -> &State {
        &self.x
    }

    /// Projects a force onto the plant's friction cone (and `f_z ≥ 0`).
    pub fn project(&self, f: Vector3<f64>) -> Vector3<f64> {
        project_to_cone(f, self.mu, f64::INFINITY)
    }

    /// One physics step: `stance[i]` says whether foot i is on the ground, `swing_targets`
    /// give the swing feet's positions at the end of the step; `forces` are the commanded
    /// GRFs (world).
    pub fn step_forces(
        &mut self,
        forces: &Forces,
        stance: &[bool; NLEGS],
        swing_targets: &[Vector3<f64>; NLEGS],
    ) -> Result<(), PlantError> {
        if forces.iter().any(|v| !v.is_finite()) {
            return Err(PlantError::InvalidInput {
                what: "force",
                detail: "not finite".into(),
            });
        }
        if swing_targets
            .iter()
            .any(|p| p.iter().any(|v| !v.is_finite()))
        {
            return Err(PlantError::InvalidInput {
                what: "swing target",
                detail: "not finite".into(),
            });
        }
        let mut u = Forces::zeros();
        for leg in 0..NLEGS {
            if stance[leg] {
                let f = self.project(leg_force(forces, leg));
                u.fixed_rows_mut::<3>(legs::start(leg)).copy_from(&f);
            }
        }
        self.previous_feet = self.feet;
        let (ext_force, ext_point) = self.external;
        let model = &self.model;
        let feet = self.feet;
        let deriv = |x: &State| {
            let p = srb::block(x, srb::P);
            let levers: srb::Levers = std::array::from_fn(|i| feet[i] - p);
            let lever_ext = rotation_zyx(&srb::block(x, srb::THETA)) * ext_point;
            model.dynamics(x, &levers, &u) + model.external_acceleration(x, &ext_force, &lever_ext)
        };
        let dt = self.dt;
        let next = srb::rk4(&self.x, dt, deriv);
        if next.iter().any(|v| !v.is_finite()) || next.norm() > 1e6 {
            return Err(PlantError::Diverged {
                time: self.time,
                warning: "non-finite rigid-body state",
                info: 0,
            });
        }
        self.x = next;
        self.time += dt;
        for leg in 0..NLEGS {
            if !stance[leg] {
                self.feet[leg] = swing_targets[leg];
            }
        }
        // A stance foot stands; a swing foot touches once its target reaches the ground.
        self.contact = std::array::from_fn(|leg| stance[leg] || self.feet[leg].z <= self.ground);
        self.applied = u;
        self.state = self.compute_state();
        Ok(())
    }

    /// The plain state (no joints: joint fields are zero, foot Jacobians identity).
    fn compute_state(&self) -> RobotState {
        let euler = srb::block(&self.x, srb::THETA);
        let feet = std::array::from_fn(|i| FootState {
            position: self.feet[i],
            velocity: (self.feet[i] - self.previous_feet[i]) / self.dt,
            ground_velocity: (self.feet[i] - self.previous_feet[i]) / self.dt,
            jacobian: Matrix3::identity(),
            contact: self.contact[i],
            force: leg_force(&self.applied, i),
        });
        let rotation = rotation_zyx(&euler);
        let q = nalgebra::UnitQuaternion::from_matrix(&rotation);
        RobotState {
            time: self.time,
            com_position: srb::block(&self.x, srb::P),
            com_velocity: srb::block(&self.x, srb::V),
            trunk_position: srb::block(&self.x, srb::P),
            trunk_velocity: srb::block(&self.x, srb::V),
            trunk_quaternion: [q.w, q.i, q.j, q.k],
            euler,
            rotation,
            omega_body: srb::block(&self.x, srb::OMEGA),
            feet,
            ..RobotState::default()
        }
    }
}

impl Plant for RigidBodyPlant {
    fn state(&self) -> &RobotState {
        &self.state
    }

    fn timestep(&self) -> f64 {
        self.dt
    }

    fn srb_params(&self) -> &SrbParams {
        self.model.params()
    }

    fn step(&mut self, command: &LegCommand) -> Result<(), PlantError> {
        self.step_forces(&command.forces, &command.stance, &command.swing_targets)
    }

    fn set_external_force(&mut self, force: Vector3<f64>, point: Vector3<f64>) {
        self.external = (force, point);
    }

    /// The SRB drawn as a box sized like the A1's trunk, four foot spheres, and the floor.
    fn visual(&self) -> Visual {
        let mut geoms = vec![
            Geom {
                name: "srb".into(),
                body: Some(0),
                shape: Shape::Box(Vector3::new(0.1335, 0.097, 0.057)),
                position: Vector3::zeros(),
                rotation: UnitQuaternion::identity(),
                rgba: [0.6, 0.7, 0.9, 1.0],
            },
            Geom {
                name: "floor".into(),
                body: None,
                shape: Shape::Plane,
                position: Vector3::zeros(),
                rotation: UnitQuaternion::identity(),
                rgba: [0.3, 0.4, 0.5, 1.0],
            },
        ];
        for (i, name) in super::LEG_NAMES.iter().enumerate() {
            geoms.push(Geom {
                name: format!("{name}_foot"),
                body: Some(1 + i),
                shape: Shape::Sphere(0.02),
                position: Vector3::zeros(),
                rotation: UnitQuaternion::identity(),
                rgba: [0.1, 0.1, 0.1, 1.0],
            });
        }
        let mut bodies = vec!["srb".to_string()];
        bodies.extend(super::LEG_NAMES.iter().map(|n| format!("{n}_foot")));
        Visual { bodies, geoms }
    }

    fn body_poses(&self) -> Vec<BodyPose> {
        let r = self.state.rotation;
        let mut poses = vec![BodyPose {
            position: self.state.com_position,
            rotation: UnitQuaternion::from_matrix(&r),
        }];
        poses.extend(self.feet.iter().map(|f| BodyPose {
            position: *f,
            rotation: UnitQuaternion::identity(),
        }));
        poses
    }
}
