//! One worker thread's share of a native vector environment's batch: its environments,
//! stepped, reset and observed in order (`vector.rs` hands out the jobs).
//!
//! Autoreset is gymnasium 1.x's, in either mode: "next step" (the default) resets an
//! environment that ended at one step at the next (its action ignored, reward 0, flags
//! false); "same step" resets it at once, reporting the ended step's reward and flags with
//! the new episode's first observation, and the ended episode's last observation beside it
//! (`Out::final_obs`). An environment's k-th reset after `reset(seed = s)` uses seed `s`
//! for k = 0 and [`episode_seed`]`(s, k)` after, so a batch is reproducible from its seeds.

use pyo3::prelude::*;
use quadlab::control::critic::NZ;
use quadlab::model::srb::NLEGS;
use quadlab::plant::NJOINTS;
use quadlab::scenario::Scenario;
use quadlab::sim::metrics::Status;
use quadlab::sim::{SimOptions, Simulation};

use crate::observe::{observe, Field};
use crate::torque_step::torque_step;

/// Which environment the batch runs.
#[derive(Clone, Debug)]
pub enum Kind {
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
    pub fn action_len(&self) -> usize {
        match self {
            Kind::Torque { .. } => NJOINTS,
            Kind::TerminalCost => NZ,
        }
    }

    /// An environment's observation length.
    pub fn obs_len(&self) -> usize {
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
pub struct Out {
    pub obs: Vec<f64>,
    pub rewards: Vec<f64>,
    pub terminated: Vec<bool>,
    pub truncated: Vec<bool>,
    pub times: Vec<f64>,
    /// Under "same step" autoreset, each ended environment's last observation (NaN rows for
    /// the others); empty under "next step".
    pub final_obs: Vec<f64>,
}

/// A share of the batch, owned by one thread.
pub struct Share {
    scenario: Scenario,
    options: SimOptions,
    kind: Kind,
    first: usize,
    envs: Vec<Env>,
    /// "Same step" autoreset (else "next step").
    same_step: bool,
}

impl Share {
    pub fn new(
        scenario: Scenario,
        options: SimOptions,
        kind: Kind,
        (first, n): (usize, usize),
        same_step: bool,
    ) -> Self {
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
            first,
            envs,
            same_step,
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
    pub fn reset(&mut self, seeds: Option<&[u64]>) -> Result<Out, String> {
        let mut out = Out::default();
        for i in 0..self.envs.len() {
            self.start(i, seeds.map(|s| s[i]))?;
            self.report(i, &mut out, 0.0, false, false);
        }
        Ok(out)
    }

    /// One step of every environment under `actions` (row-major, one row each).
    pub fn step(&mut self, actions: &[f64]) -> Result<Out, String> {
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
            if self.same_step && running {
                let n = self.kind.obs_len();
                out.final_obs.extend(std::iter::repeat_n(f64::NAN, n));
            } else if self.same_step {
                self.observe(i, &mut out.final_obs);
                self.start(i, None)?;
            } else {
                self.envs[i].ended = !running;
            }
            self.report(i, &mut out, reward, terminated, truncated);
        }
        Ok(out)
    }

    /// `Torque-v0`'s step ([`torque_step`]).
    fn step_torque(&mut self, i: usize, action: &[f64]) -> Result<(bool, f64), String> {
        let first = self.first;
        let env = &mut self.envs[i];
        let sim = env.sim.as_mut().expect("a started env");
        let step = torque_step(sim, action).map_err(|e| env_error(first + i, e))?;
        env.torques = step.torques;
        Ok((step.running, step.reward))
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
        self.observe(i, &mut out.obs);
        out.rewards.push(reward);
        out.terminated.push(terminated);
        out.truncated.push(truncated);
        let sim = self.envs[i].sim.as_ref().expect("a started env");
        out.times.push(sim.time());
    }

    /// Appends environment `i`'s observation to `obs`.
    fn observe(&self, i: usize, obs: &mut Vec<f64>) {
        let env = &self.envs[i];
        let sim = env.sim.as_ref().expect("a started env");
        let s = sim.estimate();
        match &self.kind {
            Kind::Torque { fields, legs } => {
                observe(s, &sim.command(), &env.torques, fields, legs, obs)
            }
            Kind::TerminalCost => {
                let x = s.srb_state();
                let reference = sim.plan().map(|t| t.x_des_now).unwrap_or(x);
                obs.extend((x - reference).iter());
                let phase = sim.gait_phase().map(|p| std::f64::consts::TAU * p);
                obs.extend(phase.iter().map(|p| p.sin()));
                obs.extend(phase.iter().map(|p| p.cos()));
            }
        }
    }
}
