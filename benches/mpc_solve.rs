//! One full MPC tick (linearise, update the Clarabel data, solve) for N ∈ {5, 10, 20, 30}
//! on a trotting schedule, with the friction pyramid and the friction cone.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use nalgebra::{Matrix3, Vector3};
use quadlab::control::mpc::{FrictionModel, Mpc, MpcInput, MpcSettings};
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
    let levers = (0..n)
        .map(|i| {
            let p = Vector3::new(0.5 * i as f64 * delta, 0.0, 0.26);
            std::array::from_fn(|leg| feet[leg] - p)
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
    for friction in [FrictionModel::Pyramid, FrictionModel::Cone] {
        for n in [5usize, 10, 20, 30] {
            let settings = MpcSettings {
                horizon: n,
                friction,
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
            mpc.solve(&input).unwrap();
            group.bench_with_input(BenchmarkId::new(format!("{friction:?}"), n), &n, |b, _| {
                b.iter(|| mpc.solve(&input).unwrap())
            });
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
