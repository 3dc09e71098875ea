//! The RQL actor: with zero critic weights and horizon N it is the MPC with N − 1 steps;
//! with weights it is still a convex QP with the same constraints.

use crate::common;

use common::*;
use nalgebra::Vector3;
use quadlab::control::critic::{CriticSettings, NZ};
use quadlab::control::mpc::{Mpc, MpcInput, MpcOutput, MpcSettings, Outcome};
use quadlab::control::rql::Rql;
use quadlab::control::ForcePlanner;
use quadlab::model::srb::{self, leg_force, Levers, State, THETA};

fn input_data(n: usize) -> (State, Vec<State>, Vec<srb::Levers>, Vec<[bool; 4]>) {
    let mut x = stand_state();
    x[THETA] = 0.08;
    x[srb::V] = 0.2;
    let x_des: Vec<State> = (1..=n)
        .map(|i| {
            srb::state(
                Vector3::new(0.3 * 0.03 * i as f64, 0.0, HEIGHT),
                Vector3::zeros(),
                Vector3::new(0.3, 0.0, 0.0),
                Vector3::zeros(),
            )
        })
        .collect();
    let levers = vec![levers(&x, &stand_feet()); n];
    (x, x_des, levers, trot_schedule(n, 5))
}

// With P_u = 1e-6 the objective is flat in the forces, so they are only determined to the
// QP tolerance; a tight tolerance makes the comparison exact to 1e-3 N.
/// One RQL tick on the whole horizon.
fn plan(
    rql: &mut Rql,
    x0: &State,
    x_des: &[State],
    levers: &[Levers],
    contacts: &[[bool; 4]],
) -> MpcOutput {
    let mut out = MpcOutput::default();
    let input = MpcInput {
        x0,
        x_des,
        levers,
        contacts,
    };
    rql.plan(&input, &mut out).unwrap();
    out
}

#[test]
fn zero_weights_make_rql_the_mpc_one_step_shorter() {
    for n in [2usize, 4, 8] {
        let critic = CriticSettings {
            floor_at_running_cost: false,
            ..CriticSettings::default()
        };
        let mut rql = Rql::new(
            a1_params(),
            MpcSettings {
                horizon: n,
                qp_tolerance: 1e-10,
                qp_max_iterations: 200,
                // One τ for both (the default scales with the horizon): the exact QP.
                qp_barrier: Some(0.0),
                ..MpcSettings::default()
            },
            critic,
        )
        .unwrap();
        rql.set_weights([0.0; NZ]);
        let mut mpc = Mpc::new(
            a1_params(),
            MpcSettings {
                horizon: n - 1,
                qp_tolerance: 1e-10,
                qp_max_iterations: 200,
                // One τ for both (the default scales with the horizon): the exact QP.
                qp_barrier: Some(0.0),
                ..MpcSettings::default()
            },
        )
        .unwrap();
        let (x, x_des, lev, contacts) = input_data(n);
        let a = plan(&mut rql, &x, &x_des, &lev, &contacts);
        let b = mpc
            .solve(&MpcInput {
                x0: &x,
                x_des: &x_des[..n - 1],
                levers: &lev[..n - 1],
                contacts: &contacts[..n - 1],
            })
            .unwrap();
        assert_eq!(a.outcome, Outcome::Optimal);
        assert_eq!(b.outcome, Outcome::Optimal);
        let diff = (a.forces[0] - b.forces[0]).abs().max();
        assert!(
            diff < 1e-3,
            "N = {n}: first forces differ by {diff} N\n{}\n{}",
            a.forces[0],
            b.forces[0]
        );
        // Non-trivial forces (not both zero).
        assert!(b.forces[0].norm() > 50.0);
    }
}

#[test]
fn a_terminal_q_changes_the_plan_and_keeps_the_constraints() {
    let n = 3;
    let (x, x_des, lev, contacts) = input_data(n);
    let mut rql = Rql::new(
        a1_params(),
        MpcSettings {
            horizon: n,
            ..MpcSettings::default()
        },
        CriticSettings::default(),
    )
    .unwrap();
    let mut heavy = [0.0; NZ];
    heavy[THETA] = 1e4; // a strong terminal penalty on roll
    rql.set_weights(heavy);
    let a = plan(&mut rql, &x, &x_des, &lev, &contacts);
    let mut mpc = Mpc::new(
        a1_params(),
        MpcSettings {
            horizon: n,
            ..MpcSettings::default()
        },
    )
    .unwrap();
    let b = mpc
        .solve(&MpcInput {
            x0: &x,
            x_des: &x_des,
            levers: &lev,
            contacts: &contacts,
        })
        .unwrap();
    // The terminal roll is pulled toward zero harder than with the running cost alone.
    assert!(
        a.states[n - 1][THETA].abs() < b.states[n - 1][THETA].abs(),
        "{} vs {}",
        a.states[n - 1][THETA],
        b.states[n - 1][THETA]
    );
    for (i, u) in a.forces.iter().enumerate() {
        for leg in 0..4 {
            let f = leg_force(u, leg);
            if !contacts[i][leg] {
                assert_eq!(f, Vector3::zeros());
            } else {
                assert!(
                    f.x.abs() <= 0.3 * f.z + 1e-6
                        && f.y.abs() <= 0.3 * f.z + 1e-6
                        && f.z <= 150.0 + 1e-6
                );
            }
        }
    }
}
