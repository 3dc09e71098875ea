//! What the recording logs once, statically: the overlays' styles and the robot's geometry.

use rerun::{archetypes, components, datatypes};

use super::{color, f32x3, Poses, RerunSink};
use crate::plant::decimate::vertex_normals;
use crate::plant::visual::Shape;
use crate::plant::LEG_NAMES;
use crate::telemetry::RunInfo;

impl RerunSink {
    /// Static styles of the per-tick overlays (their data is logged as columns).
    pub(super) fn log_styles(&mut self) {
        for name in LEG_NAMES {
            self.log(
                &format!("world/grf/{name}"),
                None,
                &archetypes::Arrows3D::update_fields()
                    .with_colors([components::Color::from_rgb(230, 60, 40)]),
            );
            self.log(
                &format!("world/swing/{name}"),
                None,
                &archetypes::LineStrips3D::update_fields()
                    .with_colors([components::Color::from_rgb(250, 170, 40)]),
            );
        }
        self.log(
            "world/footholds",
            None,
            &archetypes::Points3D::update_fields().with_radii([0.012]),
        );
        self.log(
            "world/contacts",
            None,
            &archetypes::Points3D::update_fields().with_radii([0.025]),
        );
        self.log(
            "world/plan/predicted",
            None,
            &archetypes::LineStrips3D::update_fields()
                .with_colors([components::Color::from_rgb(60, 120, 250)]),
        );
        self.log(
            "world/plan/desired",
            None,
            &archetypes::LineStrips3D::update_fields()
                .with_colors([components::Color::from_rgb(120, 220, 120)]),
        );
    }

    pub(super) fn log_geometry(&mut self, info: &RunInfo) {
        self.log_styles();
        self.bodies = info.visual.bodies.clone();
        self.poses = info
            .visual
            .bodies
            .iter()
            .map(|_| Poses::default())
            .collect();
        self.log(
            "world",
            None,
            &archetypes::ViewCoordinates::RIGHT_HAND_Z_UP(),
        );
        for g in &info.visual.geoms {
            let path = match g.body {
                Some(b) => format!("world/robot/{}/{}", info.visual.bodies[b], g.name),
                None => format!("world/{}", g.name),
            };
            let q = g.rotation.quaternion();
            let local = archetypes::Transform3D::from_translation(f32x3(&g.position))
                .with_quaternion(datatypes::Quaternion::from_xyzw([
                    q.i as f32, q.j as f32, q.k as f32, q.w as f32,
                ]));
            self.log(&path, None, &local);
            let c = color(g.rgba);
            match &g.shape {
                Shape::Box(h) => self.log(
                    &path,
                    None,
                    &archetypes::Boxes3D::from_half_sizes([f32x3(h)])
                        .with_colors([c])
                        .with_fill_mode(components::FillMode::Solid),
                ),
                Shape::Sphere(r) => self.log(
                    &path,
                    None,
                    &archetypes::Ellipsoids3D::from_radii([*r as f32])
                        .with_colors([c])
                        .with_fill_mode(components::FillMode::Solid),
                ),
                Shape::Capsule(r, h) => self.log(
                    &path,
                    None,
                    &archetypes::Capsules3D::from_lengths_and_radii([2.0 * *h as f32], [*r as f32])
                        .with_translations([[0.0, 0.0, -*h as f32]])
                        .with_colors([c]),
                ),
                Shape::Cylinder(r, h) => self.log(
                    &path,
                    None,
                    &archetypes::Cylinders3D::from_lengths_and_radii(
                        [2.0 * *h as f32],
                        [*r as f32],
                    )
                    .with_colors([c]),
                ),
                Shape::Heightfield {
                    half_size,
                    top,
                    rows,
                    cols,
                    data,
                } => {
                    let (rows, cols) = (*rows, *cols);
                    let at = |i: usize, n: usize, half: f64| {
                        (half * (2.0 * i as f64 / (n.max(2) - 1) as f64 - 1.0)) as f32
                    };
                    let positions: Vec<[f32; 3]> = (0..rows)
                        .flat_map(|r| (0..cols).map(move |c| (r, c)))
                        .map(|(r, c)| {
                            [
                                at(c, cols, half_size[0]),
                                at(r, rows, half_size[1]),
                                data[r * cols + c] * *top as f32,
                            ]
                        })
                        .collect();
                    // Normals from central differences of the grid, for shading.
                    let (dx, dy) = (
                        2.0 * half_size[0] / (cols.max(2) - 1) as f64,
                        2.0 * half_size[1] / (rows.max(2) - 1) as f64,
                    );
                    let z = |r: usize, c: usize| f64::from(data[r * cols + c]) * *top;
                    let normals: Vec<[f32; 3]> = (0..rows)
                        .flat_map(|r| (0..cols).map(move |c| (r, c)))
                        .map(|(r, c)| {
                            let (c0, c1) = (c.saturating_sub(1), (c + 1).min(cols - 1));
                            let (r0, r1) = (r.saturating_sub(1), (r + 1).min(rows - 1));
                            let gx = (z(r, c1) - z(r, c0)) / (dx * (c1 - c0).max(1) as f64);
                            let gy = (z(r1, c) - z(r0, c)) / (dy * (r1 - r0).max(1) as f64);
                            let n = nalgebra::Vector3::new(-gx, -gy, 1.0).normalize();
                            [n.x as f32, n.y as f32, n.z as f32]
                        })
                        .collect();
                    let index = |r: usize, c: usize| (r * cols + c) as u32;
                    let triangles: Vec<[u32; 3]> = (0..rows.saturating_sub(1))
                        .flat_map(|r| (0..cols.saturating_sub(1)).map(move |c| (r, c)))
                        .flat_map(|(r, c)| {
                            [
                                [index(r, c), index(r, c + 1), index(r + 1, c + 1)],
                                [index(r, c), index(r + 1, c + 1), index(r + 1, c)],
                            ]
                        })
                        .collect();
                    self.log(
                        &path,
                        None,
                        &archetypes::Mesh3D::new(positions)
                            .with_triangle_indices(triangles)
                            .with_vertex_normals(normals)
                            .with_albedo_factor(c.0),
                    )
                }
                Shape::Mesh(mesh) => self.log(
                    &path,
                    None,
                    &archetypes::Mesh3D::new(mesh.vertices.iter().copied())
                        .with_triangle_indices(mesh.triangles.iter().copied())
                        .with_vertex_normals(vertex_normals(mesh))
                        .with_albedo_factor(c.0),
                ),
                Shape::Plane => self.log(
                    &path,
                    None,
                    &archetypes::Boxes3D::from_centers_and_half_sizes(
                        [[0.0, 0.0, -0.001]],
                        [[10.0, 10.0, 0.001]],
                    )
                    .with_colors([c])
                    .with_fill_mode(components::FillMode::Solid),
                ),
            }
        }
    }
}
