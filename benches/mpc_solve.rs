//! One full MPC tick (linearise, pose the QP, solve) for N ∈ {5, 10, 20, 30} on a trotting
//! schedule: Clarabel on the sparse formulation (the baseline) and the Riccati interior
//! point, with the friction pyramid; and Clarabel with the cone. Then RQL's tick with the
//! critic frozen and learning.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use nalgebra::{Matrix3, Vector3};
use quadlab::control::critic::{CriticModel, CriticSettings};
use quadlab::control::mpc::{FrictionModel, Mpc, MpcInput, MpcOutput, MpcSettings, QpMethod};
use quadlab::control::rql::Rql;
use quadlab::control::{ForcePlanner, Sample};
use quadlab::model::params::SrbParams;
use quadlab::model::srb::{self, Levers, State};

fn params() -> SrbParams {
    SrbParams {
        mass: 12.453,
        inertia: Matrix3::new(0.1401, 0.0, -0.0093, 0.0, 0.3693, 0.0, -0.0093, 0.0, 0.4042),
        gravity: 9.81,
    }
}

fn problem(n: usize, delta: f64) -> (State, Vec<State>, Vec<Levers>, Vec<[bool; 4]>) {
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
    // Each foot is placed, at the start of its stance, under the hip at mid-stance: the
    // levers stay hip-sized at every horizon, as in a real tick.
    let levers = (0..n)
        .map(|i| {
            let p = Vector3::new(0.5 * i as f64 * delta, 0.0, 0.26);
            let touchdown = (i / 5) * 5;
            let placed = Vector3::new(0.5 * (touchdown as f64 + 2.5) * delta, 0.0, 0.0);
            std::array::from_fn(|leg| feet[leg] + placed - p)
        })
        .collect();
    // Trot at 0.3 s period: 5 steps per pair of legs at δ = 0.03 s.
    let contacts = (0..n)
        .map(|i| {
            if (i / 5) % 2 == 0 {
                [true, false, false, true]
            } else {
                [false, true, true, false]
            }
        })
        .collect();
    (x0, x_des, levers, contacts)
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("mpc_tick");
    let cases = [
        (
            QpMethod::Clarabel,
            FrictionModel::Pyramid,
            &[5usize, 10, 20, 30][..],
        ),
        (QpMethod::Riccati, FrictionModel::Pyramid, &[5, 10, 20, 30]),
        (QpMethod::Clarabel, FrictionModel::Cone, &[10]),
    ];
    for (solver, friction, horizons) in cases {
        for &n in horizons {
            let settings = MpcSettings {
                horizon: n,
                friction,
                solver,
                ..MpcSettings::default()
            };
            let (x0, x_des, levers, contacts) = problem(n, settings.delta);
            let mut mpc = Mpc::new(params(), settings).unwrap();
            let input = MpcInput {
                x0: &x0,
                x_des: &x_des,
                levers: &levers,
                contacts: &contacts,
            };
            // Every sample plans the same tick from the same start (no warm start carried
            // over: re-solving one input with its own shifted plan is no real tick).
            mpc.forget_plan();
            let out = mpc.solve(&input).unwrap();
            assert_eq!(
                mpc.riccati_fallbacks(),
                0,
                "{solver:?} N = {n}: {:?}",
                out.status
            );
            let id = BenchmarkId::new(format!("{solver:?}/{friction:?}"), n);
            let mut out = out;
            group.bench_with_input(id, &n, |b, _| {
                b.iter(|| {
                    mpc.forget_plan();
                    mpc.solve_into(&input, &mut out).unwrap()
                })
            });
        }
    }
    group.finish();

    // RQL (Riccati) with each critic model, frozen (the terminal model only) and learning
    // (the model's TD step on a full buffer of 500 transitions every tick, then the solve),
    // beside plain MPC at the same N: the ratios to it are the per-tick cost of each model.
    let mut group = c.benchmark_group("rql_tick");
    for n in [5usize, 10] {
        let settings = MpcSettings {
            horizon: n,
            ..MpcSettings::default()
        };
        let (x0, x_des, levers, contacts) = problem(n, settings.delta);
        let input = MpcInput {
            x0: &x0,
            x_des: &x_des,
            levers: &levers,
            contacts: &contacts,
        };
        let mut out = MpcOutput::default();
        let mut mpc = Mpc::new(params(), settings.clone()).unwrap();
        group.bench_with_input(BenchmarkId::new("mpc", n), &n, |b, _| {
            b.iter(|| {
                mpc.forget_plan();
                mpc.solve_into(&input, &mut out).unwrap()
            })
        });
        for model in [CriticModel::Diagonal, CriticModel::Full, CriticModel::Mlp] {
            for learn in [false, true] {
                let critic = CriticSettings {
                    model,
                    learn,
                    ..CriticSettings::default()
                };
                let mut rql = Rql::new(params(), settings.clone(), critic).unwrap();
                // A full replay buffer: states wobbling around the reference.
                let u = srb::Forces::from_fn(|i, _| if i % 3 == 2 { 30.0 } else { 1.0 });
                let sample = |k: usize, rql: &Rql| {
                    let mut x = x_des[0];
                    for (j, v) in x.iter_mut().enumerate() {
                        *v += 0.01 * ((k * (j + 3)) as f64 * 0.37).sin();
                    }
                    Sample::new(rql.cost(), &x, &x_des[0], &u)
                };
                for k in 0..600 {
                    rql.observe(&sample(k, &rql));
                }
                let name = if learn { "learning" } else { "frozen" };
                // A tick as the simulation runs it: a new sample (a transition in, the
                // oldest out), the critic's update, the actor's plan.
                let mut k = 600;
                group.bench_with_input(
                    BenchmarkId::new(format!("{}/{name}", model.name()), n),
                    &n,
                    |b, _| {
                        b.iter(|| {
                            k += 1;
                            rql.observe(&sample(k % 600, &rql));
                            rql.forget_plan();
                            rql.plan(&input, &mut out).unwrap()
                        })
                    },
                );
            }
        }
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30).warm_up_time(std::time::Duration::from_secs(1)).measurement_time(std::time::Duration::from_secs(3));
    targets = bench
}
criterion_main!(benches);
