//! Plain-data geometry of a plant, for drawing: shapes fixed in body frames, and the
//! bodies' world poses over time.

use nalgebra::{UnitQuaternion, Vector3};

/// A primitive shape in its own frame (z is the axis of capsules and cylinders).
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// Box with half sizes (m).
    Box(Vector3<f64>),
    /// Sphere of radius (m).
    Sphere(f64),
    /// Capsule: radius and half length of the cylinder part (m).
    Capsule(f64, f64),
    /// Cylinder: radius and half length (m).
    Cylinder(f64, f64),
    /// Infinite plane z = 0.
    Plane,
    /// A heightfield: `half_size` (x, y), top height, and `rows × cols` elevations in
    /// [0, 1], row-major, row 0 at −y, column 0 at −x (MuJoCo's own data order).
    Heightfield {
        /// Half sizes along x and y (m).
        half_size: [f64; 2],
        /// Height of elevation 1 above the geom's origin (m).
        top: f64,
        /// Rows (along y).
        rows: usize,
        /// Columns (along x).
        cols: usize,
        /// Elevations in [0, 1].
        data: Vec<f32>,
    },
    /// A triangle mesh in the geom's frame (the model's own, simplified for drawing).
    Mesh(std::sync::Arc<super::decimate::TriangleMesh>),
}

/// A shape attached to a body.
#[derive(Clone, Debug, PartialEq)]
pub struct Geom {
    /// Name (or `geom#i`).
    pub name: String,
    /// Index into [`Visual::bodies`]; `None` for the world (floor).
    pub body: Option<usize>,
    /// Shape.
    pub shape: Shape,
    /// Position in the body frame (m).
    pub position: Vector3<f64>,
    /// Orientation in the body frame.
    pub rotation: UnitQuaternion<f64>,
    /// RGBA colour, 0–1.
    pub rgba: [f32; 4],
}

/// A plant's static geometry.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Visual {
    /// Body names, in the order of [`BodyPose`] lists.
    pub bodies: Vec<String>,
    /// Shapes.
    pub geoms: Vec<Geom>,
}

/// A body's world pose.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyPose {
    /// Position (m).
    pub position: Vector3<f64>,
    /// Orientation.
    pub rotation: UnitQuaternion<f64>,
}
