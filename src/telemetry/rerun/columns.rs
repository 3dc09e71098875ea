//! The buffered per-tick and per-frame data (scalars, body transforms, overlays), written to
//! the recording as columnar chunks.

use rerun::log::{Chunk, RowId};
use rerun::{archetypes, components, datatypes, TimeColumn};

use super::{RerunSink, TIMELINE};
use crate::plant::LEG_NAMES;

/// A buffered scalar series.
#[derive(Default)]
pub(super) struct Series {
    pub(super) times: Vec<f64>,
    pub(super) values: Vec<f64>,
}

/// A buffered body transform series.
#[derive(Default)]
pub(super) struct Poses {
    pub(super) times: Vec<f64>,
    pub(super) translations: Vec<[f32; 3]>,
    pub(super) quaternions: Vec<[f32; 4]>,
}

/// Per-tick 3D overlays, buffered and written as columns.
#[derive(Default)]
pub(super) struct Overlays {
    pub(super) times: Vec<f64>,
    pub(super) grf_vectors: [Vec<[f32; 3]>; 4],
    pub(super) grf_origins: [Vec<[f32; 3]>; 4],
    pub(super) swing: [Vec<Vec<[f32; 3]>>; 4],
    pub(super) footholds: Vec<[f32; 3]>,
    pub(super) contacts: Vec<[f32; 3]>,
    pub(super) contact_colors: Vec<components::Color>,
    pub(super) predicted: Vec<Vec<[f32; 3]>>,
    pub(super) desired: Vec<Vec<[f32; 3]>>,
    /// Trunk trajectories, true and estimated (runs with an estimator only).
    pub(super) trail_true: Vec<Vec<[f32; 3]>>,
    pub(super) trail_estimate: Vec<Vec<[f32; 3]>>,
}

impl RerunSink {
    /// Writes the buffered columns.
    pub(super) fn flush_columns(&mut self) {
        let scalars = std::mem::take(&mut self.scalars);
        for (path, series) in scalars {
            if series.times.is_empty() {
                continue;
            }
            let columns =
                archetypes::Scalars::new(series.values.iter().copied()).columns_of_unit_batches();
            self.send_columns(&path, series.times, columns);
        }
        let o = std::mem::take(&mut self.overlays);
        if !o.times.is_empty() {
            let n = o.times.len();
            for (leg, name) in LEG_NAMES.iter().enumerate() {
                let arrows = archetypes::Arrows3D::from_vectors(o.grf_vectors[leg].iter().copied())
                    .with_origins(o.grf_origins[leg].iter().copied())
                    .columns_of_unit_batches();
                self.send_columns(&format!("world/grf/{name}"), o.times.clone(), arrows);
                let strips = archetypes::LineStrips3D::new(o.swing[leg].iter().cloned())
                    .columns_of_unit_batches();
                self.send_columns(&format!("world/swing/{name}"), o.times.clone(), strips);
            }
            let footholds =
                archetypes::Points3D::new(o.footholds).columns(std::iter::repeat_n(4, n));
            self.send_columns("world/footholds", o.times.clone(), footholds);
            let contacts = archetypes::Points3D::new(o.contacts)
                .with_colors(o.contact_colors)
                .columns(std::iter::repeat_n(4, n));
            self.send_columns("world/contacts", o.times.clone(), contacts);
            let predicted = archetypes::LineStrips3D::new(o.predicted).columns_of_unit_batches();
            self.send_columns("world/plan/predicted", o.times.clone(), predicted);
            let desired = archetypes::LineStrips3D::new(o.desired).columns_of_unit_batches();
            self.send_columns("world/plan/desired", o.times.clone(), desired);
            for (path, trail, rgb) in [
                ("world/trajectory/true", o.trail_true, [230, 230, 230]),
                ("world/trajectory/estimate", o.trail_estimate, [255, 140, 0]),
            ] {
                if trail.len() == n {
                    let strips = archetypes::LineStrips3D::new(trail)
                        .with_colors(std::iter::repeat_n(
                            components::Color::from_rgb(rgb[0], rgb[1], rgb[2]),
                            n,
                        ))
                        .columns_of_unit_batches();
                    self.send_columns(path, o.times.clone(), strips);
                }
            }
        }
        for b in 0..self.poses.len() {
            let poses = std::mem::take(&mut self.poses[b]);
            if poses.times.is_empty() {
                continue;
            }
            let columns = archetypes::Transform3D::new()
                .with_many_translation(poses.translations)
                .with_many_quaternion(
                    poses
                        .quaternions
                        .into_iter()
                        .map(datatypes::Quaternion::from_xyzw),
                )
                .columns_of_unit_batches();
            let path = format!("world/robot/{}", self.bodies[b]);
            self.send_columns(&path, poses.times, columns);
        }
        self.flush_file();
    }

    fn send_columns(
        &mut self,
        path: &str,
        times: Vec<f64>,
        columns: rerun::SerializationResult<impl Iterator<Item = rerun::SerializedComponentColumn>>,
    ) {
        let columns = match columns {
            Ok(c) => c,
            Err(e) => return self.fail(e),
        };
        let row_ids: Vec<RowId> = times.iter().map(|_| self.ids.row()).collect();
        let time = TimeColumn::new_duration_secs(TIMELINE, times);
        let timelines = std::iter::once((*time.timeline().name(), time)).collect();
        let components = columns.map(|c| (c.descriptor, c.list_array)).collect();
        let chunk = Chunk::from_native_row_ids(
            self.ids.chunk(),
            path.into(),
            Some(true),
            &row_ids,
            timelines,
            components,
        );
        self.send(chunk);
    }
}
