//! Long horizons (issue 23): the MPC's plan stays sound however far it looks. On the
//! planner alone, standing with the CoM 1.2 cm off the feet's centre (the A1's offset), a
//! 2 s horizon plans a level body; in MuJoCo, the trot at N = 30 and 40 completes at 0.5
//! and 1.0 m/s, and on the rigid-body plant `stand` holds at N = 40.

use crate::common;

use common::run::{assert_completed, run_scenario};
use common::*;
use quadlab::control::mpc::{Mpc, MpcInput, MpcSettings, QpMethod};
use quadlab::model::srb::{self, leg_force, NLEGS};

#[test]
fn a_two_second_horizon_plans_a_level_stand_with_an_off_centre_com() {
    let n = 60; // 1.8 s at δ = 0.03 s
    for solver in [QpMethod::Riccati, QpMethod::Clarabel] {
        let mut mpc = Mpc::new(
            a1_params(),
            MpcSettings {
                horizon: n,
                solver,
                // The exact QP: a barrier biases the plan by O(τ) (it pushes slightly harder
                // than the weight, away from the friction rows).
                qp_barrier: Some(0.0),
                ..MpcSettings::default()
            },
        )
        .unwrap();
        let x = stand_state();
        let mut feet = stand_feet();
        for f in feet.iter_mut() {
            f.x += 0.012;
            f.y -= 0.0015;
        }
        let lv = vec![levers(&x, &feet); n];
        let out = mpc
            .solve(&MpcInput {
                x0: &x,
                x_des: &vec![x; n],
                levers: &lv,
                contacts: &vec![[true; NLEGS]; n],
            })
            .unwrap();
        for (i, s) in out.states.iter().enumerate() {
            let tilt = srb::block(s, srb::THETA).amax();
            let omega = srb::block(s, srb::OMEGA).amax();
            assert!(
                tilt < 1e-4 && omega < 1e-3 && (s[2] - x[2]).abs() < 1e-4,
                "{solver:?} step {i}: Θ {tilt:.2e} rad, ω {omega:.2e} rad/s, z {:.4} m",
                s[2]
            );
        }
        // The first step's forces balance the weight and its moment about the CoM.
        let u = &out.forces[0];
        let total: f64 = (0..NLEGS).map(|l| leg_force(u, l).z).sum();
        let weight = a1_params().mass * a1_params().gravity;
        assert!(
            (total - weight).abs() < 1e-3 * weight,
            "{solver:?}: Σ fz {total}"
        );
        let torque: nalgebra::Vector3<f64> =
            (0..NLEGS).map(|l| lv[0][l].cross(&leg_force(u, l))).sum();
        assert!(torque.amax() < 1e-2, "{solver:?}: moment {torque}");
    }
}

fn trot(speed: f64, horizon: usize) {
    let what = format!("trot at {speed} m/s, N = {horizon}");
    let cmd = format!("commands=[{{t = 0.0}}, {{t = 1.0, vx = {speed}}}]");
    let n = format!("controller.horizon={horizon}");
    let (_, summary, _) = run_scenario("trot", &[&cmd, &n]);
    assert_completed(&summary, &what);
    assert_eq!(summary.solver_fallbacks, 0, "{what}");
    assert!(
        (summary.mean_forward_speed_mps - speed).abs() < 0.15 * speed,
        "{what}: {:.3} m/s",
        summary.mean_forward_speed_mps
    );
    assert!(
        summary.mean_yaw_rate_rps.abs() < 0.02,
        "{what}: turns at {:.3} rad/s",
        summary.mean_yaw_rate_rps
    );
}

#[test]
fn the_trot_at_n_30_and_40_completes_at_half_a_metre_per_second() {
    trot(0.5, 30);
    trot(0.5, 40);
}

#[test]
fn the_trot_at_n_30_and_40_completes_at_one_metre_per_second() {
    trot(1.0, 30);
    trot(1.0, 40);
}

#[test]
fn standing_at_n_40_holds_on_the_rigid_body_plant() {
    let (_, summary, _) = run_scenario(
        "stand",
        &[
            "controller.horizon=40",
            "plant.kind=rigid_body",
            "duration=3.0",
        ],
    );
    assert_completed(&summary, "stand at N = 40");
    assert_eq!(summary.solver_fallbacks, 0);
    assert!(
        summary.rms_roll_deg < 0.05 && summary.rms_pitch_deg < 0.05,
        "{summary:?}"
    );
}
