//! Seeded randomness: the same seed gives byte-identical outputs, other seeds differ, and
//! each source does what it says (start state, pushes, observation noise, commands); a frozen
//! critic keeps its weights.

use quadlab::sim::SimOptions;
use quadlab::telemetry::memory::MemorySink;
use quadlab::telemetry::rerun::{RerunOptions, RerunSink, Target};
use quadlab::telemetry::Event;

use crate::common::run::{load_scenario, run_scenario};

fn recording(overrides: &[&str], name: &str) -> (Vec<u8>, quadlab::sim::metrics::Summary) {
    let s = load_scenario("trot_randomized", overrides);
    let path = std::env::temp_dir().join(format!("quadlab-rand-{name}-{}.rrd", std::process::id()));
    let mut sink = RerunSink::create(
        &Target::File(path.clone()),
        &RerunOptions {
            frame_rate: s.output.frame_rate,
            recording_id: format!("{}-seed{}", s.name, s.seed),
            solve_times: false,
        },
    )
    .unwrap();
    let summary = quadlab::sim::run(&s, &SimOptions::default(), &mut sink).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let _ = std::fs::remove_file(&path);
    (bytes, summary.deterministic())
}

#[test]
fn the_same_seed_gives_identical_files_and_other_seeds_differ() {
    let a = recording(&["duration=3", "seed=5"], "a");
    let b = recording(&["duration=3", "seed=5"], "b");
    assert_eq!(a.1, b.1);
    assert!(a.0 == b.0, "recordings of the same seed differ");
    let c = recording(&["duration=3", "seed=6"], "c");
    assert_ne!(a.1.accumulated_running_cost, c.1.accumulated_running_cost);
    assert_ne!(
        a.1.randomization.as_ref().unwrap().initial,
        c.1.randomization.as_ref().unwrap().initial
    );
}

#[test]
fn the_start_state_moves_by_the_drawn_offset() {
    let off = [
        "randomize.observation.position=[0.0, 0.0, 0.0]",
        "randomize.observation.euler=[0.0, 0.0, 0.0]",
        "randomize.observation.velocity=[0.0, 0.0, 0.0]",
        "randomize.observation.angular_velocity=[0.0, 0.0, 0.0]",
        "randomize.pushes=[]",
        "duration=0.1",
    ];
    let mut with: Vec<&str> = off.to_vec();
    with.push("seed=3");
    let mut without: Vec<&str> = off.to_vec();
    without.push("randomize.initial.position=[0.0, 0.0, 0.0]");
    without.push("randomize.initial.yaw=0.0");
    without.push("randomize.initial.velocity=[0.0, 0.0, 0.0]");
    without.push("randomize.initial.angular_velocity=[0.0, 0.0, 0.0]");
    let (_, nominal, sink0) = run_scenario("trot_randomized", &without);
    assert!(nominal.randomization.unwrap().initial == Default::default());
    let x0 = sink0.ticks[0].x;
    // A shift alone moves the CoM by the drawn amount (a rigid translation).
    let mut shifted = with.clone();
    shifted.push("randomize.initial.yaw=0.0");
    let (_, moved, sink) = run_scenario("trot_randomized", &shifted);
    let drawn = moved.randomization.as_ref().unwrap().initial.clone();
    let x = sink.ticks[0].x;
    for k in 0..2 {
        assert!(
            (x[k] - x0[k] - drawn.position[k]).abs() < 1e-9,
            "axis {k}: {} vs {}",
            x[k] - x0[k],
            drawn.position[k]
        );
    }
    assert!(drawn.position[0].abs() > 1e-5);
    // A turn changes the heading by the drawn angle.
    let (_, turned, sink) = run_scenario("trot_randomized", &with);
    let drawn = turned.randomization.as_ref().unwrap().initial.clone();
    let x = sink.ticks[0].x;
    assert!(drawn.yaw.abs() > 1e-5);
    assert!(
        (x[5] - x0[5] - drawn.yaw).abs() < 1e-9,
        "yaw {} vs {}",
        x[5] - x0[5],
        drawn.yaw
    );
}

#[test]
fn random_pushes_act_at_their_drawn_times() {
    let (_, summary, sink) = run_scenario("trot_randomized", &["seed=11"]);
    let pushes = &summary.randomization.as_ref().unwrap().pushes;
    assert_eq!(pushes.len(), 1);
    let p = &pushes[0];
    assert!((4.0..=12.0).contains(&p.t));
    let magnitude = (p.force[0].powi(2) + p.force[1].powi(2)).sqrt();
    assert!((20.0..=50.0).contains(&magnitude), "{magnitude}");
    let seen: Vec<_> = sink
        .events
        .iter()
        .filter_map(|(t, e)| match e {
            Event::Push { force, .. } => Some((*t, *force)),
            _ => None,
        })
        .collect();
    assert_eq!(seen.len(), 1, "{seen:?}");
    assert!(
        (seen[0].0 - p.t).abs() <= 0.002 + 1e-9,
        "push at {} drawn {}",
        seen[0].0,
        p.t
    );
    assert_eq!(seen[0].1, p.force);
}

#[test]
fn observation_noise_changes_the_control_not_the_plant_at_the_start() {
    let base = [
        "randomize.initial.position=[0.0, 0.0, 0.0]",
        "randomize.initial.yaw=0.0",
        "randomize.initial.velocity=[0.0, 0.0, 0.0]",
        "randomize.initial.angular_velocity=[0.0, 0.0, 0.0]",
        "randomize.pushes=[]",
        "randomize.command.vx=0.0",
        "duration=2",
    ];
    let mut quiet = base.to_vec();
    quiet.extend([
        "randomize.observation.position=[0.0, 0.0, 0.0]",
        "randomize.observation.euler=[0.0, 0.0, 0.0]",
        "randomize.observation.velocity=[0.0, 0.0, 0.0]",
        "randomize.observation.angular_velocity=[0.0, 0.0, 0.0]",
    ]);
    let (_, noisy, a) = run_scenario("trot_randomized", &base);
    let (_, exact, b) = run_scenario("trot_randomized", &quiet);
    // The first tick records the plant's exact state: the same in both runs.
    assert_eq!(a.ticks[0].x, b.ticks[0].x);
    // Afterwards the noisy controller acts differently.
    assert_ne!(
        noisy.accumulated_running_cost,
        exact.accumulated_running_cost
    );
    assert!(
        exact.randomization.is_none(),
        "nothing drawn: no randomization record"
    );
}

#[test]
fn a_frozen_critic_keeps_its_initial_weights() {
    let (_, frozen, _) = run_scenario(
        "trot",
        &[
            "duration=5",
            "controller.kind=rql",
            "controller.critic.learn=false",
        ],
    );
    let c = frozen.critic.unwrap();
    assert_eq!(c.weights, c.initial_weights);
    assert_eq!((c.updates, c.weight_change), (0, 0.0));
    assert_eq!(c.td_residual_first, None);
    let (_, learning, _) = run_scenario("trot", &["duration=5", "controller.kind=rql"]);
    let c = learning.critic.unwrap();
    assert!(c.updates > 30, "{}", c.updates);
    assert!(c.weight_change > 0.01, "{}", c.weight_change);
    assert!(c.td_residual_first.unwrap() > 0.0);
}

#[test]
fn randomize_values_are_range_checked_by_key() {
    let path = format!(
        "{}/scenarios/trot_randomized.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let err = quadlab::scenario::Scenario::load(
        &path,
        &["randomize.initial.position=[0.5, 0.0, 0.0]".into()],
    )
    .unwrap_err()
    .to_string();
    assert!(err.ends_with("`randomize.initial.position` = [0.5, 0.0, 0.0] is out of range (allowed: each in [0, 0.05] m)"), "{err}");
    let err = quadlab::scenario::Scenario::load(&path, &["randomize.pushes=[{count = 1, t = [5.0, 4.0], duration = [0.2, 0.2], force = [1.0, 2.0]}]".into()])
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("`randomize.pushes[0].t` = [5.0, 4.0] is out of range"),
        "{err}"
    );
    let _ = MemorySink::default();
}
