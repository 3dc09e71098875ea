//! Drawing geometry: the robot's geoms as primitive shapes, and its body poses.

use mujoco_rs::mujoco_c::mjtGeom;
use mujoco_rs::prelude::*;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

use std::collections::HashMap;
use std::sync::Arc;

use super::feet::collides;
use super::MujocoPlant;
use crate::plant::decimate::{decimate, TriangleMesh};
use crate::plant::visual::{BodyPose, Geom, Shape, Visual};

/// The grid cell a drawn mesh is simplified on (m), and the triangle count a mesh keeps
/// as it is.
const MESH_CELL: f32 = 0.005;
const MESH_KEEP: usize = 2000;

/// Mesh `mesh` of `model` (vertices in its geom's frame), simplified for drawing.
fn simplified_mesh(model: &MjModel, mesh: usize) -> TriangleMesh {
    let (v0, nv) = (
        model.mesh_vertadr()[mesh] as usize,
        model.mesh_vertnum()[mesh] as usize,
    );
    let (f0, nf) = (
        model.mesh_faceadr()[mesh] as usize,
        model.mesh_facenum()[mesh] as usize,
    );
    let full = TriangleMesh {
        vertices: model.mesh_vert()[v0..v0 + nv].to_vec(),
        triangles: model.mesh_face()[f0..f0 + nf]
            .iter()
            .map(|t| t.map(|i| i as u32))
            .collect(),
    };
    decimate(&full, MESH_CELL, MESH_KEEP)
}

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
        let collides = |g: usize| collides(model, g);
        let is_mesh = |g: usize| model.geom_type()[g] as i32 == mjtGeom::mjGEOM_MESH as i32;
        let robot_geom = |g: usize| bodies.contains(&(model.geom_bodyid()[g] as usize));
        // A robot drawn with meshes of its own is drawn from its visual geoms alone (not its
        // collision primitives); one without (quadlab's A1) from all its geoms.
        let visual_meshes =
            (0..model.ffi().ngeom as usize).any(|g| robot_geom(g) && is_mesh(g) && !collides(g));
        let mut meshes: HashMap<usize, Arc<TriangleMesh>> = HashMap::new();
        let geoms = (0..model.ffi().ngeom as usize)
            .filter_map(|g| {
                let body = model.geom_bodyid()[g] as usize;
                let index = bodies.iter().position(|&b| b == body);
                if visual_meshes && index.is_some() && collides(g) {
                    return None;
                }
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
                    t if t == mjtGeom::mjGEOM_MESH as i32 => {
                        let mesh = usize::try_from(model.geom_dataid()[g]).ok()?;
                        let drawn = meshes
                            .entry(mesh)
                            .or_insert_with(|| Arc::new(simplified_mesh(model, mesh)));
                        Shape::Mesh(Arc::clone(drawn))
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
                // A mesh's colour is its material's where it has one (published models colour
                // their meshes so).
                let rgba = match (&shape, usize::try_from(model.geom_matid()[g])) {
                    (Shape::Mesh(_), Ok(material)) => model.mat_rgba()[material],
                    _ => model.geom_rgba()[g],
                };
                let q = model.geom_quat()[g];
                Some(Geom {
                    name: name(MjtObjBase::mjOBJ_GEOM, g, "geom"),
                    body: index,
                    shape,
                    position: Vector3::from(model.geom_pos()[g]),
                    rotation: UnitQuaternion::from_quaternion(Quaternion::new(
                        q[0], q[1], q[2], q[3],
                    )),
                    rgba,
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
