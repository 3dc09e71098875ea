//! Algorithm 1 of the paper: the SRB model-predictive force planner.
//!
//! ```text
//! min_{u₁…u_N}  Σᵢ₌₁ᴺ γ^(i−1) r(x̂ᵢ, x_des,ᵢ, uᵢ)          (MPC)
//!   s.t.  x̂₀ = x_k,   x̂ᵢ = Φ(δ, x̂ᵢ₋₁, ϑᵢ, uᵢ)               (dynamics)
//!         C(i) uᵢ = 0                                      (swing feet carry no force)
//!         |f_x|, |f_y| ≤ μ f_z,  0 ≤ f_z ≤ f_max            (friction pyramid, bounds)
//! ```
//!
//! `uᵢ` acts over step i and `x̂ᵢ` is the state at its end. The nonlinear dynamics are
//! linearised along the current guess of the trajectory into one QP with states and stance
//! forces as variables (swing-foot forces are not variables at all), solved by the Riccati
//! interior point (`control::riccati`, stages from `stages.rs`) or by Clarabel on the
//! sparse formulation (`assembly.rs`), posed and solved in `qp_solve.rs`: [`QpMethod`].
//! One SQP iteration per tick (real-time iteration), warm-started from the shifted previous
//! plan, is the default; more iterations with a step-norm test converge to the nonlinear
//! optimum.
//!
//! With a [`Terminal::Q`] cost the last running cost is replaced by
//! `Q(x̂_N, x_des,N, u_N; w) = zᵀ diag(w) z`, `z = [x̂_N − x_des,N; Σ f_N − m g]` — the RQL
//! actor (Algorithm 2), the same QP with the same constraints.

mod assembly;
mod cache;
mod io;
mod qp_solve;
mod rollout;
mod settings;
mod stages;
mod terminal;
mod warm_start;

use crate::model::legs;
use std::collections::HashMap;
use std::rc::Rc;
use std::time::Instant;

use nalgebra::{SMatrix, SVector, Vector3};
use serde::Serialize;
use thiserror::Error;

use self::assembly::{project_force, Layout};
use self::cache::*;
pub use self::io::*;
pub use self::rollout::*;
pub use self::settings::{ranges, FrictionModel, MpcSettings, QpMethod, MAX_HORIZON};
use self::stages::ForceOwners;
pub use self::terminal::*;
use super::cost::RunningCost;
use super::qp::{QpError, QpStatus};
use super::riccati::{RiccatiSolver, Stage};
use crate::model::params::SrbParams;
use crate::model::srb::{leg_force, Forces, Levers, Linearization, SrbModel, State, NLEGS, NX};

/// The MPC force planner. Keeps, per contact-schedule pattern, the QP layout and (once
/// Clarabel is needed) one Clarabel solver.
pub struct Mpc {
    model: SrbModel,
    settings: MpcSettings,
    cost: RunningCost,
    terminal: Terminal,
    /// Whether `terminal` was checked when it was set ([`Mpc::set_checked_terminal`]), so
    /// the ticks need not check it again.
    terminal_checked: bool,
    cache: HashMap<CacheKey, Cached>,
    riccati: RiccatiSolver,
    stages: Vec<Stage>,
    riccati_fallbacks: usize,
    z: Vec<f64>,
    /// The last plan's forces and states (empty: none), the next tick's warm start.
    previous: Vec<Forces>,
    previous_states: Vec<State>,
    fallbacks: usize,
    p_values: Vec<f64>,
    a_values: Vec<f64>,
    q: Vec<f64>,
    b: Vec<f64>,
    lin: Vec<Linearization>,
}

/// At most this many solvers are cached; the cache is cleared when full.
const CACHE_LIMIT: usize = 128;

impl Mpc {
    /// A planner for the SRB `params` with `settings`.
    pub fn new(params: SrbParams, settings: MpcSettings) -> Result<Self, MpcError> {
        settings.validate()?;
        let cost = RunningCost::new(
            settings.state_weights,
            settings.force_weights,
            params.mass,
            params.gravity,
        );
        let model = SrbModel::new(params).ok_or(MpcError::SingularInertia)?;
        Ok(Self {
            model,
            settings,
            cost,
            terminal: Terminal::Running,
            terminal_checked: false,
            cache: HashMap::new(),
            riccati: RiccatiSolver::default(),
            stages: Vec::new(),
            riccati_fallbacks: 0,
            z: Vec::new(),
            previous: Vec::new(),
            previous_states: Vec::new(),
            fallbacks: 0,
            p_values: Vec::new(),
            a_values: Vec::new(),
            q: Vec::new(),
            b: Vec::new(),
            lin: Vec::new(),
        })
    }

    /// The settings.
    pub fn settings(&self) -> &MpcSettings {
        &self.settings
    }

    /// The SRB model planned with.
    pub fn model(&self) -> &SrbModel {
        &self.model
    }

    /// The running cost.
    pub fn cost(&self) -> &RunningCost {
        &self.cost
    }

    /// Sets the last step's cost (RQL's Q-function, or back to the running cost); it is
    /// checked at every tick.
    pub fn set_terminal(&mut self, terminal: Terminal) {
        self.terminal = terminal;
        self.terminal_checked = false;
    }

    /// Sets the last step's cost after checking it once (finite; a quadratic's `M`
    /// symmetric positive semi-definite): the ticks then skip the check.
    pub fn set_checked_terminal(&mut self, terminal: Terminal) -> Result<(), MpcError> {
        terminal.check()?;
        self.terminal = terminal;
        self.terminal_checked = true;
        Ok(())
    }

    /// Forgets the previous plan: the next tick starts from static forces, not from the
    /// shifted plan.
    pub fn forget_plan(&mut self) {
        self.previous.clear();
        self.previous_states.clear();
    }

    /// Number of ticks that fell back because the QP did not solve.
    pub fn fallbacks(&self) -> usize {
        self.fallbacks
    }

    fn check_input(&self, input: &MpcInput, check_terminal: bool) -> Result<(), MpcError> {
        let n = self.settings.horizon;
        for (what, got) in [
            ("x_des", input.x_des.len()),
            ("levers", input.levers.len()),
            ("contacts", input.contacts.len()),
        ] {
            if got != n {
                return Err(MpcError::Horizon {
                    what,
                    got,
                    horizon: n,
                });
            }
        }
        let non_finite = |what: String| Err(MpcError::NonFinite { what });
        if input.x0.iter().any(|v| !v.is_finite()) {
            return non_finite("x0".into());
        }
        for (i, x) in input.x_des.iter().enumerate() {
            if x.iter().any(|v| !v.is_finite()) {
                return non_finite(format!("x_des[{i}]"));
            }
        }
        for (i, l) in input.levers.iter().enumerate() {
            if l.iter().any(|r| r.iter().any(|v| !v.is_finite())) {
                return non_finite(format!("levers[{i}]"));
            }
        }
        match (&self.terminal, check_terminal && !self.terminal_checked) {
            (Terminal::Q(_), _) | (Terminal::Quadratic { .. }, true) => self.terminal.check(),
            _ => Ok(()),
        }
    }

    /// One tick: plans forces over the horizon.
    pub fn solve(&mut self, input: &MpcInput) -> Result<MpcOutput, MpcError> {
        let mut out = MpcOutput::default();
        self.solve_into(input, &mut out)?;
        Ok(out)
    }

    /// One tick into `out`, whose vectors are reused: after the first ticks of each contact
    /// pattern, a tick allocates nothing (with the Riccati solver).
    pub fn solve_into(&mut self, input: &MpcInput, out: &mut MpcOutput) -> Result<(), MpcError> {
        self.solve_with(input, out, None)
    }

    /// One tick into `out` with the terminal cost given by `model` when set: its local
    /// quadratic model at the predicted terminal point `z̄ = [x̂_N − x_des,N; Σ f_N − m g]`
    /// replaces the terminal cost at every SQP iteration (`z̄` from the warm start on the
    /// first, from the last iterate after that), so further SQP iterations refine it.
    pub fn solve_with(
        &mut self,
        input: &MpcInput,
        out: &mut MpcOutput,
        mut model: Option<&mut dyn TerminalModel>,
    ) -> Result<(), MpcError> {
        let start = Instant::now();
        // A model's local quadratics are convex by construction; a fixed one is checked.
        self.check_input(input, model.is_none())?;
        if model.is_some() {
            self.hand_terminal_to_model();
        }
        out.step_norms.clear();
        if input.contacts.iter().all(|c| c.iter().all(|s| !s)) {
            self.no_stance(input, out);
            out.solve_time = start.elapsed().as_secs_f64();
            return Ok(());
        }

        self.initial_guess_into(input, out);
        let key = CacheKey::new(input.contacts, self.terminal.pattern());
        self.cache_layout(&key, input.contacts);
        // Cost: P and q do not depend on the linearisation.
        let layout = Rc::clone(&self.cache[&key].layout);
        self.fill_q(&layout, input);

        let mut status = QpStatus::Unsolved;
        let mut qp_iterations = 0;
        let mut solved_once = false;
        for _ in 0..self.settings.sqp_iterations {
            if let Some(model) = model.as_deref_mut() {
                self.model_terminal(model, input, out)?;
                self.fill_q(&layout, input);
            }
            self.linearize(input, &out.states, &out.forces);
            let solution = self.solve_qp(&key, &layout, &out.states, &out.forces)?;
            status = solution.status;
            qp_iterations += solution.iterations;
            if !status.is_usable() {
                break;
            }
            solved_once = true;
            let step = self.take_iterate(&layout, out);
            out.step_norms.push(step);
            if step < self.settings.sqp_tolerance {
                break;
            }
        }

        out.outcome = if solved_once {
            Outcome::Optimal
        } else {
            self.fall_back(input, out)
        };
        self.remember(out);
        out.status = status;
        out.qp_iterations = qp_iterations;
        out.sqp_iterations = out.step_norms.len().max(1);
        out.solve_time = start.elapsed().as_secs_f64();
        Ok(())
    }

    /// A terminal model writes the terminal cost from here on (a user's check no longer
    /// holds): the terminal becomes a quadratic for it to fill.
    fn hand_terminal_to_model(&mut self) {
        self.terminal_checked = false;
        if !matches!(self.terminal, Terminal::Quadratic { .. }) {
            self.terminal = Terminal::Quadratic {
                m: SMatrix::zeros(),
                g: SVector::zeros(),
            };
        }
    }

    /// A tick with no foot in stance anywhere in the horizon: no forces, the free flight
    /// predicted.
    fn no_stance(&mut self, input: &MpcInput, out: &mut MpcOutput) {
        out.forces.clear();
        out.forces.resize(self.settings.horizon, Forces::zeros());
        self.predict(input, out);
        self.remember(out);
        out.outcome = Outcome::NoStance;
        out.status = QpStatus::Unsolved;
        out.qp_iterations = 0;
        out.sqp_iterations = 0;
    }

    /// Builds the QP layout of a contact pattern and terminal once (the cache is emptied when
    /// full).
    fn cache_layout(&mut self, key: &CacheKey, contacts: &[[bool; NLEGS]]) {
        if self.cache.contains_key(key) {
            return;
        }
        if self.cache.len() >= CACHE_LIMIT {
            self.cache.clear();
        }
        let layout = Layout::new(contacts);
        let owners = ForceOwners::new(&layout);
        self.cache.insert(
            *key,
            Cached {
                layout: Rc::new(layout),
                owners,
                solver: None,
            },
        );
    }

    /// The QP's solution `self.z` as the next iterate (forces projected onto their bounds)
    /// in `out`; returns the largest change of any state or force entry.
    fn take_iterate(&self, layout: &Layout, out: &mut MpcOutput) -> f64 {
        let z = &self.z;
        let (states, forces) = (&mut out.states, &mut out.forces);
        let mut step: f64 = 0.0;
        for i in 0..self.settings.horizon {
            for k in 0..NX {
                let v = z[layout.x_col(i) + k];
                step = step.max((v - states[i][k]).abs());
                states[i][k] = v;
            }
            for leg in 0..NLEGS {
                if let Some(col) = layout.force_col[i][leg] {
                    let f =
                        project_force(Vector3::new(z[col], z[col + 1], z[col + 2]), &self.settings);
                    step = step.max((f - leg_force(&forces[i], leg)).abs().max());
                    forces[i]
                        .fixed_rows_mut::<3>(legs::start(leg))
                        .copy_from(&f);
                }
            }
        }
        step
    }

    /// No QP solved: the shifted previous plan (or the static guess) goes to the legs open
    /// loop, with what it does predicted; counted as a fallback.
    fn fall_back(&mut self, input: &MpcInput, out: &mut MpcOutput) -> Outcome {
        self.fallbacks += 1;
        let outcome = if self.initial_guess_into(input, out) {
            Outcome::FallbackShifted
        } else {
            Outcome::FallbackStatic
        };
        self.predict(input, out);
        outcome
    }

    /// Sets the terminal cost to `model`'s local quadratic at the predicted terminal point of
    /// `out` (checked finite: a critic that diverged is an error, not a NaN plan).
    fn model_terminal(
        &mut self,
        model: &mut dyn TerminalModel,
        input: &MpcInput,
        out: &MpcOutput,
    ) -> Result<(), MpcError> {
        let last = self.settings.horizon - 1;
        let z_bar = SVector::<f64, NZ>::from(z_vector(
            &out.states[last],
            &input.x_des[last],
            &out.forces[last],
            self.model.params().mg(),
        ));
        let Terminal::Quadratic { m, g } = &mut self.terminal else {
            unreachable!("solve_with set a quadratic terminal");
        };
        model.local_model(&z_bar, m, g);
        if m.iter().chain(g.iter()).any(|v| !v.is_finite()) {
            return Err(MpcError::NonFinite {
                what: "the critic's terminal model M or g".into(),
            });
        }
        Ok(())
    }

    /// Ticks whose QP the Riccati solver did not solve (Clarabel solved them instead).
    pub fn riccati_fallbacks(&self) -> usize {
        self.riccati_fallbacks
    }

    /// Linearises `Φ` at `(x̂ᵢ₋₁, uᵢ)` for every step (`x̂₋₁ = x₀`).
    fn linearize(&mut self, input: &MpcInput, states: &[State], forces: &[Forces]) {
        let delta = self.settings.delta;
        self.lin.clear();
        for i in 0..states.len() {
            let x_prev = if i == 0 { input.x0 } else { &states[i - 1] };
            self.lin.push(self.model.step_euler_linearized(
                delta,
                x_prev,
                &input.levers[i],
                &forces[i],
            ));
        }
    }

    /// `q`: `−2 γ^i P_x x_des,i` on states, `−2 γ^i P_u u_des` on stance forces, or the
    /// Q-function's linear terms on the last step.
    fn fill_q(&mut self, layout: &Layout, input: &MpcInput) {
        self.q.clear();
        self.q.resize(layout.n, 0.0);
        let last = layout.horizon - 1;
        let mg = self.model.params().mg();
        for i in 0..layout.horizon {
            if let (Terminal::Quadratic { m, g }, true) = (&self.terminal, i == last) {
                // zᵀ M z + gᵀ z with z = G y − z_ref: linear term Gᵀ (g − 2 M z_ref).
                let mut z_ref = SVector::<f64, NZ>::zeros();
                z_ref.fixed_rows_mut::<NX>(0).copy_from(&input.x_des[i]);
                z_ref[SUM_F + legs::Z] = mg;
                let lin = g - 2.0 * m * z_ref;
                for k in 0..NX {
                    self.q[layout.x_col(i) + k] = lin[k];
                }
                for col in layout.force_col[i].iter().flatten() {
                    for k in 0..3 {
                        self.q[col + k] = lin[SUM_F + k];
                    }
                }
                continue;
            }
            let discount = self.settings.gamma.powi(i as i32);
            let q_weights = match &self.terminal {
                Terminal::Q(w) if i == last => Some(w),
                _ => None,
            };
            for k in 0..NX {
                let w = q_weights.map_or(discount * self.cost.state_weights[k], |w| w[k]);
                self.q[layout.x_col(i) + k] = -2.0 * w * input.x_des[i][k];
            }
            for col in layout.force_col[i].iter().flatten() {
                for k in 0..3 {
                    self.q[col + k] = match q_weights {
                        Some(w) => -2.0 * w[SUM_F + k] * if k == legs::Z { mg } else { 0.0 },
                        None => {
                            -2.0 * discount
                                * self.cost.force_weights[k]
                                * self.cost.force_reference[k]
                        }
                    };
                }
            }
        }
    }
}
