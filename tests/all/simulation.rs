//! The simulation as a library user drives it: one physics step at a time, reading the
//! state and the plan, stopping it with a token, finishing it into a summary and a record.

use quadlab::sim::metrics::Status;
use quadlab::sim::record::RunRecord;
use quadlab::sim::{Progress, SimOptions, Simulation, StopToken};
use quadlab::telemetry::memory::MemorySink;
use quadlab::telemetry::Event;

use crate::common::run::load_scenario;

#[test]
fn stepping_a_trot_one_physics_step_at_a_time() {
    let scenario = load_scenario("trot", &["duration=1.0"]);
    let mut sink = MemorySink::default();
    let mut sim = Simulation::new(&scenario, &SimOptions::default(), &mut sink).unwrap();
    assert!(sim.plan().is_none(), "no plan before the first step");
    let mut steps = 0;
    let mut min_height = f64::INFINITY;
    while sim.step().unwrap().running() {
        steps += 1;
        min_height = min_height.min(sim.state().com_position.z);
        let plan = sim.plan().expect("the first step plans");
        assert!(plan.time <= sim.time() + 1e-12);
    }
    // 1 s at the scene's 2 ms step.
    assert_eq!(steps, 500);
    assert!((sim.time() - 1.0).abs() < 1e-9, "{}", sim.time());
    assert!(min_height > 0.2, "CoM dropped to {min_height:.3} m");
    // Stepping an ended run changes nothing.
    assert_eq!(sim.step().unwrap(), Progress::Ended(Status::Completed));
    let summary = sim.finish().unwrap();
    assert_eq!(summary.status, Status::Completed);
    // δ = 0.03 s: ticks at 0, 0.03, …, 0.99.
    assert_eq!(summary.mpc_ticks, 34);
    assert!(sink.finished);
    assert!(matches!(
        sink.events.first(),
        Some((_, Event::Start { .. }))
    ));
    assert!(matches!(
        sink.events.last(),
        Some((
            _,
            Event::End {
                status: Status::Completed,
                ..
            }
        ))
    ));
}

#[test]
fn a_stop_token_ends_the_run_as_interrupted() {
    let scenario = load_scenario("trot", &["duration=2.0"]);
    let stop = StopToken::new();
    let options = SimOptions {
        stop: stop.clone(),
        ..SimOptions::default()
    };
    let mut sink = MemorySink::default();
    let mut sim = Simulation::new(&scenario, &options, &mut sink).unwrap();
    for _ in 0..100 {
        assert!(sim.step().unwrap().running());
    }
    stop.request();
    assert_eq!(sim.step().unwrap(), Progress::Ended(Status::Interrupted));
    let summary = sim.finish().unwrap();
    assert_eq!(summary.status, Status::Interrupted);
    assert!(
        (summary.sim_time_s - 0.2).abs() < 1e-9,
        "{}",
        summary.sim_time_s
    );
    assert_eq!(
        summary.reason.as_deref(),
        Some("interrupted at t = 0.200 s")
    );
}

#[test]
fn a_run_record_reads_back_as_written() {
    let scenario = load_scenario("trot", &["duration=0.5", "controller.kind=rql"]);
    let summary = quadlab::sim::run(&scenario, &SimOptions::default(), &mut ()).unwrap();
    let mut record = RunRecord::new(summary, &scenario);
    record.case = Some([("seed".to_string(), "3".to_string())].into());
    let dir = std::env::temp_dir().join(format!("quadlab-record-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("summary.json");
    record.write(&path).unwrap();
    let back = RunRecord::read(&path).unwrap();
    // The scenario's source path and the keys it set are not part of the record.
    let mut expected = record.clone();
    expected.scenario.source = Default::default();
    expected.scenario.explicit = Default::default();
    assert_eq!(back, expected);
    assert!(!dir.join("summary.json.part").exists());
    let err = RunRecord::read(&dir.join("missing.json"))
        .unwrap_err()
        .to_string();
    assert!(err.starts_with("cannot read run record "), "{err}");
}

/// `tick()` runs through one planner tick at a time; a user terminal `diag(w)` set on plain
/// MPC plans exactly as the critic frozen at `w` does (the same summary, bit for bit); RQL
/// refuses a user terminal, and a non-PSD one is refused by name.
#[test]
fn ticking_with_a_user_terminal_reproduces_the_frozen_critic() {
    let frozen = load_scenario(
        "trot_randomized",
        &[
            "duration=2.0",
            "controller.kind=rql",
            "controller.critic.learn=false",
            "controller.critic.initial_scale=3.0",
        ],
    );
    let expected = quadlab::sim::run(&frozen, &SimOptions::default(), &mut ()).unwrap();
    let w = expected.critic.as_ref().unwrap().initial_weights.clone();
    let mpc = load_scenario("trot_randomized", &["duration=2.0", "controller.kind=mpc"]);
    let mut sink = ();
    let mut sim = Simulation::new(&mpc, &SimOptions::default(), &mut sink).unwrap();
    let m: [[f64; 15]; 15] =
        std::array::from_fn(|i| std::array::from_fn(|j| if i == j { w[i] } else { 0.0 }));
    sim.set_terminal(&m, &[0.0; 15]).unwrap();
    let mut ticks = 0;
    while sim.tick().unwrap() {
        ticks += 1;
    }
    let got = sim.finish().unwrap();
    assert_eq!(ticks, expected.mpc_ticks);
    assert_eq!(
        got.accumulated_running_cost,
        expected.accumulated_running_cost
    );
    assert_eq!(got.final_position, expected.final_position);
    // Without the terminal the MPC run differs.
    let plain = quadlab::sim::run(&mpc, &SimOptions::default(), &mut ()).unwrap();
    assert_ne!(
        plain.accumulated_running_cost,
        expected.accumulated_running_cost
    );

    let mut sink = ();
    let mut rql = Simulation::new(&frozen, &SimOptions::default(), &mut sink).unwrap();
    let err = rql.set_terminal(&m, &[0.0; 15]).unwrap_err().to_string();
    assert!(err.contains("belongs to the RQL critic"), "{err}");
    let mut sink = ();
    let mut sim = Simulation::new(&mpc, &SimOptions::default(), &mut sink).unwrap();
    let mut bad = m;
    bad[0][0] = -1.0;
    let err = sim.set_terminal(&bad, &[0.0; 15]).unwrap_err().to_string();
    assert!(err.contains("terminal Q weights"), "{err}");
    bad[0][0] = 1.0;
    bad[0][1] = 1e4;
    bad[1][0] = 1e4;
    let err = sim.set_terminal(&bad, &[0.0; 15]).unwrap_err().to_string();
    assert!(
        err.contains("not symmetric positive semi-definite"),
        "{err}"
    );
}
