//! The Rerun sink: every run can write a complete, viewable `.rrd` recording (or stream to a
//! viewer). This is the only module that imports the `rerun` crate.
//!
//! **Determinism.** Rerun's own stream assigns time-based random ids (row ids, chunk ids,
//! blueprint container ids) and a wall-clock `log_time`, and its encoder orders the footer's
//! schema by a `HashMap`, so two identical runs would give different bytes. This sink builds
//! every chunk itself with ids from a counter, logs only on the `sim_time` timeline, builds
//! the blueprint from the blueprint archetypes with ids derived from fixed names
//! ([`blueprint`]) and encodes with a footer whose schema is sorted ([`encode`]): the same run
//! gives the same file, byte for byte (wall-clock solve times are left out unless asked for).
//! The file is one RRD stream: the blueprint and the command that makes it active come first
//! (so the viewer opens a file, or a stream, in the designed layout at once), then the
//! recording; the footer indexes the recording.
//!
//! Everything logged per tick or per frame (scalars, body transforms, force arrows, footholds,
//! swing paths, plans, contacts) is buffered and written as columnar chunks every
//! 100 ticks (the `send_columns` path); styles and geometry are logged once, statically.

mod blueprint;
mod columns;
mod encode;
mod estimate;
mod read;
mod statics;

use crate::model::legs;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::PathBuf;

use rerun::external::re_log_types::{
    ApplicationId, LogMsg, SetStoreInfo, StoreId, StoreInfo, StoreKind, StoreSource,
};
use rerun::log::{Chunk, ChunkId, RowId};
use rerun::time::{TimeInt, TimePoint, Timeline};
use rerun::{archetypes, components, AsComponents, RecordingStream, RecordingStreamBuilder};

pub use self::read::{read_recording, Recording};

use self::columns::{Overlays, Poses, Series};

use super::{Event, FrameRecord, RunInfo, Sink, TelemetryError, TickRecord};
use crate::model::srb::{self, NX, STATE_NAMES};
use crate::plant::{JOINT_SUFFIXES, LEG_NAMES};
use crate::scenario::ControllerKind;

/// The Rerun SDK version recordings are written with.
pub const RERUN_VERSION: &str = "0.36.3";
/// The timeline every series is logged on.
pub const TIMELINE: &str = "sim_time";
/// The application id of recordings.
pub const APP_ID: &str = "quadlab";
/// How long the end of a streamed run waits for the viewer to take the data.
const FLUSH_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(10);
/// How long connecting to a viewer may take.
const CONNECT_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(3);
/// The default viewer address.
const DEFAULT_VIEWER: &str = "rerun+http://127.0.0.1:9876/proxy";
/// Ticks between flushes of the buffered columns.
const FLUSH_TICKS: usize = 1000;
/// Newtons per metre of GRF arrow.
const ARROW_SCALE: f32 = 0.004;
/// Fixed TUID time base (2026-01-01T00:00:00Z in ns): ids are `base << 64 | counter`.
const ID_BASE_NANOS: u128 = 1_767_225_600_000_000_000;

/// Where the recording goes.
#[derive(Clone, Debug, PartialEq)]
pub enum Target {
    /// An `.rrd` file.
    File(PathBuf),
    /// Spawn a viewer (`rerun` on the PATH) and stream to it.
    Spawn,
    /// Stream to a running viewer at this gRPC URL (default `rerun+http://127.0.0.1:9876/proxy`).
    Connect(Option<String>),
}

/// Recording options.
#[derive(Clone, Debug, PartialEq)]
pub struct RerunOptions {
    /// Rate of the 3D robot poses (Hz).
    pub frame_rate: f64,
    /// Recording id (the same scenario and seed give the same id).
    pub recording_id: String,
    /// Also log the planner's wall-clock solve time (`plots/solver/solve_ms`); off by
    /// default, because wall time differs between runs and would make the file
    /// irreproducible.
    pub solve_times: bool,
}

enum Output {
    /// Messages are streamed to the file as they are logged (see [`encode`]).
    File {
        writer: Box<encode::StreamWriter<BufWriter<File>>>,
        path: PathBuf,
    },
    Stream(RecordingStream),
}

/// Deterministic ids.
#[derive(Default)]
struct Ids(u128);

impl Ids {
    fn next(&mut self) -> u128 {
        self.0 += 1;
        (ID_BASE_NANOS << 64) | self.0
    }
    fn row(&mut self) -> RowId {
        RowId::from_u128(self.next())
    }
    fn chunk(&mut self) -> ChunkId {
        ChunkId::from_u128(self.next())
    }
}

/// The Rerun sink.
pub struct RerunSink {
    out: Option<Output>,
    store: StoreId,
    ids: Ids,
    frame_period: f64,
    bodies: Vec<String>,
    poses: Vec<Poses>,
    scalars: BTreeMap<String, Series>,
    overlays: Overlays,
    ticks: usize,
    error: Option<TelemetryError>,
    critic_plots: bool,
    /// Whether the run estimates its state (and the recording shows the estimate).
    estimator_plots: bool,
    /// The last [`estimate::TRAIL`] trunk positions, true and estimated.
    trails: [std::collections::VecDeque<[f32; 3]>; 2],
    solve_times: bool,
}

/// Checks that a viewer listens at `url` (`rerun+http://host:port/…`), within
/// [`CONNECT_TIMEOUT`], so a wrong address fails at once instead of at the run's end.
fn reachable(url: &str) -> Result<(), TelemetryError> {
    use std::net::ToSocketAddrs as _;
    let bad = |message: String| TelemetryError::Stream(format!("viewer {url}: {message}"));
    let rest = url
        .split_once("://")
        .map(|(_, r)| r)
        .ok_or_else(|| bad("expected rerun+http://HOST:PORT/proxy".into()))?;
    let authority = rest.split('/').next().unwrap_or_default();
    let addrs: Vec<_> = authority
        .to_socket_addrs()
        .map_err(|e| bad(format!("bad address `{authority}`: {e}")))?
        .collect();
    let mut last = None;
    for addr in &addrs {
        match std::net::TcpStream::connect_timeout(addr, CONNECT_TIMEOUT) {
            Ok(_) => return Ok(()),
            Err(e) => last = Some(e),
        }
    }
    Err(bad(format!(
        "no viewer reachable ({}); start one with `rerun` or use --rrd FILE",
        last.map_or_else(|| "no address".to_string(), |e| e.to_string())
    )))
}

fn sim_time(t: f64) -> TimePoint {
    TimePoint::default().with(Timeline::new_duration(TIMELINE), TimeInt::from_secs(t))
}

fn f32x3(v: &nalgebra::Vector3<f64>) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

fn color(rgba: [f32; 4]) -> components::Color {
    let c = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    components::Color::from_unmultiplied_rgba(c(rgba[0]), c(rgba[1]), c(rgba[2]), c(rgba[3]))
}

impl RerunSink {
    /// Opens the target. A file that cannot be created is an error here, before any
    /// simulation runs.
    pub fn create(target: &Target, options: &RerunOptions) -> Result<Self, TelemetryError> {
        let store = StoreId::new(
            StoreKind::Recording,
            ApplicationId::from(APP_ID),
            options.recording_id.as_str(),
        );
        let out = match target {
            Target::File(path) => {
                let write_err = |message: String| TelemetryError::Recording {
                    path: path.clone(),
                    message,
                };
                if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
                    std::fs::create_dir_all(dir).map_err(|e| write_err(e.to_string()))?;
                }
                let file = File::create(path).map_err(|e| write_err(e.to_string()))?;
                let writer = encode::StreamWriter::new(BufWriter::new(file))
                    .map_err(|e| write_err(e.to_string()))?;
                Output::File {
                    writer: Box::new(writer),
                    path: path.clone(),
                }
            }
            Target::Connect(url) => {
                let url = url.as_deref().unwrap_or(DEFAULT_VIEWER);
                reachable(url)?;
                let rec = RecordingStreamBuilder::new(APP_ID)
                    .recording_id(options.recording_id.as_str())
                    .connect_grpc_opts(url.to_string())
                    .map_err(|e| TelemetryError::Stream(e.to_string()))?;
                Output::Stream(rec)
            }
            Target::Spawn => {
                let builder =
                    RecordingStreamBuilder::new(APP_ID).recording_id(options.recording_id.as_str());
                let rec = builder
                    .spawn()
                    .map_err(|e| TelemetryError::Stream(e.to_string()))?;
                Output::Stream(rec)
            }
        };
        let mut sink = Self {
            out: Some(out),
            store: store.clone(),
            ids: Ids::default(),
            frame_period: 1.0 / options.frame_rate.max(1e-3),
            bodies: Vec::new(),
            poses: Vec::new(),
            scalars: BTreeMap::new(),
            overlays: Overlays::default(),
            ticks: 0,
            error: None,
            critic_plots: false,
            estimator_plots: false,
            trails: Default::default(),
            solve_times: options.solve_times,
        };
        if matches!(sink.out, Some(Output::File { .. })) {
            let row_id = sink.ids.row().as_tuid();
            let info = StoreInfo::new(store, StoreSource::Other(APP_ID.into()));
            sink.write_msg(LogMsg::SetStoreInfo(SetStoreInfo { row_id, info }));
        }
        Ok(sink)
    }

    fn fail(&mut self, e: impl std::fmt::Display) {
        if self.error.is_none() {
            let path = match &self.out {
                Some(Output::File { path, .. }) => path.clone(),
                _ => PathBuf::from("<stream>"),
            };
            self.error = Some(TelemetryError::Recording {
                path,
                message: e.to_string(),
            });
        }
    }

    fn write_msg(&mut self, msg: LogMsg) {
        if let Some(Output::File { writer, .. }) = &mut self.out {
            if let Err(e) = writer.append(&msg) {
                self.fail(e);
            }
        }
    }

    /// Pushes the streamed messages to disk (after every batch of columns).
    pub(super) fn flush_file(&mut self) {
        if let Some(Output::File { writer, .. }) = &mut self.out {
            if let Err(e) = writer.flush() {
                self.fail(e);
            }
        }
    }

    fn send(&mut self, chunk: Result<Chunk, impl std::fmt::Display>) {
        let chunk = match chunk {
            Ok(c) => c,
            Err(e) => return self.fail(e),
        };
        match &self.out {
            Some(Output::File { .. }) => match chunk.to_arrow_msg() {
                Ok(msg) => {
                    let msg = LogMsg::ArrowMsg(self.store.clone(), msg);
                    self.write_msg(msg);
                }
                Err(e) => self.fail(e),
            },
            Some(Output::Stream(rec)) => rec.send_chunk(chunk),
            None => {}
        }
    }

    /// Logs one archetype at `time` (`None` = static).
    fn log(&mut self, path: &str, time: Option<f64>, archetype: &dyn AsComponents) {
        let timepoint = time.map(sim_time).unwrap_or_default();
        let (chunk_id, row_id) = (self.ids.chunk(), self.ids.row());
        let chunk = Chunk::builder_with_id(chunk_id, path)
            .with_archetype(row_id, timepoint, archetype)
            .build();
        self.send(chunk);
    }

    fn scalar(&mut self, path: String, time: f64, value: f64) {
        let s = self.scalars.entry(path).or_default();
        s.times.push(time);
        s.values.push(value);
    }

    /// Sends the blueprint (first, so it is in force the moment a viewer opens the run).
    fn send_blueprint(&mut self, panels: blueprint::Panels) {
        let (mut msgs, activation) = match blueprint::blueprint_log_msgs(panels) {
            Ok(m) => m,
            Err(e) => return self.fail(e),
        };
        match &mut self.out {
            Some(Output::Stream(rec)) => rec.send_blueprint(msgs, activation),
            Some(Output::File { .. }) => {
                msgs.push(LogMsg::BlueprintActivationCommand(activation));
                for msg in msgs {
                    self.write_msg(msg);
                }
            }
            None => {}
        }
    }

    fn finish_file(&mut self) -> Result<(), TelemetryError> {
        let Some(Output::File { writer, path }) = self.out.take() else {
            return Ok(());
        };
        let write_err = |e: &dyn std::fmt::Display| TelemetryError::Recording {
            path: path.clone(),
            message: e.to_string(),
        };
        let out = writer.finish().map_err(|e| write_err(&e))?;
        out.into_inner()
            .map_err(|e| write_err(&e.error().to_string()))?;
        Ok(())
    }
}

impl RerunSink {
    /// One tick's scalar plots: tracking errors, costs, the solver, the planned forces, the
    /// torques, the critic and (when on) the estimator.
    fn plot_tick(&mut self, r: &TickRecord, x: &srb::State) {
        let t = r.time;
        for k in 0..NX {
            self.scalar(
                format!("plots/tracking/{}", STATE_NAMES[k]),
                t,
                x[k] - r.x_des[k],
            );
        }
        self.scalar("plots/cost/running".into(), t, r.running_cost);
        self.scalar("plots/cost/accumulated".into(), t, r.accumulated_cost);
        if self.solve_times {
            self.scalar("plots/solver/solve_ms".into(), t, r.plan.solve_time * 1e3);
        }
        self.scalar(
            "plots/solver/qp_iterations".into(),
            t,
            r.plan.qp_iterations as f64,
        );
        self.scalar(
            "plots/solver/optimal".into(),
            t,
            (r.plan.outcome == crate::control::mpc::Outcome::Optimal) as u8 as f64,
        );
        let planned = r.plan.forces.first().copied().unwrap_or_default();
        for (leg, name) in LEG_NAMES.iter().enumerate() {
            self.scalar(
                format!("plots/forces/{name}"),
                t,
                srb::leg_force(&planned, leg).z,
            );
        }
        for (leg, name) in LEG_NAMES.iter().enumerate() {
            for (k, joint) in JOINT_SUFFIXES.iter().enumerate() {
                self.scalar(
                    format!("plots/torques/{name}_{joint}"),
                    t,
                    r.torques[legs::index(leg, k)],
                );
            }
        }
        if let Some(c) = &r.critic {
            for (k, w) in c.weights.iter().enumerate() {
                self.scalar(format!("plots/critic/w{k:02}"), t, *w);
            }
            self.scalar("plots/critic/td_residual".into(), t, c.td_residual);
            self.scalar("plots/critic/buffer_fill".into(), t, c.buffer_fill as f64);
        }

        if self.estimator_plots {
            self.estimator_tick(r);
        }
    }

    /// One tick's 3D overlays (forces, swing paths, footholds, contacts, the predicted and
    /// desired paths), buffered for the next flush.
    fn buffer_overlays(&mut self, r: &TickRecord, x: &srb::State) {
        let t = r.time;
        // 3D overlays, buffered.
        let forces = r.plan.forces.first().copied().unwrap_or_default();
        let o = &mut self.overlays;
        o.times.push(t);
        for leg in 0..LEG_NAMES.len() {
            let f = srb::leg_force(&forces, leg) * ARROW_SCALE as f64;
            o.grf_vectors[leg].push(f32x3(&f));
            o.grf_origins[leg].push(f32x3(&r.state.feet[leg].position));
            o.swing[leg].push(r.swing[leg].path.iter().map(f32x3).collect());
            o.footholds.push(f32x3(&r.footholds[leg]));
            o.contacts.push(f32x3(&r.state.feet[leg].position));
            o.contact_colors
                .push(match (r.stance[leg], r.state.feet[leg].contact) {
                    (_, true) => components::Color::from_rgb(40, 200, 80),
                    (true, false) => components::Color::from_rgb(230, 60, 40),
                    (false, false) => components::Color::from_rgb(120, 120, 120),
                });
        }
        o.predicted.push(
            std::iter::once(*x)
                .chain(r.plan.states.iter().copied())
                .map(|s| f32x3(&srb::block(&s, srb::P)))
                .collect(),
        );
        o.desired.push(
            std::iter::once(*r.x_des)
                .chain(r.x_des_horizon.iter().copied())
                .map(|s| f32x3(&srb::block(&s, srb::P)))
                .collect(),
        );
    }
}

impl Sink for RerunSink {
    fn start(&mut self, info: &RunInfo) {
        self.critic_plots = info.controller == ControllerKind::Rql;
        self.estimator_plots = info.estimator != crate::estimator::EstimatorKind::GroundTruth;
        self.send_blueprint(blueprint::Panels {
            critic: self.critic_plots,
            estimator: self.estimator_plots,
        });
        // The name the viewer lists the recording under.
        let name = format!(
            "{} — {:?} N = {}",
            info.scenario, info.controller, info.horizon
        );
        self.log(
            "__properties",
            None,
            &archetypes::RecordingInfo::update_fields().with_name(name),
        );
        self.log_geometry(info);
    }

    fn frame_period(&self) -> Option<f64> {
        Some(self.frame_period)
    }

    fn frame(&mut self, frame: &FrameRecord) {
        for (b, pose) in frame.bodies.iter().enumerate().take(self.poses.len()) {
            let q = pose.rotation.quaternion();
            let p = &mut self.poses[b];
            p.times.push(frame.time);
            p.translations.push(f32x3(&pose.position));
            p.quaternions
                .push([q.i as f32, q.j as f32, q.k as f32, q.w as f32]);
        }
    }

    fn tick(&mut self, r: &TickRecord) {
        let x = r.state.srb_state();
        self.plot_tick(r, &x);
        self.buffer_overlays(r, &x);
        self.ticks += 1;
        if self.ticks.is_multiple_of(FLUSH_TICKS) {
            self.flush_columns();
        }
    }

    fn event(&mut self, time: f64, event: &Event) {
        let level = if event.is_warning() {
            components::TextLogLevel::WARN
        } else {
            components::TextLogLevel::INFO
        };
        self.log(
            "log",
            Some(time),
            &archetypes::TextLog::new(event.to_string()).with_level(level),
        );
    }

    fn finish(&mut self) -> Result<(), TelemetryError> {
        self.flush_columns();
        if let Some(e) = self.error.take() {
            let _ = self.finish_file();
            return Err(e);
        }
        match self.out.take() {
            Some(Output::Stream(rec)) => {
                rec.flush_with_timeout(FLUSH_TIMEOUT).map_err(|e| {
                    TelemetryError::Stream(format!(
                        "the viewer did not take the recording within {} s: {e}",
                        FLUSH_TIMEOUT.as_secs()
                    ))
                })?;
                Ok(())
            }
            Some(out) => {
                self.out = Some(out);
                self.finish_file()
            }
            None => Ok(()),
        }
    }
}
