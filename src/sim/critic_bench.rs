//! The planner's tick outside the closed loop, on a synthetic trotting problem: the MPC's
//! and RQL's tick with each critic model frozen and learning, the learning ones timed in
//! blocks interleaved with their frozen twin so the ratio of the two is measured under the
//! same machine load (these machines drift by more than the effect within a minute).
//!
//! Used by `quadlab bench` and by the criterion bench (`benches/mpc_solve.rs`), so the two
//! time the same tick.

use std::time::Instant;

use nalgebra::{Matrix3, Vector3};

use super::stop::StopToken;
use super::RunError;
use crate::control::critic::{CriticModel, CriticReport, CriticSettings};
use crate::control::mpc::{MpcError, MpcInput, MpcOutput, MpcSettings};
use crate::control::rql::Rql;
use crate::control::{ForcePlanner, Sample};
use crate::model::params::SrbParams;
use crate::model::srb::{self, Forces, Levers, State};

/// The A1's single rigid body (mass and inertia of `A1_FACTS.md`).
pub fn a1_params() -> SrbParams {
    SrbParams {
        mass: 12.453,
        inertia: Matrix3::new(0.1401, 0.0, -0.0093, 0.0, 0.3693, 0.0, -0.0093, 0.0, 0.4042),
        gravity: 9.81,
    }
}

/// One planning problem: the start, the reference, the levers and the contact schedule.
#[derive(Clone, Debug)]
pub struct Problem {
    /// The measured state.
    pub x0: State,
    /// The reference at steps 1..=N.
    pub x_des: Vec<State>,
    /// Foot levers at steps 0..N.
    pub levers: Vec<Levers>,
    /// Stance at steps 0..N.
    pub contacts: Vec<[bool; 4]>,
}

impl Problem {
    /// A trot at 0.5 m/s with a 0.3 s period, N steps of `delta`, from a slightly tilted
    /// start.
    pub fn trot(n: usize, delta: f64) -> Self {
        let x0 = srb::state(
            Vector3::new(0.0, 0.0, 0.26),
            Vector3::new(0.03, -0.02, 0.0),
            Vector3::new(0.45, 0.0, 0.0),
            Vector3::zeros(),
        );
        let x_des = (1..=n)
            .map(|i| {
                let t = i as f64 * delta;
                srb::state(
                    Vector3::new(0.5 * t, 0.0, 0.26),
                    Vector3::zeros(),
                    Vector3::new(0.5, 0.0, 0.0),
                    Vector3::zeros(),
                )
            })
            .collect();
        let feet = [
            Vector3::new(0.19, -0.13, 0.0),
            Vector3::new(0.19, 0.13, 0.0),
            Vector3::new(-0.17, -0.13, 0.0),
            Vector3::new(-0.17, 0.13, 0.0),
        ];
        // Each foot is placed, at the start of its stance, under the hip at mid-stance:
        // the levers stay hip-sized at every horizon, as in a real tick.
        let levers = (0..n)
            .map(|i| {
                let p = Vector3::new(0.5 * i as f64 * delta, 0.0, 0.26);
                let touchdown = (i / 5) * 5;
                let placed = Vector3::new(0.5 * (touchdown as f64 + 2.5) * delta, 0.0, 0.0);
                std::array::from_fn(|leg| feet[leg] + placed - p)
            })
            .collect();
        // 5 steps per pair of legs at δ = 0.03 s.
        let contacts = (0..n)
            .map(|i| {
                if (i / 5) % 2 == 0 {
                    [true, false, false, true]
                } else {
                    [false, true, true, false]
                }
            })
            .collect();
        Self {
            x0,
            x_des,
            levers,
            contacts,
        }
    }

    /// The default MPC settings at horizon `n` and [`Problem::trot`] at their δ.
    pub fn default_trot(n: usize) -> (MpcSettings, Self) {
        let settings = MpcSettings {
            horizon: n,
            ..MpcSettings::default()
        };
        let problem = Self::trot(n, settings.delta);
        (settings, problem)
    }

    /// The planner's input.
    pub fn input(&self) -> MpcInput<'_> {
        MpcInput {
            x0: &self.x0,
            x_des: &self.x_des,
            levers: &self.levers,
            contacts: &self.contacts,
        }
    }
}

/// Samples in the replay buffer before timing (the default buffer of 500 is full).
const FILL: usize = 600;

/// RQL on `problem` with a critic of `model`, learning or frozen, whose replay buffer has
/// been filled with [`FILL`] samples wobbling around the reference.
pub fn filled_rql(
    settings: &MpcSettings,
    model: CriticModel,
    learn: bool,
    problem: &Problem,
) -> Result<CriticTick, MpcError> {
    let critic = CriticSettings {
        model,
        learn,
        ..CriticSettings::default()
    };
    let mut tick = CriticTick {
        rql: Rql::new(a1_params(), settings.clone(), critic)?,
        x_ref: problem.x_des[0],
        k: 0,
        qp_iterations: 0,
    };
    for _ in 0..FILL {
        tick.observe_next();
    }
    Ok(tick)
}

/// An RQL controller ticking on one problem: a new sample (a transition in, the oldest
/// out), the critic's update, the actor's plan — a tick as the simulation runs it.
pub struct CriticTick {
    rql: Rql,
    x_ref: State,
    k: usize,
    /// Interior-point iterations summed over the ticks.
    qp_iterations: u64,
}

impl CriticTick {
    fn observe_next(&mut self) {
        let u = Forces::from_fn(|i, _| if i % 3 == 2 { 30.0 } else { 1.0 });
        let mut x = self.x_ref;
        for (j, v) in x.iter_mut().enumerate() {
            *v += 0.01 * (((self.k % FILL) * (j + 3)) as f64 * 0.37).sin();
        }
        let sample = Sample::new(self.rql.cost(), &x, &self.x_ref, &u);
        self.rql.observe(&sample);
        self.k += 1;
    }

    /// One tick from a cold plan.
    pub fn tick(&mut self, input: &MpcInput, out: &mut MpcOutput) -> Result<(), MpcError> {
        self.observe_next();
        self.rql.forget_plan();
        self.rql.plan(input, out)?;
        self.qp_iterations += u64::from(out.qp_iterations);
        Ok(())
    }

    /// The critic's report.
    pub fn critic(&self) -> Option<CriticReport> {
        self.rql.critic()
    }
}

/// One model's learning tick beside its frozen one.
#[derive(Clone, Debug)]
pub struct CriticTickTime {
    /// The critic model.
    pub model: CriticModel,
    /// Horizon N.
    pub horizon: usize,
    /// Median frozen tick over the blocks (µs).
    pub frozen_us: f64,
    /// Median learning tick over the blocks (µs).
    pub learning_us: f64,
    /// Median over the pairs of learning / frozen, each pair timed back to back.
    pub ratio: f64,
    /// The pairs' ratios' quartiles (25 % and 75 %).
    pub ratio_quartiles: (f64, f64),
    /// Interior-point iterations per timed tick, frozen and learning: the learned
    /// terminal changes the plan, and with it the actor's share of the tick.
    pub qp_iterations: (f64, f64),
}

/// Times each model's learning tick against its frozen one at horizon `n`: `blocks` pairs
/// of `ticks`-tick blocks, the order within a pair alternating.
pub fn time_critic_ticks(
    n: usize,
    blocks: usize,
    ticks: usize,
    stop: &StopToken,
) -> Result<Vec<CriticTickTime>, RunError> {
    let (settings, problem) = Problem::default_trot(n);
    let input = problem.input();
    let mut out = MpcOutput::default();
    let mut rows = Vec::new();
    for model in [CriticModel::Diagonal, CriticModel::Full, CriticModel::Mlp] {
        let mut frozen = filled_rql(&settings, model, false, &problem)?;
        let mut learning = filled_rql(&settings, model, true, &problem)?;
        let mut time = |t: &mut CriticTick| -> Result<f64, RunError> {
            let start = Instant::now();
            for _ in 0..ticks {
                t.tick(&input, &mut out)?;
            }
            Ok(start.elapsed().as_secs_f64() * 1e6 / ticks as f64)
        };
        // One untimed block each: caches, branch predictors, the first plans.
        time(&mut frozen)?;
        time(&mut learning)?;
        let counted = (frozen.qp_iterations, learning.qp_iterations);
        let (mut f, mut l, mut r) = (Vec::new(), Vec::new(), Vec::new());
        for b in 0..blocks {
            if stop.requested() {
                return Err(RunError::Interrupted);
            }
            let (tf, tl) = if b % 2 == 0 {
                let tf = time(&mut frozen)?;
                (tf, time(&mut learning)?)
            } else {
                let tl = time(&mut learning)?;
                (time(&mut frozen)?, tl)
            };
            f.push(tf);
            l.push(tl);
            r.push(tl / tf);
        }
        let ratio = median(&mut r); // sorts r for the quartiles below
        rows.push(CriticTickTime {
            model,
            horizon: n,
            frozen_us: median(&mut f),
            learning_us: median(&mut l),
            ratio,
            ratio_quartiles: (r[r.len() / 4], r[(3 * r.len()) / 4]),
            qp_iterations: (
                (frozen.qp_iterations - counted.0) as f64 / (blocks * ticks) as f64,
                (learning.qp_iterations - counted.1) as f64 / (blocks * ticks) as f64,
            ),
        });
    }
    Ok(rows)
}

/// The median of `v`, sorting it.
fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let m = v.len() / 2;
    if v.len() % 2 == 1 {
        v[m]
    } else {
        0.5 * (v[m - 1] + v[m])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::legs;

    #[test]
    fn the_learning_tick_learns_and_the_frozen_one_does_not() {
        let (settings, problem) = Problem::default_trot(5);
        let mut out = MpcOutput::default();
        for model in [CriticModel::Diagonal, CriticModel::Full, CriticModel::Mlp] {
            let mut frozen = filled_rql(&settings, model, false, &problem).unwrap();
            let mut learning = filled_rql(&settings, model, true, &problem).unwrap();
            let before = (frozen.critic().unwrap(), learning.critic().unwrap());
            for _ in 0..3 {
                frozen.tick(&problem.input(), &mut out).unwrap();
                learning.tick(&problem.input(), &mut out).unwrap();
            }
            let (f, l) = (frozen.critic().unwrap(), learning.critic().unwrap());
            assert_eq!(f.buffer_fill, 500, "{model:?}: the buffer is full");
            assert_eq!(f.weights, before.0.weights, "{model:?} frozen");
            assert_eq!(f.updates, 0, "{model:?} frozen");
            assert_eq!(l.updates, before.1.updates + 3, "{model:?} learning");
            assert!(l.parameter_change > 0.0, "{model:?} learning");
            // The plan supports the body: total vertical force within 30 % of m g.
            let fz: f64 = (0..4).map(|leg| out.forces[0][legs::normal(leg)]).sum();
            let mg = a1_params().mass * 9.81;
            assert!((fz / mg - 1.0).abs() < 0.3, "{model:?}: Σ fz = {fz}");
        }
    }

    #[test]
    fn the_paired_timing_reports_every_model() {
        let rows = time_critic_ticks(5, 2, 3, &StopToken::new()).unwrap();
        assert_eq!(rows.len(), 3);
        for r in &rows {
            assert!(r.frozen_us > 0.0 && r.learning_us > 0.0, "{r:?}");
            let (q1, q3) = r.ratio_quartiles;
            assert!(q1 <= r.ratio && r.ratio <= q3, "{r:?}");
            // Every timed tick planned: at least one interior-point iteration each.
            assert!(
                r.qp_iterations.0 >= 1.0 && r.qp_iterations.1 >= 1.0,
                "{r:?}"
            );
        }
    }
}
