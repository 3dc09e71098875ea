//! Drawing geometry: the robot's geoms as primitive shapes, and its body poses.

use mujoco_rs::mujoco_c::mjtGeom;
use mujoco_rs::prelude::*;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

use super::MujocoPlant;
use crate::plant::visual::{BodyPose, Geom, Shape, Visual};

impl MujocoPlant {
    /// The robot's geometry, for drawing.
    pub(super) fn geometry(&self) -> Visual {
        let model = self.data.model();
        let bodies = self.robot_bodies();
        let name = |kind, id: usize, prefix: &str| {
            model
                .id_to_name(kind, id)
                .map(str::to_string)
                .unwrap_or_else(|| format!("{prefix}#{id}"))
        };
        let geoms = (0..model.ffi().ngeom as usize)
            .filter_map(|g| {
                let body = model.geom_bodyid()[g] as usize;
                let index = bodies.iter().position(|&b| b == body);
                let size = model.geom_size()[g];
                let shape = match model.geom_type()[g] as i32 {
                    t if t == mjtGeom::mjGEOM_PLANE as i32 => Shape::Plane,
                    t if t == mjtGeom::mjGEOM_SPHERE as i32 => Shape::Sphere(size[0]),
                    t if t == mjtGeom::mjGEOM_CAPSULE as i32 => Shape::Capsule(size[0], size[1]),
                    t if t == mjtGeom::mjGEOM_CYLINDER as i32 => Shape::Cylinder(size[0], size[1]),
                    t if t == mjtGeom::mjGEOM_BOX as i32 => Shape::Box(Vector3::from(size)),
                    t if t == mjtGeom::mjGEOM_HFIELD as i32 => {
                        let h = usize::try_from(model.geom_dataid()[g]).ok()?;
                        let (rows, cols) = (
                            model.hfield_nrow()[h] as usize,
                            model.hfield_ncol()[h] as usize,
                        );
                        let adr = model.hfield_adr()[h] as usize;
                        let s = model.hfield_size()[h];
                        Shape::Heightfield {
                            half_size: [s[0], s[1]],
                            top: s[2],
                            rows,
                            cols,
                            data: model.hfield_data()[adr..adr + rows * cols].to_vec(),
                        }
                    }
                    _ => return None,
                };
                // World geoms: the floor and the terrain (boxes, heightfields).
                if index.is_none()
                    && !matches!(
                        shape,
                        Shape::Plane | Shape::Box(_) | Shape::Heightfield { .. }
                    )
                {
                    return None;
                }
                let q = model.geom_quat()[g];
                Some(Geom {
                    name: name(MjtObjBase::mjOBJ_GEOM, g, "geom"),
                    body: index,
                    shape,
                    position: Vector3::from(model.geom_pos()[g]),
                    rotation: UnitQuaternion::from_quaternion(Quaternion::new(
                        q[0], q[1], q[2], q[3],
                    )),
                    rgba: model.geom_rgba()[g],
                })
            })
            .collect();
        Visual {
            bodies: bodies
                .iter()
                .map(|&b| name(MjtObjBase::mjOBJ_BODY, b, "body"))
                .collect(),
            geoms,
        }
    }

    /// The world pose of every robot body, now.
    pub(super) fn poses(&self) -> Vec<BodyPose> {
        self.robot_bodies()
            .into_iter()
            .map(|b| {
                let q = self.data.xquat()[b];
                BodyPose {
                    position: Vector3::from(self.data.xpos()[b]),
                    rotation: UnitQuaternion::from_quaternion(Quaternion::new(
                        q[0], q[1], q[2], q[3],
                    )),
                }
            })
            .collect()
    }
}
