//! The Riccati interior point and Clarabel solve the same MPC QPs: forces agree to 1e-6 N.

use crate::common;

use common::*;
use nalgebra::{SMatrix, SVector, Vector3};
use quadlab::control::mpc::{Mpc, MpcInput, MpcOutput, MpcSettings, QpMethod, Terminal, NZ};
use quadlab::model::srb::{self, State, NX, THETA, V};

/// A trotting horizon of `n` steps from a perturbed start, moving forward at `vx`.
fn problem(n: usize, vx: f64, roll: f64) -> Problem {
    let des = stand_state();
    let mut x0 = des;
    x0[THETA] = roll;
    x0[V] = 0.8 * vx;
    let delta = MpcSettings::default().delta;
    let x_des: Vec<State> = (1..=n)
        .map(|i| {
            let mut x = des;
            x[0] += vx * delta * i as f64;
            x[V] = vx;
            x
        })
        .collect();
    // Feet placed under the hips at mid-stance of each 5-step half period.
    let levers = x_des
        .iter()
        .enumerate()
        .map(|(i, x)| {
            let mid = ((i / 5) * 5) as f64 + 2.5;
            let feet = stand_feet().map(|f| f + Vector3::new(vx * delta * mid, 0.0, 0.0));
            levers(x, &feet)
        })
        .collect();
    (x0, x_des, levers, trot_schedule(n, 5))
}

type Problem = (State, Vec<State>, Vec<srb::Levers>, Vec<[bool; 4]>);

/// One tick planned by `solver` to the QP tolerance `tolerance`; returns the plan and the
/// QPs the Riccati solver handed to Clarabel.
fn solve_to(
    tolerance: f64,
    solver: QpMethod,
    n: usize,
    force_weight: f64,
    terminal: &Terminal,
    p: &Problem,
) -> (MpcOutput, usize) {
    let settings = MpcSettings {
        // Both solvers solve the exact QP (Clarabel has no barrier).
        qp_barrier: Some(0.0),
        horizon: n,
        solver,
        force_weights: [force_weight; 3],
        qp_tolerance: tolerance,
        qp_max_iterations: 200,
        ..MpcSettings::default()
    };
    let mut mpc = Mpc::new(a1_params(), settings).unwrap();
    mpc.set_terminal(terminal.clone());
    let out = mpc
        .solve(&MpcInput {
            x0: &p.0,
            x_des: &p.1,
            levers: &p.2,
            contacts: &p.3,
        })
        .unwrap();
    (out, mpc.riccati_fallbacks())
}

/// Largest force difference (N) between the two solvers' plans over the first `steps`.
fn force_gap(a: &MpcOutput, b: &MpcOutput, steps: usize) -> f64 {
    a.forces
        .iter()
        .zip(&b.forces)
        .take(steps)
        .map(|(fa, fb)| (fa - fb).amax())
        .fold(0.0, f64::max)
}

fn terminal_q() -> Terminal {
    let mut w = [0.0; NX + 3];
    for (k, v) in MpcSettings::default().state_weights.iter().enumerate() {
        w[k] = 10.0 * v;
    }
    w[NX..].copy_from_slice(&[1e-4, 1e-4, 1e-4]);
    Terminal::Q(w)
}

/// With `P_u = 1e-3` the optimum is unique and well conditioned: both solvers must land
/// on it to 1e-6 N, on short and long horizons, standing and trotting, with active
/// friction constraints, with the running and the Q-function terminal cost. (The
/// Q-function weighs only `Σ f` on the last step, so that step's split between the feet
/// is not unique where it changes neither the net force nor the moment; its states are.)
#[test]
fn riccati_and_clarabel_give_the_same_forces_and_states() {
    let mut active_friction = 0;
    for n in [1usize, 2, 5, 10, 30] {
        for (vx, roll) in [(0.0, 0.0), (0.5, 0.1), (1.5, -0.25)] {
            for terminal in [Terminal::Running, terminal_q()] {
                let p = problem(n, vx, roll);
                let (a, _) = solve_to(1e-12, QpMethod::Clarabel, n, 1e-3, &terminal, &p);
                let (b, fallbacks) = solve_to(1e-12, QpMethod::Riccati, n, 1e-3, &terminal, &p);
                let what = format!("N = {n}, vx = {vx}, roll = {roll}, {terminal:?}");
                assert_eq!(fallbacks, 0, "{what}: Riccati did not solve");
                let unique = match terminal {
                    Terminal::Running => n,
                    Terminal::Q(_) | Terminal::Quadratic { .. } => n - 1,
                };
                let gap = force_gap(&a, &b, unique);
                assert!(gap < 1e-6, "{what}: forces differ by {gap:e} N");
                for (xa, xb) in a.states.iter().zip(&b.states) {
                    let dx = (xa - xb).amax();
                    assert!(dx < 1e-6, "{what}: states differ by {dx:e}");
                }
                // Count feet on the pyramid's edge, so the test covers active constraints.
                let mu = MpcSettings::default().mu;
                active_friction += b
                    .forces
                    .iter()
                    .flat_map(|u| (0..4).map(move |leg| srb::leg_force(u, leg)))
                    .filter(|f: &Vector3<f64>| {
                        f.z > 1.0 && f.x.abs().max(f.y.abs()) > mu * f.z - 1e-4
                    })
                    .count();
            }
        }
    }
    assert!(
        active_friction > 0,
        "no problem had a friction constraint active"
    );
}

/// With the default `P_u = 1e-6` the optimum is nearly flat along the force directions the
/// body cannot feel (e.g. two diagonal feet pushing against each other); the two solvers
/// still agree to 1e-3 N when both solve to 1e-12.
#[test]
fn at_the_default_weights_the_solvers_agree_to_a_millinewton() {
    for n in [2usize, 10, 30] {
        let p = problem(n, 0.5, 0.1);
        let w = MpcSettings::default().force_weights[0];
        let (a, _) = solve_to(1e-12, QpMethod::Clarabel, n, w, &Terminal::Running, &p);
        let (b, fallbacks) = solve_to(1e-12, QpMethod::Riccati, n, w, &Terminal::Running, &p);
        assert_eq!(fallbacks, 0);
        let gap = force_gap(&a, &b, n);
        assert!(gap < 1e-3, "N = {n}: forces differ by {gap:e} N");
    }
}

/// A PSD `M` with couplings between every state and the net force (deterministic), and a
/// linear term: the terminal a critic's local quadratic model would give.
fn coupled_quadratic() -> Terminal {
    let l = SMatrix::<f64, NZ, NZ>::from_fn(|r, c| {
        let w = MpcSettings::default().state_weights;
        let diag = if r < NX { (10.0 * w[r]).sqrt() } else { 1e-2 };
        if r == c {
            diag
        } else {
            0.1 * diag * ((3 * r + 7 * c) as f64).sin()
        }
    });
    let g = SVector::<f64, NZ>::from_fn(|r, _| 0.5 * ((r as f64) * 1.3).cos());
    Terminal::Quadratic {
        m: l * l.transpose(),
        g,
    }
}

/// The general quadratic terminal with `M = diag(w)`, `g = 0` is the diagonal Q-function:
/// same plan, on both solvers.
#[test]
fn a_diagonal_quadratic_terminal_is_the_q_function() {
    let Terminal::Q(w) = terminal_q() else {
        unreachable!()
    };
    let quadratic = Terminal::Quadratic {
        m: SMatrix::<f64, NZ, NZ>::from_diagonal(&SVector::from_column_slice(&w)),
        g: SVector::zeros(),
    };
    for solver in [QpMethod::Clarabel, QpMethod::Riccati] {
        for n in [2usize, 10] {
            let p = problem(n, 0.5, 0.1);
            let (a, _) = solve_to(1e-12, solver, n, 1e-3, &terminal_q(), &p);
            let (b, _) = solve_to(1e-12, solver, n, 1e-3, &quadratic, &p);
            let gap = force_gap(&a, &b, n - 1);
            assert!(gap < 1e-6, "{solver:?} N = {n}: forces differ by {gap:e} N");
            for (xa, xb) in a.states.iter().zip(&b.states) {
                assert!((xa - xb).amax() < 1e-8, "{solver:?} N = {n}: states differ");
            }
        }
    }
}

/// With state–force couplings in the terminal, Riccati (its cross term `xᵀ S u`) and
/// Clarabel (the coupled entries of the sparse `P`) still solve the same QP. (Solved to
/// 1e-11: at 1e-12 Riccati stalls on the hardest case, N = 30 at 1.5 m/s.)
#[test]
fn riccati_and_clarabel_agree_on_a_coupled_quadratic_terminal() {
    let terminal = coupled_quadratic();
    for n in [1usize, 2, 5, 10, 30] {
        for (vx, roll) in [(0.0, 0.0), (0.5, 0.1), (1.5, -0.25)] {
            let p = problem(n, vx, roll);
            let (a, _) = solve_to(1e-11, QpMethod::Clarabel, n, 1e-3, &terminal, &p);
            let (b, fallbacks) = solve_to(1e-11, QpMethod::Riccati, n, 1e-3, &terminal, &p);
            let what = format!("N = {n}, vx = {vx}, roll = {roll}");
            assert_eq!(fallbacks, 0, "{what}: Riccati did not solve");
            let gap = force_gap(&a, &b, n - 1);
            assert!(gap < 1e-6, "{what}: forces differ by {gap:e} N");
            for (xa, xb) in a.states.iter().zip(&b.states) {
                let dx = (xa - xb).amax();
                assert!(dx < 1e-6, "{what}: states differ by {dx:e}");
            }
            // The coupling acts: the plan differs from the diagonal Q-function's.
            let (c, _) = solve_to(1e-12, QpMethod::Riccati, n, 1e-3, &terminal_q(), &p);
            assert!((b.states[n - 1] - c.states[n - 1]).amax() > 1e-6, "{what}");
        }
    }
}

#[test]
fn a_terminal_that_is_not_convex_is_refused() {
    let mut m = SMatrix::<f64, NZ, NZ>::identity();
    m[(3, 3)] = -2.0;
    let p = problem(5, 0.5, 0.0);
    let settings = MpcSettings {
        // Both solvers solve the exact QP (Clarabel has no barrier).
        qp_barrier: Some(0.0),
        horizon: 5,
        ..MpcSettings::default()
    };
    let mut mpc = Mpc::new(a1_params(), settings).unwrap();
    mpc.set_terminal(Terminal::Quadratic {
        m,
        g: SVector::zeros(),
    });
    let e = mpc
        .solve(&MpcInput {
            x0: &p.0,
            x_des: &p.1,
            levers: &p.2,
            contacts: &p.3,
        })
        .err()
        .unwrap()
        .to_string();
    assert_eq!(
        e,
        "terminal quadratic M is not symmetric positive semi-definite (largest asymmetry 0e0, smallest eigenvalue -2e0)"
    );
}
