//! The solver against closed-form answers and the Clarabel formulation.

use super::*;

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
