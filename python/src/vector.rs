//! `quadlab._quadlab.VectorEnv`: n simulations of one scenario stepped in Rust, split over
//! worker threads, behind the native vector environments of `quadlab/envs/vector.py`.
//!
//! Each worker thread owns its share of the environments for their whole life (a
//! simulation is built, stepped and dropped on one thread); the calling thread hands out
//! the actions and waits with the GIL released. A batch step writes every
//! environment's observation, reward and flags into flat buffers that the Python side
//! copies into its preallocated arrays; autoreset and the episodes' seeds are `share.rs`'s.

use std::path::PathBuf;
use std::sync::mpsc::{channel, Receiver, Sender};
use std::sync::Mutex;
use std::thread::JoinHandle;

use numpy::{PyArray1, PyReadonlyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use quadlab::scenario::Scenario;
use quadlab::sim::SimOptions;

use crate::convert::copy_into;
use crate::observe::observation;
use crate::share::{Kind, Out, Share};
use crate::value_error;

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
    fn spawn(
        scenario: Scenario,
        options: SimOptions,
        kind: Kind,
        range: (usize, usize),
        same_step: bool,
    ) -> Self {
        let (jobs, job_rx) = channel::<Job>();
        let (result_tx, results) = channel();
        let handle = std::thread::spawn(move || {
            let mut share = Share::new(scenario, options, kind, range, same_step);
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
            last.final_obs.extend_from_slice(&out.final_obs);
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
    #[pyo3(signature = (scenario, overrides, num_envs, threads, kind, fields=Vec::new(), legs=vec![0, 1, 2, 3], mjcf=None, same_step=false))]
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
        same_step: bool,
    ) -> PyResult<Self> {
        if num_envs == 0 || threads == 0 {
            return Err(PyValueError::new_err(format!(
                "VectorEnv: num_envs and threads must be >= 1, got {num_envs} and {threads}"
            )));
        }
        let scenario = Scenario::locate(scenario, &overrides).map_err(value_error)?;
        let kind = match kind {
            "torque" => {
                let (fields, legs) =
                    observation("VectorEnv", &fields, legs).map_err(PyValueError::new_err)?;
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
                let range = (first, n);
                let w = Worker::spawn(
                    scenario.clone(),
                    options.clone(),
                    kind.clone(),
                    range,
                    same_step,
                );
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
        copy_into("VectorEnv.read", obs, &last.obs)?;
        copy_into("VectorEnv.read", rewards, &last.rewards)?;
        copy_into("VectorEnv.read", terminated, &last.terminated)?;
        copy_into("VectorEnv.read", truncated, &last.truncated)?;
        copy_into("VectorEnv.read", times, &last.times)
    }

    /// Under "same step" autoreset, copies the latest step's final observations (num_envs ×
    /// obs_len; NaN rows for the environments that did not end) into `final_obs`.
    fn read_final(&self, final_obs: &Bound<'_, PyArray1<f64>>) -> PyResult<()> {
        copy_into("VectorEnv.read", final_obs, &self.last.final_obs)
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
