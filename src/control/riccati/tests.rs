//! The solver against closed-form answers and the Clarabel formulation.

use super::*;
use crate::model::legs;

/// One stage, one foot, `x = u` (A unused, B picks the foot's force): the QP is
/// `min ½‖u − t‖²` over the pyramid, whose answer is known in closed form.
fn one_foot(target: [f64; 3]) -> Stage {
    let mut st = Stage::default();
    st.stance[0] = true;
    for k in 0..3 {
        st.b[(k, k)] = 1.0;
        st.q[(k, k)] = 1.0;
        st.q_lin[k] = -target[k];
    }
    st.r = MatUU::identity() * 1e-9;
    for k in 3..NU {
        st.r[(k, k)] = 1.0;
    }
    st
}

fn settings() -> RiccatiSettings {
    RiccatiSettings {
        mu: 0.5,
        f_max: 100.0,
        max_iterations: 50,
        tolerance: 1e-9,
        barrier: 0.0,
    }
}

fn solve(target: [f64; 3]) -> (RiccatiOutcome, Forces) {
    let mut solver = RiccatiSolver::default();
    let stages = [one_foot(target)];
    let out = solver.solve(&stages, &[Forces::zeros()], &settings());
    (out, solver.forces()[0])
}

#[test]
fn an_interior_target_is_reached() {
    let (out, u) = solve([3.0, -2.0, 40.0]);
    assert_eq!(out.status, RiccatiStatus::Solved);
    assert!(
        (u[0] - 3.0).abs() < 1e-6 && (u[1] + 2.0).abs() < 1e-6,
        "{u:?}"
    );
    assert!((u[2] - 40.0).abs() < 1e-6, "{u:?}");
    assert!(
        u.rows(3, 9).iter().all(|v| *v == 0.0),
        "swing feet stay zero"
    );
}

#[test]
fn the_pyramid_and_the_bound_are_active_where_they_should_be() {
    // Tangential target beyond μ f_z: project (fx, fz) onto fx = μ fz (fy = 0).
    // minimise (fx − 30)² + (fz − 20)² on fx = 0.5 fz: fz = (0.5·30 + 20) / 1.25 = 28.
    let (out, u) = solve([30.0, 0.0, 20.0]);
    assert_eq!(out.status, RiccatiStatus::Solved);
    assert!(
        (u[2] - 28.0).abs() < 1e-5 && (u[0] - 14.0).abs() < 1e-5,
        "{u:?}"
    );
    // Normal target above f_max: clamped.
    let (_, u) = solve([0.0, 0.0, 250.0]);
    assert!((u[2] - 100.0).abs() < 1e-5, "{u:?}");
    // Pulling target: f_z = 0 and no tangential force.
    let (_, u) = solve([5.0, 0.0, -10.0]);
    assert!(u[2].abs() < 1e-5 && u[0].abs() < 1e-5, "{u:?}");
}

/// With a barrier weight τ the solve ends on the central path: the forces minimise
/// `½‖u − t‖² − τ Σ log(d − D u)` (stationary to the 10 % centring band), strictly inside
/// the pyramid, and approach the QP's answer as τ → 0.
#[test]
fn a_barrier_keeps_the_forces_inside_and_vanishes_with_its_weight() {
    let target = [30.0, 0.0, 20.0];
    let stages = [one_foot(target)];
    let (mu, f_max) = (0.5, 100.0);
    let rows: [[f64; 3]; 5] = [
        [1.0, 0.0, -mu],
        [-1.0, 0.0, -mu],
        [0.0, 1.0, -mu],
        [0.0, -1.0, -mu],
        [0.0, 0.0, 1.0],
    ];
    let d = [0.0, 0.0, 0.0, 0.0, f_max];
    for (tau, close) in [(0.5, 3.0), (1e-2, 0.1), (1e-6, 1e-4)] {
        let mut solver = RiccatiSolver::default();
        let settings = RiccatiSettings {
            barrier: tau,
            ..settings()
        };
        let out = solver.solve(&stages, &[Forces::zeros()], &settings);
        assert_eq!(out.status, RiccatiStatus::Solved, "τ = {tau}");
        let u = solver.forces()[0];
        let slack: Vec<f64> = (0..5)
            .map(|j| d[j] - (0..3).map(|k| rows[j][k] * u[k]).sum::<f64>())
            .collect();
        assert!(slack.iter().all(|s| *s > 0.0), "τ = {tau}: {slack:?}");
        // The barrier's stationarity: u − t + Σ Dⱼᵀ τ / sⱼ = 0 up to the centring band.
        let (mut g, mut scale) = ([0.0; 3], 0.0);
        for j in 0..5 {
            let w = tau / slack[j];
            for k in 0..3 {
                g[k] += rows[j][k] * w;
            }
            scale += w * (1.0 + mu);
        }
        let g: Vec<f64> = (0..3).map(|k| u[k] - target[k] + g[k]).collect();
        let norm = g.iter().map(|v| v * v).sum::<f64>().sqrt();
        assert!(
            norm <= 0.15 * scale + 1e-9,
            "τ = {tau}: gradient {g:?}, scale {scale}"
        );
        // The QP's answer is (14, 0, 28).
        let off = ((u[0] - 14.0).powi(2) + u[1].powi(2) + (u[2] - 28.0).powi(2)).sqrt();
        assert!(
            off < close,
            "τ = {tau}: {u:?} is {off} from the QP's answer"
        );
        if tau >= 1e-2 {
            assert!(off > 1e-3, "τ = {tau}: the barrier moved nothing");
        }
    }
}

/// Two diagonal stance feet under one body: the stage's state is the net force and moment
/// (`B` sums the forces and their moments), weighted 1 about the weight `(0, 0, 120)` N and
/// no moment, and the forces 1e-6 (the MPC's). Squeezing the feet together along the line
/// between them changes neither, so only the 1e-6 weight and the constraints fix it.
fn two_feet() -> Stage {
    let mut st = Stage::default();
    st.stance[0] = true;
    st.stance[3] = true;
    let feet = [(0, [0.2, 0.1, -0.3]), (3, [-0.2, -0.1, -0.3])];
    for (leg, r) in feet {
        let o = legs::start(leg);
        for k in 0..3 {
            st.b[(k, o + k)] = 1.0;
        }
        // The moment r × f as rows 3..6.
        st.b[(3, o + 1)] = -r[2];
        st.b[(3, o + 2)] = r[1];
        st.b[(4, o)] = r[2];
        st.b[(4, o + 2)] = -r[0];
        st.b[(5, o)] = -r[1];
        st.b[(5, o + 1)] = r[0];
    }
    for k in 0..6 {
        st.q[(k, k)] = 1.0;
    }
    st.q_lin[2] = -120.0;
    st.r = MatUU::identity() * 1e-6;
    st
}

/// The component of the two feet's forces along the squeeze `f₀ = −f₃ ∥ r₀ − r₃`.
fn squeeze(u: &Forces) -> f64 {
    let axis = [0.4, 0.2, 0.0];
    let norm = (0.16f64 + 0.04).sqrt();
    (0..3).map(|k| (u[k] - u[9 + k]) * axis[k]).sum::<f64>() / (2.0 * norm)
}

/// Without a barrier the answer is not unique to the tolerance: from a start that squeezes
/// the feet the two solves end almost 5 N of squeeze apart (measured: −4.84 from zero, 0.08 from
/// the squeeze). With the barrier τ = 5e-3 both end within 0.2 N of no squeeze.
#[test]
fn without_a_barrier_the_start_picks_the_free_internal_force() {
    let stages = [two_feet()];
    let mut squeezed = Forces::zeros();
    for k in 0..3 {
        squeezed[k] = [12.0, 6.0, 60.0][k];
        squeezed[9 + k] = [-12.0, -6.0, 60.0][k];
    }
    let settings = |barrier: f64| RiccatiSettings {
        mu: 0.3,
        f_max: 150.0,
        tolerance: 1e-6,
        barrier,
        ..settings()
    };
    let ends = |barrier: f64| {
        [Forces::zeros(), squeezed].map(|start| {
            let mut solver = RiccatiSolver::default();
            let out = solver.solve(&stages, &[start], &settings(barrier));
            assert_eq!(out.status, RiccatiStatus::Solved, "τ = {barrier}");
            squeeze(&solver.forces()[0])
        })
    };
    let exact = ends(0.0);
    let barrier = ends(5e-3);
    let (gap_exact, gap_barrier) = ((exact[0] - exact[1]).abs(), (barrier[0] - barrier[1]).abs());
    assert!(gap_exact > 1.0, "exact: {exact:?}");
    assert!(
        gap_barrier < 0.5 && gap_barrier < 0.1 * gap_exact,
        "barrier: {barrier:?}, exact: {exact:?}"
    );
    // The barrier's point is the symmetric one: no squeeze.
    assert!(barrier.iter().all(|v| v.abs() < 0.5), "{barrier:?}");
}
