//! The `full` and `mlp` critics: their derivatives against finite differences, TD learning
//! of a known coupled Q-function, the actor's local model, and closed-loop runs with
//! save/load and determinism.

use nalgebra::{SMatrix, SVector};
use quadlab::control::critic::{CriticModel, CriticSettings, Factored, NZ};
use quadlab::control::mpc::TerminalModel;

use crate::common;
use common::run::{assert_completed, run_scenario};

/// A deterministic pseudo-random number in [-1, 1].
fn noise(seed: &mut u64) -> f64 {
    *seed ^= *seed << 13;
    *seed ^= *seed >> 7;
    *seed ^= *seed << 17;
    (*seed as f64 / u64::MAX as f64) * 2.0 - 1.0
}

/// Running-cost-like weights spanning 1e-2 … 5e2 (so `S` is not the identity).
fn running() -> [f64; NZ] {
    std::array::from_fn(|k| 10f64.powf(-2.0 + 4.7 * k as f64 / (NZ - 1) as f64))
}

/// A critic of `model` whose parameters are all perturbed away from their (partly zero)
/// start, so every path through `L` and `h` carries a gradient.
fn perturbed(model: CriticModel) -> Factored {
    let settings = CriticSettings {
        model,
        hidden: vec![12, 8, 5],
        ..CriticSettings::default()
    };
    let mut c = Factored::new(settings, running().map(|w| 3.0 * w), running(), 5);
    perturb(&mut c, 0.3, 99);
    c
}

/// Adds `amplitude` × noise in [-1, 1] to every parameter.
fn perturb(c: &mut Factored, amplitude: f64, mut seed: u64) {
    let theta: Vec<f64> = c
        .parameters()
        .iter()
        .map(|p| p + amplitude * noise(&mut seed))
        .collect();
    c.set_parameters(&theta);
}

/// A point `z` at the scale of each entry (`ẑ = S z` is O(1)).
fn point(seed: &mut u64) -> [f64; NZ] {
    let r = running();
    std::array::from_fn(|k| noise(seed) / r[k].sqrt())
}

#[test]
fn parameter_gradients_match_finite_differences() {
    for model in [CriticModel::Full, CriticModel::Mlp] {
        let mut c = perturbed(model);
        let mut seed = 7;
        for _ in 0..3 {
            let z = point(&mut seed);
            let grad = c.parameter_gradient(&z);
            let theta = c.parameters().to_vec();
            let mut worst: f64 = 0.0;
            for i in 0..theta.len() {
                let h = 1e-6 * theta[i].abs().max(1.0);
                let mut t = theta.clone();
                t[i] = theta[i] + h;
                c.set_parameters(&t);
                let plus = c.q(&z);
                t[i] = theta[i] - h;
                c.set_parameters(&t);
                let minus = c.q(&z);
                let fd = (plus - minus) / (2.0 * h);
                worst = worst.max((fd - grad[i]).abs() / grad[i].abs().max(1.0));
            }
            c.set_parameters(&theta);
            assert!(
                worst < 1e-6,
                "{model:?}: largest relative |FD − analytic| = {worst:e} over {} parameters",
                theta.len()
            );
        }
    }
}

/// `∇_z (zᵀ M z + gᵀ z)` at `z̄` is `2 M z̄ + g`.
fn model_gradient(c: &mut Factored, z: &[f64; NZ]) -> SVector<f64, NZ> {
    let (mut m, mut g) = (SMatrix::<f64, NZ, NZ>::zeros(), SVector::<f64, NZ>::zeros());
    let zb = SVector::<f64, NZ>::from_column_slice(z);
    c.local_model(&zb, &mut m, &mut g);
    2.0 * m * zb + g
}

#[test]
fn the_local_model_has_the_critics_value_gradient_and_is_convex() {
    for model in [CriticModel::Full, CriticModel::Mlp] {
        let mut c = perturbed(model);
        let mut seed = 21;
        for _ in 0..3 {
            let z = point(&mut seed);
            let grad = model_gradient(&mut c, &z);
            for k in 0..NZ {
                let h = 1e-6 / running()[k].sqrt();
                let (mut plus, mut minus) = (z, z);
                plus[k] += h;
                minus[k] -= h;
                let fd = (c.q(&plus) - c.q(&minus)) / (2.0 * h);
                assert!(
                    (fd - grad[k]).abs() <= 1e-6 * fd.abs().max(1.0),
                    "{model:?} ∂Q/∂z{k}: FD {fd} vs local model {}",
                    grad[k]
                );
            }
            let (mut m, mut g) = (SMatrix::<f64, NZ, NZ>::zeros(), SVector::<f64, NZ>::zeros());
            c.local_model(&SVector::from_column_slice(&z), &mut m, &mut g);
            let smallest = m.symmetric_eigenvalues().min();
            assert!(
                smallest >= -1e-9 * m.amax(),
                "{model:?}: λ_min(M) = {smallest}"
            );
            if model == CriticModel::Full {
                // The quadratic is its own model: Q(z) = zᵀ M z exactly, with g = 0.
                let zb = SVector::<f64, NZ>::from_column_slice(&z);
                let q = zb.dot(&(m * zb)) + g.dot(&zb);
                assert!((q - c.q(&z)).abs() <= 1e-9 * q.abs(), "{q} vs {}", c.q(&z));
                assert!(g.amax() <= 1e-9 * m.amax(), "g = {g}");
            }
        }
    }
}

#[test]
fn every_model_starts_as_the_diagonal_quadratic() {
    let w0 = running().map(|w| 10.0 * w);
    for model in [CriticModel::Full, CriticModel::Mlp] {
        let settings = CriticSettings {
            model,
            ..CriticSettings::default()
        };
        let c = Factored::new(settings, w0, running(), 1);
        let mut seed = 3;
        for _ in 0..5 {
            let z = point(&mut seed);
            let diagonal: f64 = (0..NZ).map(|k| w0[k] * z[k] * z[k]).sum();
            // L₀² = w₀/s² − 1 + 0.01 on top of the floor: 0.1 % above the diagonal.
            let rel = c.q(&z) / diagonal - 1.0;
            assert!((0.0..=1.2e-3).contains(&rel), "{model:?}: {rel:e}");
        }
    }
}

/// `z_{k+1} = A z_k` with `A = 0.8 I + 0.3 (shift)`, cost `r = ‖z‖²`: the exact Q-function
/// is `zᵀ W z` with `W = I + γ Aᵀ W A`, full (non-diagonal) since A is not normal.
fn coupled_truth(gamma: f64) -> (SMatrix<f64, NZ, NZ>, SMatrix<f64, NZ, NZ>) {
    let a = SMatrix::<f64, NZ, NZ>::from_fn(|i, j| match j as i64 - i as i64 {
        0 => 0.8,
        1 => 0.3,
        _ => 0.0,
    });
    let mut w = SMatrix::<f64, NZ, NZ>::identity();
    for _ in 0..2000 {
        w = SMatrix::identity() + gamma * a.transpose() * w * a;
    }
    (a, w)
}

#[test]
fn the_full_critic_learns_a_coupled_q_function_by_td() {
    let gamma = 0.8;
    let (a, truth) = coupled_truth(gamma);
    let settings = CriticSettings {
        model: CriticModel::Full,
        gamma,
        floor_at_running_cost: false,
        warmup: 10,
        buffer: 2000,
        batch: 64,
        learning_rate: 1e-3,
        ..CriticSettings::default()
    };
    let mut c = Factored::new(settings, [1.0; NZ], [1.0; NZ], 4);
    let mut seed = 17;
    for _ in 0..200 {
        let mut z = SVector::<f64, NZ>::from_fn(|_, _| noise(&mut seed));
        c.observe_first(&z.into(), z.norm_squared());
        for _ in 1..10 {
            z = a * z;
            c.observe(&z.into(), z.norm_squared());
        }
    }
    for _ in 0..16_000 {
        assert!(c.update());
    }
    let (mut m, mut g) = (SMatrix::<f64, NZ, NZ>::zeros(), SVector::<f64, NZ>::zeros());
    c.local_model(&SVector::zeros(), &mut m, &mut g);
    let error = (m - truth).norm() / truth.norm();
    let off = |x: &SMatrix<f64, NZ, NZ>| x - SMatrix::from_diagonal(&x.diagonal());
    let off_error = (off(&m) - off(&truth)).norm() / off(&truth).norm();
    assert!(
        error < 0.05 && off_error < 0.1,
        "‖M − W‖/‖W‖ = {error:.4}, off-diagonal part {off_error:.4}; W₀₁ = {:.3} vs M₀₁ = {:.3}",
        truth[(0, 1)],
        m[(0, 1)]
    );
}

#[test]
fn full_and_mlp_trot_on_mujoco_and_are_deterministic() {
    for model in ["full", "mlp"] {
        for n in [4, 10] {
            let m = format!("controller.critic.model=\"{model}\"");
            let h = format!("controller.horizon={n}");
            let (_, trot, sink) = run_scenario("trot", &["controller.kind=rql", &m, &h]);
            assert_completed(&trot, &format!("{model} trot N = {n}"));
            let after: Vec<_> = sink.ticks.iter().filter(|t| t.time >= 2.0).collect();
            let v = after.iter().map(|t| t.x[6]).sum::<f64>() / after.len() as f64;
            assert!((v - 0.5).abs() < 0.15, "{model} N = {n}: mean speed {v:.3}");
            let critic = trot.critic.as_ref().unwrap();
            assert_eq!(critic.updates, trot.mpc_ticks - 100 - 1, "{model}");
            assert!(critic.weight_change > 0.0, "{model}: the parameters moved");
            if n == 4 {
                let (_, again, _) = run_scenario("trot", &["controller.kind=rql", &m, &h]);
                assert_eq!(again.critic, trot.critic, "{model}: same seed, same critic");
                assert_eq!(again.final_position, trot.final_position);
                let (_, other, _) = run_scenario(
                    "trot",
                    &[
                        "controller.kind=rql",
                        &m,
                        &h,
                        "controller.critic.seed=12345",
                    ],
                );
                assert_ne!(
                    other.critic, trot.critic,
                    "{model}: another seed, other draws"
                );
            }
        }
    }
}

#[test]
fn full_and_mlp_critics_are_saved_and_loaded() {
    let dir = std::env::temp_dir().join(format!("quadlab-critic-models-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for model in ["full", "mlp"] {
        let m = format!("controller.critic.model=\"{model}\"");
        let first = dir.join(format!("{model}.json"));
        let second = dir.join(format!("{model}-again.json"));
        let save = |p: &std::path::Path| format!("controller.critic.save=\"{}\"", p.display());
        let (_, cold, _) = run_scenario(
            "trot",
            &[
                "controller.kind=rql",
                "controller.horizon=4",
                "duration=6.0",
                &m,
                &save(&first),
            ],
        );
        assert_completed(&cold, "cold start");
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&first).unwrap()).unwrap();
        assert_eq!(json["model"], model);
        assert_eq!(json["l"].as_array().unwrap().len(), NZ * (NZ + 1) / 2);
        let layers = json["layers"].as_array().map_or(0, |l| l.len());
        assert_eq!(layers, if model == "mlp" { 4 } else { 0 });
        // Loaded and never updated (warm-up longer than the run), the critic saves the same
        // parameters again, and starts where the first run ended.
        let load = format!("controller.critic.load=\"{}\"", first.display());
        let (_, warm, _) = run_scenario(
            "trot",
            &[
                "controller.kind=rql",
                "controller.horizon=4",
                "duration=3.0",
                &m,
                &load,
                "controller.critic.warmup=400",
                &save(&second),
            ],
        );
        assert_completed(&warm, "warm start");
        let warm_critic = warm.critic.as_ref().unwrap();
        assert_eq!(warm_critic.updates, 0);
        assert_eq!(warm_critic.weight_change, 0.0);
        let a: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&first).unwrap()).unwrap();
        let b: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&second).unwrap()).unwrap();
        assert_eq!(a, b, "{model}: a loaded critic holds the saved parameters");
        assert_ne!(
            warm_critic.initial_weights,
            cold.critic.as_ref().unwrap().initial_weights
        );
        // Loading into another model is refused, naming the file and both models.
        let path = format!("{}/scenarios/trot.toml", env!("CARGO_MANIFEST_DIR"));
        let other = if model == "full" { "mlp" } else { "full" };
        let scenario = quadlab::scenario::Scenario::load(
            &path,
            &[
                "controller.kind=rql".into(),
                format!("controller.critic.model=\"{other}\""),
                load.clone(),
            ],
        )
        .unwrap();
        let err = quadlab::sim::run(&scenario, &quadlab::sim::SimOptions::default(), &mut ())
            .unwrap_err()
            .to_string();
        assert_eq!(
            err,
            format!(
                "`controller.critic.load` file {}: it holds a `{model}` critic, but `controller.critic.model` = \"{other}\"",
                first.display()
            )
        );
    }
}

/// Records every point the actor asks the critic to model.
struct Recording<'a> {
    critic: &'a mut Factored,
    points: Vec<SVector<f64, NZ>>,
}

impl TerminalModel for Recording<'_> {
    fn local_model(
        &mut self,
        z_bar: &SVector<f64, NZ>,
        m: &mut SMatrix<f64, NZ, NZ>,
        g: &mut SVector<f64, NZ>,
    ) {
        self.points.push(*z_bar);
        self.critic.local_model(z_bar, m, g);
    }
}

#[test]
fn sqp_iterations_relinearise_the_mlp_at_each_predicted_terminal_state() {
    use common::{a1_params, levers, stand_feet, stand_state, trot_schedule};
    use quadlab::control::critic::z_vector;
    use quadlab::control::mpc::{Mpc, MpcInput, MpcOutput, MpcSettings};
    use quadlab::model::srb::{self, THETA};

    let n = 6;
    // At the 150 N force bound this case converges; at 200 N (the default since) the
    // undamped SQP's iterates alternate between two plans (a constant 0.112 step) under
    // this perturbed model: the SQP has no step control (the default is one iteration).
    let settings = MpcSettings {
        horizon: n,
        sqp_iterations: 20,
        sqp_tolerance: 1e-7,
        qp_tolerance: 1e-10,
        f_max: 150.0,
        ..MpcSettings::default()
    };
    let mut mpc = Mpc::new(a1_params(), settings.clone()).unwrap();
    let weight = a1_params().mg();
    let mut x0 = stand_state();
    x0[THETA] = 0.1;
    x0[srb::V] = 0.3;
    let x_des = vec![stand_state(); n];
    let lev = vec![levers(&x0, &stand_feet()); n];
    let contacts = trot_schedule(n, 3);
    let input = MpcInput {
        x0: &x0,
        x_des: &x_des,
        levers: &lev,
        contacts: &contacts,
    };
    let running: [f64; NZ] = std::array::from_fn(|k| {
        if k < srb::NX {
            settings.state_weights[k]
        } else {
            settings.force_weights[k - srb::NX] / 4.0
        }
    });
    let mut critic = {
        let s = CriticSettings {
            model: CriticModel::Mlp,
            ..CriticSettings::default()
        };
        let mut c = Factored::new(s, running.map(|w| 10.0 * w), running, 3);
        perturb(&mut c, 0.05, 5);
        c
    };
    let mut model = Recording {
        critic: &mut critic,
        points: Vec::new(),
    };
    let mut out = MpcOutput::default();
    mpc.solve_with(&input, &mut out, Some(&mut model)).unwrap();
    let k = out.sqp_iterations;
    assert!(k >= 3, "{k} SQP iterations");
    assert_eq!(model.points.len(), k, "one local model per SQP iteration");
    // Each model after the first is taken at the terminal state and force the previous
    // iterate predicted; the iterates converge, and so do the modelling points.
    let terminal = |out: &MpcOutput| {
        SVector::<f64, NZ>::from(z_vector(
            &out.states[n - 1],
            &x_des[n - 1],
            &out.forces[n - 1],
            weight,
        ))
    };
    assert!(out.step_norms[k - 1] < 1e-7, "{:?}", out.step_norms);
    let last = model.points[k - 1];
    assert!(
        (last - terminal(&out)).amax() < 1e-5,
        "the last model is at the plan's end"
    );
    assert!(
        (model.points[0] - last).amax() > 1e-3,
        "the first model (warm start) differs from the converged point"
    );
}
