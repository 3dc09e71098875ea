//! `quadlab._quadlab.VectorEnv`: n simulations of one scenario stepped in Rust, split over
//! worker threads, behind the native vector environments of `quadlab/envs/vector.py`.
//!
//! Each worker thread owns its share of the environments for their whole life (a
//! simulation is built, stepped and dropped on one thread); the calling thread hands out
//! the actions and waits with the GIL released. A batch step writes every
//! environment's observation, reward and flags into flat buffers that the Python side
//! copies into its preallocated arrays. Autoreset is gymnasium 1.x's "next step": an
//! environment that ended at one step is reset at the next (its action ignored, reward 0,
//! flags false). An environment's k-th reset after `reset(seed = s)` uses seed `s` for
//! k = 0 and [`episode_seed`]`(s, k)` after, so a batch is reproducible from its seeds.

use std::path::PathBuf;
use std::sync::mpsc::{channel, Receiver, Sender};
use std::sync::Mutex;
use std::thread::JoinHandle;

use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use quadlab::control::critic::NZ;
use quadlab::model::srb::NLEGS;
use quadlab::plant::NJOINTS;
use quadlab::scenario::Scenario;
use quadlab::sim::metrics::Status;
use quadlab::sim::{SimOptions, Simulation};

use crate::observe::{field, observe, tracking_reward, Field};
use crate::value_error;

/// Which environment the batch runs.
#[derive(Clone, Debug)]
enum Kind {
    /// `Torque-v0`: 12 joint torques per physics step; these observation fields, per-leg
    /// rows in the order `legs`.
    Torque {
        fields: Vec<Field>,
        legs: [usize; 4],
    },
    /// `TerminalCost-v0`: 15 terminal weights per planner tick.
    TerminalCost,
}

impl Kind {
    fn action_len(&self) -> usize {
        match self {
            Kind::Torque { .. } => NJOINTS,
            Kind::TerminalCost => NZ,
        }
    }

    /// An environment's observation length.
    fn obs_len(&self) -> usize {
        match self {
            Kind::Torque { fields, .. } => fields.iter().map(|f| f.len()).sum(),
            // The SRB state error and the sin and cos of each leg's gait phase.
            Kind::TerminalCost => 12 + 2 * NLEGS,
        }
    }
}

/// The seed of an environment's `k`-th episode (k ≥ 1) after a reset with seed `s`: a
/// splitmix64 step of `s` and `k`, kept in `[0, 2³¹)` like the single environments' draws.
#[pyfunction]
pub fn episode_seed(s: u64, k: u64) -> u64 {
    let mut z = s
        .wrapping_add(k.wrapping_mul(0x9E37_79B9_7F4A_7C15))
        .wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    (z ^ (z >> 31)) & 0x7FFF_FFFF
}

/// An error of environment `env` (its index in the batch), for the `ValueError` it becomes.
fn env_error(env: usize, e: impl std::fmt::Display) -> String {
    format!("env {env}: {e}")
}

/// One environment.
struct Env {
    sim: Option<Simulation<'static>>,
    torques: [f64; NJOINTS],
    seed: u64,
    episode: u64,
    ended: bool,
}

/// What a share of the batch returns from a step or a reset, environment by environment.
#[derive(Default)]
struct Out {
    obs: Vec<f64>,
    rewards: Vec<f64>,
    terminated: Vec<bool>,
    truncated: Vec<bool>,
    times: Vec<f64>,
}

/// A share of the batch, owned by one thread.
struct Share {
    scenario: Scenario,
    options: SimOptions,
    kind: Kind,
    limits: [[f64; 2]; NJOINTS],
    first: usize,
    envs: Vec<Env>,
}

impl Share {
    fn new(scenario: Scenario, options: SimOptions, kind: Kind, first: usize, n: usize) -> Self {
        let envs = (0..n)
            .map(|_| Env {
                sim: None,
                torques: [0.0; NJOINTS],
                seed: 0,
                episode: 0,
                ended: false,
            })
            .collect();
        Self {
            scenario,
            options,
            kind,
            limits: [[f64::NEG_INFINITY, f64::INFINITY]; NJOINTS],
            first,
            envs,
        }
    }

    /// Starts environment `i`'s next episode, with `seed` when given.
    fn start(&mut self, i: usize, seed: Option<u64>) -> Result<(), String> {
        let env = &mut self.envs[i];
        match seed {
            Some(s) => {
                env.seed = s;
                env.episode = 0;
            }
            None => env.episode += 1,
        }
        let seed = match env.episode {
            0 => env.seed,
            k => episode_seed(env.seed, k),
        };
        let mut scenario = self.scenario.clone();
        scenario.seed = seed;
        env.sim = None;
        let mut sim = Simulation::owning(&scenario, &self.options, Box::new(()))
            .map_err(|e| env_error(self.first + i, e))?;
        self.limits = *sim.torque_limits();
        if matches!(self.kind, Kind::TerminalCost)
            && !sim.tick().map_err(|e| env_error(self.first + i, e))?
        {
            return Err(env_error(
                self.first + i,
                format!(
                    "scenario `{}` ends before its first planner tick",
                    scenario.name
                ),
            ));
        }
        let env = &mut self.envs[i];
        env.sim = Some(sim);
        env.torques = [0.0; NJOINTS];
        env.ended = false;
        Ok(())
    }

    /// Resets every environment (`seeds` one each, or each its next episode) and reports
    /// their first observations.
    fn reset(&mut self, seeds: Option<&[u64]>) -> Result<Out, String> {
        let mut out = Out::default();
        for i in 0..self.envs.len() {
            self.start(i, seeds.map(|s| s[i]))?;
            self.report(i, &mut out, 0.0, false, false);
        }
        Ok(out)
    }

    /// One step of every environment under `actions` (row-major, one row each).
    fn step(&mut self, actions: &[f64]) -> Result<Out, String> {
        let width = self.kind.action_len();
        let mut out = Out::default();
        for i in 0..self.envs.len() {
            if self.envs[i].ended {
                self.start(i, None)?;
                self.report(i, &mut out, 0.0, false, false);
                continue;
            }
            let action = &actions[i * width..(i + 1) * width];
            let (running, reward) = match self.kind {
                Kind::Torque { .. } => self.step_torque(i, action)?,
                Kind::TerminalCost => self.step_terminal(i, action)?,
            };
            let (terminated, truncated) = if running {
                (false, false)
            } else {
                let sim = self.envs[i].sim.as_ref().expect("a started env");
                let failed = matches!(sim.status(), Some(Status::Fell | Status::Diverged));
                (failed, !failed)
            };
            self.envs[i].ended = !running;
            self.report(i, &mut out, reward, terminated, truncated);
        }
        Ok(out)
    }

    /// `Torque-v0`'s step: the clamped torques for one physics step (two when it is the
    /// scenario's last, so the final state is judged); the tracking reward while running.
    fn step_torque(&mut self, i: usize, action: &[f64]) -> Result<(bool, f64), String> {
        let tau: [f64; NJOINTS] = std::array::from_fn(|j| {
            let [lo, hi] = self.limits[j];
            action[j].max(lo).min(hi)
        });
        let duration = self.scenario.duration;
        let env = &mut self.envs[i];
        env.torques = tau;
        let sim = env.sim.as_mut().expect("a started env");
        let first = self.first;
        let step = |sim: &mut Simulation<'static>| {
            sim.step_torques(&tau)
                .map(|p| p.running())
                .map_err(|e| env_error(first + i, e))
        };
        let mut running = step(sim)?;
        let dt = sim.timestep();
        if running && sim.time() >= duration - 0.5 * dt {
            running = step(sim)?;
        }
        let reward = if running {
            tracking_reward(sim.estimate(), &sim.command(), dt)
        } else {
            0.0
        };
        Ok((running, reward))
    }

    /// `TerminalCost-v0`'s step: the weights (negatives as 0) as the terminal's diagonal,
    /// then the next planner tick; minus the tick's running cost while running.
    fn step_terminal(&mut self, i: usize, action: &[f64]) -> Result<(bool, f64), String> {
        let first = self.first;
        let sim = self.envs[i].sim.as_mut().expect("a started env");
        let mut m = [[0.0; NZ]; NZ];
        for (k, row) in m.iter_mut().enumerate() {
            row[k] = action[k].max(0.0);
        }
        sim.set_terminal(&m, &[0.0; NZ])
            .map_err(|e| env_error(first + i, e))?;
        let running = sim.tick().map_err(|e| env_error(first + i, e))?;
        let reward = match sim.plan() {
            Some(tick) if running => -tick.running_cost,
            _ => 0.0,
        };
        Ok((running, reward))
    }

    /// Appends environment `i`'s observation and flags to `out`.
    fn report(&self, i: usize, out: &mut Out, reward: f64, terminated: bool, truncated: bool) {
        let env = &self.envs[i];
        let sim = env.sim.as_ref().expect("a started env");
        let s = sim.estimate();
        match &self.kind {
            Kind::Torque { fields, legs } => {
                observe(s, &sim.command(), &env.torques, fields, legs, &mut out.obs)
            }
            Kind::TerminalCost => {
                let x = s.srb_state();
                let reference = sim.plan().map(|t| t.x_des_now).unwrap_or(x);
                out.obs.extend((x - reference).iter());
                let phase = sim.gait_phase().map(|p| std::f64::consts::TAU * p);
                out.obs.extend(phase.iter().map(|p| p.sin()));
                out.obs.extend(phase.iter().map(|p| p.cos()));
            }
        }
        out.rewards.push(reward);
        out.terminated.push(terminated);
        out.truncated.push(truncated);
        out.times.push(sim.time());
    }
}

/// A job for a worker thread.
enum Job {
    Reset(Option<Vec<u64>>),
    Step(Vec<f64>),
}

/// A worker thread and its channels.
struct Worker {
    jobs: Sender<Job>,
    results: Mutex<Receiver<Result<Out, String>>>,
    handle: Option<JoinHandle<()>>,
}

impl Worker {
    fn spawn(scenario: Scenario, options: SimOptions, kind: Kind, first: usize, n: usize) -> Self {
        let (jobs, job_rx) = channel::<Job>();
        let (result_tx, results) = channel();
        let handle = std::thread::spawn(move || {
            let mut share = Share::new(scenario, options, kind, first, n);
            for job in job_rx {
                let result = match job {
                    Job::Reset(seeds) => share.reset(seeds.as_deref()),
                    Job::Step(actions) => share.step(&actions),
                };
                if result_tx.send(result).is_err() {
                    break;
                }
            }
        });
        Self {
            jobs,
            results: Mutex::new(results),
            handle: Some(handle),
        }
    }
}

/// n environments of one scenario, stepped in Rust over `threads` threads.
#[pyclass(module = "quadlab._quadlab")]
pub struct VectorEnv {
    workers: Vec<Worker>,
    /// Environments per worker.
    sizes: Vec<usize>,
    action_len: usize,
    obs_len: usize,
    num_envs: usize,
    last: Out,
}

impl VectorEnv {
    /// Sends each worker its job and gathers the results in environment order, with the GIL
    /// released.
    fn run(&mut self, py: Python<'_>, jobs: Vec<Job>) -> PyResult<()> {
        let workers = &self.workers;
        let stopped = || "a worker thread has stopped".to_string();
        let outs = py.detach(|| -> Result<Vec<Out>, String> {
            for (worker, job) in workers.iter().zip(jobs) {
                worker.jobs.send(job).map_err(|_| stopped())?;
            }
            workers
                .iter()
                .map(|w| {
                    let results = w.results.lock().map_err(|_| stopped())?;
                    results.recv().map_err(|_| stopped())?
                })
                .collect()
        });
        let mut last = Out::default();
        for out in outs.map_err(PyValueError::new_err)? {
            last.obs.extend_from_slice(&out.obs);
            last.rewards.extend_from_slice(&out.rewards);
            last.terminated.extend_from_slice(&out.terminated);
            last.truncated.extend_from_slice(&out.truncated);
            last.times.extend_from_slice(&out.times);
        }
        self.last = last;
        Ok(())
    }

    /// `rows` split into the workers' shares of `width` values per environment.
    fn split<T: Clone>(&self, rows: &[T], width: usize) -> Vec<Vec<T>> {
        let mut at = 0;
        self.sizes
            .iter()
            .map(|&n| {
                let share = rows[at..at + n * width].to_vec();
                at += n * width;
                share
            })
            .collect()
    }
}

#[pymethods]
impl VectorEnv {
    /// `kind` is "torque" (with `fields` and `legs`) or "terminal_cost".
    #[new]
    #[pyo3(signature = (scenario, overrides, num_envs, threads, kind, fields=Vec::new(), legs=vec![0, 1, 2, 3], mjcf=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        scenario: &str,
        overrides: Vec<String>,
        num_envs: usize,
        threads: usize,
        kind: &str,
        fields: Vec<String>,
        legs: Vec<usize>,
        mjcf: Option<PathBuf>,
    ) -> PyResult<Self> {
        if num_envs == 0 || threads == 0 {
            return Err(PyValueError::new_err(format!(
                "VectorEnv: num_envs and threads must be >= 1, got {num_envs} and {threads}"
            )));
        }
        let scenario = Scenario::locate(scenario, &overrides).map_err(value_error)?;
        let kind = match kind {
            "torque" => {
                let fields = fields
                    .iter()
                    .map(|n| {
                        field(n).ok_or_else(|| {
                            PyValueError::new_err(format!("VectorEnv: unknown observation {n:?}"))
                        })
                    })
                    .collect::<PyResult<Vec<_>>>()?;
                let legs: [usize; NLEGS] = legs
                    .try_into()
                    .ok()
                    .filter(|l: &[usize; NLEGS]| {
                        let mut s = *l;
                        s.sort_unstable();
                        s == [0, 1, 2, 3]
                    })
                    .ok_or_else(|| {
                        PyValueError::new_err("VectorEnv: legs must order 0, 1, 2, 3")
                    })?;
                Kind::Torque { fields, legs }
            }
            "terminal_cost" => Kind::TerminalCost,
            other => {
                return Err(PyValueError::new_err(format!(
                    "VectorEnv: kind must be \"torque\" or \"terminal_cost\", got {other:?}"
                )))
            }
        };
        let options = SimOptions {
            mjcf,
            ..SimOptions::default()
        };
        let threads = threads.min(num_envs);
        let sizes: Vec<usize> = (0..threads)
            .map(|t| num_envs / threads + usize::from(t < num_envs % threads))
            .collect();
        let mut first = 0;
        let workers = sizes
            .iter()
            .map(|&n| {
                let w = Worker::spawn(scenario.clone(), options.clone(), kind.clone(), first, n);
                first += n;
                w
            })
            .collect();
        Ok(Self {
            workers,
            sizes,
            action_len: kind.action_len(),
            obs_len: kind.obs_len(),
            num_envs,
            last: Out::default(),
        })
    }

    /// Resets every environment, with `seeds` (one each) or each to its next episode.
    #[pyo3(signature = (seeds=None))]
    fn reset(&mut self, py: Python<'_>, seeds: Option<Vec<u64>>) -> PyResult<()> {
        if let Some(s) = &seeds {
            if s.len() != self.num_envs {
                return Err(PyValueError::new_err(format!(
                    "VectorEnv.reset: {} seeds for {} environments",
                    s.len(),
                    self.num_envs
                )));
            }
        }
        let jobs = match &seeds {
            Some(s) => self
                .split(s, 1)
                .into_iter()
                .map(|s| Job::Reset(Some(s)))
                .collect(),
            None => self.sizes.iter().map(|_| Job::Reset(None)).collect(),
        };
        self.run(py, jobs)
    }

    /// One step of every environment under `actions` (num_envs × action length, float64).
    fn step(&mut self, py: Python<'_>, actions: PyReadonlyArray2<'_, f64>) -> PyResult<()> {
        let a = actions.as_array();
        let width = self.action_len;
        if a.shape() != [self.num_envs, width] {
            return Err(PyValueError::new_err(format!(
                "VectorEnv.step: actions must be {}×{width}, got {:?}",
                self.num_envs,
                a.shape()
            )));
        }
        let flat: Vec<f64> = a.iter().copied().collect();
        if let Some(bad) = flat.iter().position(|v| !v.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "VectorEnv.step: env {}'s action is not finite: {}",
                bad / width,
                flat[bad]
            )));
        }
        let jobs = self
            .split(&flat, width)
            .into_iter()
            .map(Job::Step)
            .collect();
        self.run(py, jobs)
    }

    /// Copies the latest observations (num_envs × obs_len, row-major), rewards, flags and
    /// times into the caller's arrays.
    fn read(
        &self,
        obs: &Bound<'_, PyArray1<f64>>,
        rewards: &Bound<'_, PyArray1<f64>>,
        terminated: &Bound<'_, PyArray1<bool>>,
        truncated: &Bound<'_, PyArray1<bool>>,
        times: &Bound<'_, PyArray1<f64>>,
    ) -> PyResult<()> {
        let last = &self.last;
        copy_into(obs, &last.obs)?;
        copy_into(rewards, &last.rewards)?;
        copy_into(terminated, &last.terminated)?;
        copy_into(truncated, &last.truncated)?;
        copy_into(times, &last.times)
    }

    #[getter]
    fn obs_len(&self) -> usize {
        self.obs_len
    }

    #[getter]
    fn num_envs(&self) -> usize {
        self.num_envs
    }

    #[getter]
    fn threads(&self) -> usize {
        self.sizes.len()
    }

    /// Stops the worker threads (their simulations are dropped on them).
    fn close(&mut self) {
        for w in &mut self.workers {
            let (tx, _) = channel();
            drop(std::mem::replace(&mut w.jobs, tx));
            if let Some(h) = w.handle.take() {
                let _ = h.join();
            }
        }
        self.workers.clear();
    }
}

impl Drop for VectorEnv {
    fn drop(&mut self) {
        self.close();
    }
}

fn copy_into<T: numpy::Element + Copy>(dst: &Bound<'_, PyArray1<T>>, src: &[T]) -> PyResult<()> {
    let mut dst = dst.readwrite();
    let slice = dst
        .as_slice_mut()
        .map_err(|e| PyValueError::new_err(format!("VectorEnv.read: {e}")))?;
    if slice.len() != src.len() {
        return Err(PyValueError::new_err(format!(
            "VectorEnv.read: an array of {} for {} values",
            slice.len(),
            src.len()
        )));
    }
    slice.copy_from_slice(src);
    Ok(())
}
