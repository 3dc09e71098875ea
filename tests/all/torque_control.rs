//! Driving the MuJoCo robot with one's own joint torques (`Simulation::step_torques`): the
//! plant, the estimator, the fall check and the summary go on without the controller, and
//! the controller can take over at any step.

use quadlab::locomotion::joint_hold::JointHold;
use quadlab::sim::metrics::Status;
use quadlab::sim::{Progress, SimOptions, Simulation};
use quadlab::telemetry::memory::MemorySink;
use quadlab::telemetry::Event;

use crate::common::run::load_scenario;

/// The A1's motor range, wider than any torque the hold asks for here.
const LIMITS: [[f64; 2]; 12] = [[-33.5, 33.5]; 12];

/// The sink's `Driver` events as "time: text".
fn driver_events(sink: &MemorySink) -> Vec<String> {
    sink.events
        .iter()
        .filter(|(_, e)| matches!(e, Event::Driver { .. }))
        .map(|(t, e)| format!("{t:.3}: {e}"))
        .collect()
}

/// A joint PD at the stand pose, stepped from outside the controller, keeps the trunk up
/// for 1 s; the Kalman filter, with no gait to follow, tracks it from the contact sensors;
/// nothing plans, and the summary so far says `running`.
#[test]
fn a_joint_hold_through_step_torques_keeps_the_robot_standing() {
    let scenario = load_scenario("trot", &["duration=3.0", "estimator.kind=kf"]);
    let mut sink = ();
    let mut sim = Simulation::new(&scenario, &SimOptions::default(), &mut sink).unwrap();
    let hold = JointHold::stand(LIMITS);
    let (mut min_height, mut worst_estimate) = (f64::INFINITY, 0.0_f64);
    for _ in 0..500 {
        let torques = hold.torques(sim.estimate());
        assert_eq!(sim.step_torques(&torques).unwrap(), Progress::Running);
        let (truth, seen) = (sim.state(), sim.estimate());
        min_height = min_height.min(truth.com_position.z);
        worst_estimate = worst_estimate.max((seen.trunk_position - truth.trunk_position).norm());
    }
    assert!(sim.plan().is_none(), "nothing planned");
    assert!(min_height > 0.2, "the trunk dropped to {min_height:.3} m");
    assert!(
        worst_estimate > 0.0 && worst_estimate < 0.02,
        "the filter's trunk position was off by {worst_estimate:.4} m"
    );
    let summary = sim.summary();
    assert_eq!(summary.status, Status::Running);
    assert_eq!(summary.mpc_ticks, 0);
    assert!(
        (summary.sim_time_s - 1.0).abs() < 1e-9,
        "{}",
        summary.sim_time_s
    );
    assert!(summary.estimator_height_rms_m > 0.0);
}

/// With no torque the robot collapses: the run ends as a fall, and its summary and events
/// say so; the rigid-body plant, which has no joints, refuses torques by name.
#[test]
fn without_torques_the_robot_falls_and_the_run_ends() {
    let scenario = load_scenario("trot", &["duration=3.0"]);
    let mut sink = MemorySink::default();
    let mut sim = Simulation::new(&scenario, &SimOptions::default(), &mut sink).unwrap();
    let mut steps = 0;
    let end = loop {
        match sim.step_torques(&[0.0; 12]).unwrap() {
            Progress::Running => steps += 1,
            Progress::Ended(status) => break status,
        }
    };
    assert_eq!(end, Status::Fell);
    assert!(steps < 1000, "fell only after {steps} steps");
    assert_eq!(sim.summary().status, Status::Fell);
    let summary = sim.finish().unwrap();
    assert_eq!(
        driver_events(&sink),
        ["0.000: joint torques from outside the controller (step_torques)"]
    );
    assert_eq!(summary.status, Status::Fell);
    assert!(summary.reason.unwrap().contains("fell"));
    assert!(sink.finished);

    let rigid = load_scenario("trot", &["plant.kind=rigid_body"]);
    let mut sink = ();
    let mut sim = Simulation::new(&rigid, &SimOptions::default(), &mut sink).unwrap();
    let err = sim.step_torques(&[0.0; 12]).unwrap_err().to_string();
    assert_eq!(
        err,
        "step_torques: the rigid-body plant has no joints; joint torques need plant.kind = \"mujoco\""
    );
    let mut sink = ();
    let mut sim = Simulation::new(&scenario, &SimOptions::default(), &mut sink).unwrap();
    let mut bad = [0.0; 12];
    bad[4] = f64::NAN;
    let err = sim.step_torques(&bad).unwrap_err().to_string();
    assert!(err.contains("torque 4 is NaN"), "{err}");
}

/// 0.3 s of a joint hold, each torque chosen from the state the last one led to, then the
/// controller takes over from wherever that left the robot
/// and trots the remaining 1.7 s; its ticks start at the first tick time after the handover.
#[test]
fn the_controller_takes_over_after_torque_steps() {
    let scenario = load_scenario("trot", &["duration=2.0"]);
    let mut sink = MemorySink::default();
    let mut sim = Simulation::new(&scenario, &SimOptions::default(), &mut sink).unwrap();
    let hold = JointHold::stand(LIMITS);
    for _ in 0..150 {
        let torques = hold.torques(sim.estimate());
        sim.step_torques(&torques).unwrap();
        // The estimate (here the truth) is already of the state the torques led to.
        let (seen, truth) = (sim.estimate(), sim.state());
        assert_eq!(seen.time, truth.time);
        assert_eq!(seen.joint_positions, truth.joint_positions);
    }
    assert!(sim.plan().is_none());
    let mut min_height = f64::INFINITY;
    while sim.step().unwrap().running() {
        min_height = min_height.min(sim.state().com_position.z);
    }
    let summary = sim.finish().unwrap();
    assert_eq!(summary.status, Status::Completed);
    assert!(min_height > 0.2, "the trunk dropped to {min_height:.3} m");
    // δ = 0.03 s from t = 0.3 s: ticks at 0.30, 0.33, …, 1.98.
    assert_eq!(summary.mpc_ticks, 57);
    assert_eq!(
        driver_events(&sink),
        [
            "0.000: joint torques from outside the controller (step_torques)",
            "0.300: the controller drives the joints"
        ]
    );
    assert!(
        summary.distance_m > 0.3,
        "trotted only {:.3} m",
        summary.distance_m
    );
}
