//! Closed loop on the rigid-body plant: the MPC recovers a standing robot from a 10° roll
//! and from a 0.5 m/s lateral velocity kick within 1.5 s, for N = 5 and N = 10.

use crate::common;

use common::*;
use quadlab::control::mpc::{Mpc, MpcInput, MpcSettings, Outcome};
use quadlab::model::srb::{State, THETA, V};
use quadlab::plant::rigid_body::RigidBodyPlant;

/// Runs the MPC against the plant for `duration` s, holding the stand reference; returns
/// the state trajectory sampled at every MPC tick.
fn run(horizon: usize, x0: State, duration: f64) -> Vec<State> {
    run_with(
        MpcSettings {
            horizon,
            ..MpcSettings::default()
        },
        x0,
        duration,
    )
}

fn run_with(settings: MpcSettings, x0: State, duration: f64) -> Vec<State> {
    let horizon = settings.horizon;
    let delta = settings.delta;
    let mut mpc = Mpc::new(a1_params(), settings).unwrap();
    let dt = 0.002;
    let mut plant = RigidBodyPlant::new(a1_params(), x0, stand_feet(), dt, 0.8).unwrap();
    let x_des = vec![stand_state(); horizon];
    let contacts = vec![[true; 4]; horizon];
    let substeps = (delta / dt).round() as usize;
    let mut trajectory = Vec::new();
    let ticks = (duration / delta).round() as usize;
    for _ in 0..ticks {
        let x = *plant.srb_state();
        trajectory.push(x);
        let lev = vec![levers(&x, &stand_feet()); horizon];
        let out = mpc
            .solve(&MpcInput {
                x0: &x,
                x_des: &x_des,
                levers: &lev,
                contacts: &contacts,
            })
            .unwrap();
        assert_eq!(out.outcome, Outcome::Optimal);
        for _ in 0..substeps {
            plant
                .step_forces(&out.forces[0], &[true; 4], &stand_feet())
                .unwrap();
        }
    }
    trajectory.push(*plant.srb_state());
    trajectory
}

#[test]
fn recovers_from_a_ten_degree_roll() {
    for n in [5, 10] {
        let mut x0 = stand_state();
        x0[THETA] = 10f64.to_radians();
        let traj = run(n, x0, 1.5);
        let end = traj.last().unwrap();
        assert!(
            end[THETA].abs().to_degrees() < 1.0,
            "N = {n}: roll {}° after 1.5 s",
            end[THETA].to_degrees()
        );
        assert!(
            end[THETA + 1].abs().to_degrees() < 1.0,
            "N = {n}: pitch {}°",
            end[THETA + 1].to_degrees()
        );
        assert!((end[2] - HEIGHT).abs() < 0.01, "N = {n}: height {}", end[2]);
    }
}

#[test]
fn recovers_from_a_lateral_velocity_kick() {
    for n in [5, 10] {
        let mut x0 = stand_state();
        x0[V + 1] = 0.5;
        let traj = run(n, x0, 1.5);
        let end = traj.last().unwrap();
        assert!(
            end[V + 1].abs() < 0.05,
            "N = {n}: v_y {} m/s after 1.5 s",
            end[V + 1]
        );
        let peak = traj.iter().map(|x| x[1].abs()).fold(0.0, f64::max);
        assert!(peak > 0.01, "the kick moved the body ({peak} m)");
        let roll = traj.iter().map(|x| x[THETA].abs()).fold(0.0, f64::max);
        assert!(
            roll.to_degrees() < 10.0,
            "N = {n}: roll peaked at {}°",
            roll.to_degrees()
        );
    }
}
