//! One full MPC tick (linearise, pose the QP, solve) for N ∈ {5, 10, 20, 30} on a trotting
//! schedule: Clarabel on the sparse formulation (the baseline) and the Riccati interior
//! point, with the friction pyramid; and Clarabel with the cone. Then RQL's tick with the
//! critic frozen and learning.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use quadlab::control::critic::CriticModel;
use quadlab::control::mpc::{FrictionModel, Mpc, MpcOutput, MpcSettings, QpMethod};
use quadlab::sim::critic_bench::{a1_params, filled_rql, Problem};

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
            let problem = Problem::trot(n, settings.delta);
            let mut mpc = Mpc::new(a1_params(), settings).unwrap();
            let input = problem.input();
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
        let (settings, problem) = Problem::default_trot(n);
        let input = problem.input();
        let mut out = MpcOutput::default();
        let mut mpc = Mpc::new(a1_params(), settings.clone()).unwrap();
        group.bench_with_input(BenchmarkId::new("mpc", n), &n, |b, _| {
            b.iter(|| {
                mpc.forget_plan();
                mpc.solve_into(&input, &mut out).unwrap()
            })
        });
        for model in [CriticModel::Diagonal, CriticModel::Full, CriticModel::Mlp] {
            for learn in [false, true] {
                // A full replay buffer of states wobbling around the reference; each tick a
                // new sample, the critic's update, the actor's plan (see `critic_bench`).
                let mut rql = filled_rql(&settings, model, learn, &problem).unwrap();
                let name = if learn { "learning" } else { "frozen" };
                group.bench_with_input(
                    BenchmarkId::new(format!("{}/{name}", model.name()), n),
                    &n,
                    |b, _| b.iter(|| rql.tick(&input, &mut out).unwrap()),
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
