//! The MPC force planner on its own (no plant): forces at rest, reaction to a roll error,
//! constraint satisfaction, SQP convergence and the documented failure outcomes.

use crate::common;

use common::*;
use nalgebra::Vector3;
use quadlab::control::mpc::{
    rollout, FrictionModel, Mpc, MpcError, MpcInput, MpcSettings, Outcome,
};
use quadlab::control::qp::QpStatus;
use quadlab::model::srb::{self, leg_force, State, THETA};

fn settings(n: usize) -> MpcSettings {
    MpcSettings {
        horizon: n,
        ..MpcSettings::default()
    }
}

#[test]
fn standing_on_the_reference_gives_a_quarter_of_the_weight_per_foot() {
    for friction in [FrictionModel::Pyramid, FrictionModel::Cone] {
        let mut mpc = Mpc::new(
            a1_params(),
            MpcSettings {
                friction,
                // The exact QP (a barrier lifts the plan by O(τ)).
                qp_barrier: Some(0.0),
                ..settings(10)
            },
        )
        .unwrap();
        let x = stand_state();
        let x_des = vec![x; 10];
        let levers = vec![levers(&x, &stand_feet()); 10];
        let contacts = vec![[true; 4]; 10];
        let out = mpc
            .solve(&MpcInput {
                x0: &x,
                x_des: &x_des,
                levers: &levers,
                contacts: &contacts,
            })
            .unwrap();
        assert_eq!(out.outcome, Outcome::Optimal);
        let quarter = a1_params().mass * 9.81 / 4.0;
        for leg in 0..4 {
            let f = leg_force(&out.forces[0], leg);
            assert!(
                (f.z - quarter).abs() < 0.01 * quarter,
                "{friction:?} leg {leg}: fz {}",
                f.z
            );
            assert!(
                f.x.abs() < 0.01 * quarter && f.y.abs() < 0.01 * quarter,
                "leg {leg}: {f}"
            );
        }
        // The predicted states stay on the reference.
        for s in &out.states {
            assert!((s - x).norm() < 1e-3);
        }
    }
}

#[test]
fn a_roll_error_is_corrected_with_more_force_on_the_low_side() {
    let mut mpc = Mpc::new(a1_params(), settings(10)).unwrap();
    let x_des = stand_state();
    let mut x = x_des;
    x[THETA] = 10f64.to_radians(); // left side up
    let levers = vec![levers(&x, &stand_feet()); 10];
    let out = mpc
        .solve(&MpcInput {
            x0: &x,
            x_des: &vec![x_des; 10],
            levers: &levers,
            contacts: &[[true; 4]; 10],
        })
        .unwrap();
    assert_eq!(out.outcome, Outcome::Optimal);
    let rolls: Vec<f64> = out.states.iter().map(|s| s[THETA]).collect();
    assert!(
        rolls[9] < 0.5 * rolls[0].max(x[THETA]),
        "roll over the horizon {rolls:?}"
    );
    assert!(rolls[9] < x[THETA]);
    let f = |leg| leg_force(&out.forces[0], leg).z;
    // A negative torque about x: more on the right feet (FR = 0, RR = 2, y < 0).
    assert!(
        f(0) > f(1) + 5.0 && f(2) > f(3) + 5.0,
        "FR {} FL {} RR {} RL {}",
        f(0),
        f(1),
        f(2),
        f(3)
    );
}

fn check_constraints(forces: &[srb::Forces], contacts: &[[bool; 4]], s: &MpcSettings) {
    for (i, u) in forces.iter().enumerate() {
        for leg in 0..4 {
            let f = leg_force(u, leg);
            if !contacts[i][leg] {
                assert_eq!(f, Vector3::zeros(), "swing foot {leg} at step {i}");
                continue;
            }
            assert!(
                f.z >= -1e-6 && f.z <= s.f_max + 1e-6,
                "fz {} at step {i}",
                f.z
            );
            match s.friction {
                FrictionModel::Pyramid => {
                    assert!(
                        f.x.abs() <= s.mu * f.z + 1e-6 && f.y.abs() <= s.mu * f.z + 1e-6,
                        "{f}"
                    );
                }
                FrictionModel::Cone => assert!(f.xy().norm() <= s.mu * f.z + 1e-6, "{f}"),
            }
        }
    }
}

/// A trot of 12 steps (δ = 0.03 s) from the stand towards references that make the
/// constraints bind: a fast forward and sideways acceleration and a yaw.
fn demanding_trot() -> (State, Vec<State>, Vec<[bool; 4]>, Vec<srb::Levers>) {
    let x = stand_state();
    let x_des = (1..=12)
        .map(|i| {
            let t = i as f64 * 0.03;
            srb::state(
                Vector3::new(2.0 * t, -1.5 * t, HEIGHT),
                Vector3::new(0.0, 0.0, 0.5 * t),
                Vector3::new(2.0, -1.5, 0.0),
                Vector3::new(0.0, 0.0, 0.5),
            )
        })
        .collect();
    let levers = vec![levers(&x, &stand_feet()); 12];
    (x, x_des, trot_schedule(12, 5), levers)
}

#[test]
fn forces_respect_friction_bounds_and_the_contact_schedule() {
    for friction in [FrictionModel::Pyramid, FrictionModel::Cone] {
        // With a low force limit too.
        let s = MpcSettings {
            friction,
            f_max: 70.0,
            ..settings(12)
        };
        let mut mpc = Mpc::new(a1_params(), s.clone()).unwrap();
        let (x, x_des, contacts, levers) = demanding_trot();
        let out = mpc
            .solve(&MpcInput {
                x0: &x,
                x_des: &x_des,
                levers: &levers,
                contacts: &contacts,
            })
            .unwrap();
        assert_eq!(out.outcome, Outcome::Optimal, "{friction:?}");
        check_constraints(&out.forces, &contacts, &s);
        // The friction limit binds somewhere (otherwise this test checks nothing).
        let binding = out.forces.iter().enumerate().any(|(i, u)| {
            (0..4).any(|leg| {
                contacts[i][leg] && leg_force(u, leg).xy().norm() > 0.9 * s.mu * leg_force(u, leg).z
            })
        });
        assert!(binding, "{friction:?}: no friction constraint is active");
    }
}

#[test]
fn more_sqp_iterations_converge_and_track_better_on_a_large_rotation() {
    let x_des = stand_state();
    let mut x = x_des;
    x[THETA] = 0.5; // ~29° roll
    x[THETA + 1] = -0.4;
    x[srb::OMEGA + 2] = 2.0;
    let n = 10;
    let lev = vec![levers(&x, &stand_feet()); n];
    let contacts = vec![[true; 4]; n];
    let refs = vec![x_des; n];
    let input = MpcInput {
        x0: &x,
        x_des: &refs,
        levers: &lev,
        contacts: &contacts,
    };
    let true_cost = |mpc: &Mpc, forces: &[srb::Forces]| {
        let states = rollout(mpc.model(), mpc.settings().delta, &x, &lev, forces);
        states
            .iter()
            .zip(forces)
            .map(|(s, u)| mpc.cost().eval(s, &x_des, u))
            .sum::<f64>()
    };
    let mut one = Mpc::new(a1_params(), settings(n)).unwrap();
    let out_one = one.solve(&input).unwrap();
    let mut many = Mpc::new(
        a1_params(),
        MpcSettings {
            sqp_iterations: 8,
            sqp_tolerance: 1e-6,
            ..settings(n)
        },
    )
    .unwrap();
    let out_many = many.solve(&input).unwrap();
    assert_eq!(out_many.outcome, Outcome::Optimal);
    let norms = &out_many.step_norms;
    assert!(norms.len() >= 3, "{norms:?}");
    for w in norms.windows(2) {
        assert!(w[1] < w[0], "step norms do not shrink: {norms:?}");
    }
    assert!(norms.last().unwrap() < &(1e-2 * norms[0]), "{norms:?}");
    let (c1, cn) = (
        true_cost(&one, &out_one.forces),
        true_cost(&many, &out_many.forces),
    );
    assert!(
        cn < c1,
        "nonlinear cost after 8 iterations {cn} vs 1 iteration {c1}"
    );
    // And the converged plan is consistent with the nonlinear model.
    let states = rollout(
        many.model(),
        many.settings().delta,
        &x,
        &lev,
        &out_many.forces,
    );
    let defect = states
        .iter()
        .zip(&out_many.states)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    assert!(defect < 1e-3, "dynamics defect {defect}");
}

#[test]
fn no_stance_foot_is_a_ballistic_outcome() {
    let mut mpc = Mpc::new(a1_params(), settings(5)).unwrap();
    let x = stand_state();
    let out = mpc
        .solve(&MpcInput {
            x0: &x,
            x_des: &vec![x; 5],
            levers: &vec![levers(&x, &stand_feet()); 5],
            contacts: &[[false; 4]; 5],
        })
        .unwrap();
    assert_eq!(out.outcome, Outcome::NoStance);
    assert!(out.forces.iter().all(|u| u.norm() == 0.0));
    // Free fall: v_z after 5 steps is −5 δ g.
    let vz = out.states[4][srb::V + 2];
    assert!((vz + 5.0 * 0.03 * 9.81).abs() < 1e-9, "vz {vz}");
    assert_eq!(mpc.fallbacks(), 0);
}

#[test]
fn non_finite_inputs_are_errors() {
    let mut mpc = Mpc::new(a1_params(), settings(5)).unwrap();
    let mut x = stand_state();
    x[4] = f64::NAN;
    let lev = vec![levers(&stand_state(), &stand_feet()); 5];
    let err = mpc
        .solve(&MpcInput {
            x0: &x,
            x_des: &vec![stand_state(); 5],
            levers: &lev,
            contacts: &[[true; 4]; 5],
        })
        .unwrap_err();
    assert_eq!(err.to_string(), "MPC input `x0` is not finite");
    let mut bad = vec![stand_state(); 5];
    bad[3][0] = f64::INFINITY;
    let err = mpc
        .solve(&MpcInput {
            x0: &stand_state(),
            x_des: &bad,
            levers: &lev,
            contacts: &[[true; 4]; 5],
        })
        .unwrap_err();
    assert_eq!(err.to_string(), "MPC input `x_des[3]` is not finite");
    let err = mpc
        .solve(&MpcInput {
            x0: &stand_state(),
            x_des: &bad[..4],
            levers: &lev,
            contacts: &[[true; 4]; 5],
        })
        .unwrap_err();
    assert!(matches!(
        err,
        MpcError::Horizon {
            what: "x_des",
            got: 4,
            horizon: 5
        }
    ));
}

#[test]
fn a_failed_solve_falls_back_and_is_counted() {
    // One interior-point iteration cannot converge: the status is MaxIterations.
    let mut mpc = Mpc::new(
        a1_params(),
        MpcSettings {
            qp_max_iterations: 1,
            ..settings(6)
        },
    )
    .unwrap();
    let x = stand_state();
    let mut x0 = x;
    x0[THETA] = 0.2;
    let contacts = trot_schedule(6, 3);
    let lev = vec![levers(&x, &stand_feet()); 6];
    let input = MpcInput {
        x0: &x0,
        x_des: &vec![x; 6],
        levers: &lev,
        contacts: &contacts,
    };
    let first = mpc.solve(&input).unwrap();
    assert_eq!(first.status, QpStatus::MaxIterations);
    assert_eq!(first.outcome, Outcome::FallbackStatic);
    let weight = a1_params().mass * 9.81;
    // Static: m g split between the two stance feet (FR, RL) of the first step.
    assert!((leg_force(&first.forces[0], 0).z - weight / 2.0).abs() < 1e-9);
    assert_eq!(leg_force(&first.forces[0], 1), Vector3::zeros());
    let second = mpc.solve(&input).unwrap();
    assert_eq!(second.outcome, Outcome::FallbackShifted);
    // Shifted: step i of the new plan is step i+1 of the old one.
    assert_eq!(second.forces[0], first.forces[1]);
    assert_eq!(mpc.fallbacks(), 2);
}

#[test]
fn bad_settings_name_the_field() {
    let err = Mpc::new(a1_params(), settings(0)).err().unwrap();
    assert_eq!(
        err.to_string(),
        "controller setting `horizon` = 0 is out of range (allowed: 1..=200)"
    );
    let err = Mpc::new(
        a1_params(),
        MpcSettings {
            gamma: 1.5,
            ..settings(4)
        },
    )
    .err()
    .unwrap();
    assert_eq!(
        err.to_string(),
        "controller setting `gamma` = 1.5 is out of range (allowed: (0, 1])"
    );
}

/// With a barrier weight the plan keeps every stance force strictly inside the pyramid and
/// the force bound (where the exact QP's lie on them), and the barrier needs the Riccati
/// solver; in closed loop a barrier trot completes without a single fallback.
#[test]
fn a_barrier_keeps_the_forces_off_the_constraints() {
    let (x, x_des, contacts, levers) = demanding_trot();
    let input = MpcInput {
        x0: &x,
        x_des: &x_des,
        levers: &levers,
        contacts: &contacts,
    };
    let margin = |barrier: f64| {
        let s = MpcSettings {
            f_max: 70.0,
            qp_barrier: Some(barrier),
            ..settings(12)
        };
        let mut mpc = Mpc::new(a1_params(), s.clone()).unwrap();
        let out = mpc.solve(&input).unwrap();
        assert_eq!(out.outcome, Outcome::Optimal, "τ = {barrier}");
        assert_eq!(mpc.riccati_fallbacks(), 0, "τ = {barrier}");
        check_constraints(&out.forces, &contacts, &s);
        let mut smallest = f64::INFINITY;
        for (i, u) in out.forces.iter().enumerate() {
            for leg in (0..4).filter(|&leg| contacts[i][leg]) {
                let f = leg_force(u, leg);
                for slack in [
                    s.mu * f.z - f.x.abs(),
                    s.mu * f.z - f.y.abs(),
                    s.f_max - f.z,
                ] {
                    smallest = smallest.min(slack);
                }
            }
        }
        smallest
    };
    let exact = margin(0.0);
    let barrier = margin(0.01);
    assert!(
        exact < 1e-3,
        "the exact plan has a constraint active: {exact}"
    );
    assert!(
        barrier > 1e-3,
        "the barrier plan keeps off every constraint: {barrier}"
    );

    let err = Mpc::new(
        a1_params(),
        MpcSettings {
            friction: FrictionModel::Cone,
            qp_barrier: Some(0.01),
            ..settings(4)
        },
    )
    .err()
    .unwrap();
    assert_eq!(
        err.to_string(),
        "controller setting `qp_barrier` = 0.01 is out of range (allowed: 0 unless the Riccati solver plans (friction = \"pyramid\", solver \"auto\" or \"riccati\"))"
    );

    let (_, summary, _) = crate::common::run::run_scenario(
        "trot_randomized",
        &["duration=5.0", "controller.qp_barrier=0.01"],
    );
    crate::common::run::assert_completed(&summary, "barrier trot");
    assert_eq!(summary.riccati_fallbacks, 0);
    assert!(
        summary.qp_iterations_mean < 5.0,
        "{}",
        summary.qp_iterations_mean
    );
}

/// The default barrier is `5e-4 · N` where the Riccati solver plans and 0 (the exact QP)
/// where Clarabel does; an explicit `qp_barrier` wins.
#[test]
fn the_default_barrier_scales_with_the_horizon() {
    assert!((settings(10).barrier() - 5e-3).abs() < 1e-15);
    assert!((settings(2).barrier() - 1e-3).abs() < 1e-15);
    let cone = MpcSettings {
        friction: FrictionModel::Cone,
        ..settings(10)
    };
    assert_eq!(cone.barrier(), 0.0);
    let exact = MpcSettings {
        qp_barrier: Some(0.0),
        ..settings(10)
    };
    assert_eq!(exact.barrier(), 0.0);
}
