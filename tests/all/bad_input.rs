//! Refused inputs: every class of bad value gets one clear line naming the key (or the MJCF
//! object) and the allowed range — at load, before anything runs — and never a panic.

use quadlab::plant::mujoco::MujocoPlant;
use quadlab::scenario::Scenario;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn refused(overrides: &[&str]) -> String {
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    Scenario::load(format!("{ROOT}/scenarios/trot.toml"), &o)
        .map(|_| String::from("accepted"))
        .unwrap_or_else(|e| e.to_string())
}

#[test]
fn out_of_range_and_non_finite_values_name_their_key() {
    let cases: &[(&str, &str)] = &[
        ("reference.max_acceleration=-1", "`reference.max_acceleration` = -1 is out of range (allowed: (0, 100] m/s²)"),
        ("reference.max_lead=nan", "`reference.max_lead` = NaN is out of range (allowed: (0, 10] m)"),
        ("reference.max_velocity_lead=0", "`reference.max_velocity_lead` = 0 is out of range (allowed: (0, 100] m/s)"),
        ("leg_dynamics.swing=1", "after overrides [\"leg_dynamics.swing=1\"]: invalid type: integer `1`, expected a boolean"),
        ("controller.critic.buffer=9223372036854775807", "`controller.critic.buffer` = 9223372036854775807 is out of range (allowed: [2, 1000000])"),
        ("controller.critic.hidden=[100, 0]", "`controller.critic.hidden` = [100, 0] is out of range (allowed: 1 to 8 layer widths in [1, 1024])"),
        ("controller.critic.learning_rate=0", "`controller.critic.learning_rate` = 0 is out of range (allowed: (0, 1])"),
        ("plant.contact_threshold=0", "`plant.contact_threshold` = 0 is out of range (allowed: (0, 1000] N)"),
        ("plant.contact_threshold=inf", "`plant.contact_threshold` = inf is out of range (allowed: (0, 1000] N)"),
        ("controller.qp_barrier=-1", "`controller.qp_barrier` = -1 is out of range (allowed: [0, 1])"),
        ("controller.qp_barrier_per_step=0.02", "`controller.qp_barrier_per_step` = 0.02 is out of range (allowed: [0, 0.01])"),
        ("controller.qp_barrier_per_step=nan", "`controller.qp_barrier_per_step` = NaN is out of range (allowed: [0, 0.01])"),
        ("controller.latency_s=-0.01", "`controller.latency_s` = -0.01 is out of range (allowed: [0, 1] s)"),
        ("commands=[{t = 0.0, gait = \"gallop\"}]", "`commands[0].gait` = \"gallop\" is out of range (allowed: one of stand, trot, pace, bound, walk, pronk)"),
        ("swing.lead=0.5", "`swing.lead` = 0.5 is out of range (allowed: [0, 0.1] s)"),
        ("swing.delay_margin=-0.5", "`swing.delay_margin` = -0.5 is out of range (allowed: [0, 10])"),
        ("gait.contact=\"sensor\"", "after overrides [\"gait.contact=\\\"sensor\\\"\"]: unknown variant `sensor`, expected `measured` or `schedule`"),
        ("leg_dynamics.friction_velocity=0", "`leg_dynamics.friction_velocity` = 0 is out of range (allowed: (0, 10] rad/s)"),
        ("leg_dynamics.stiffness=1", "unknown field `stiffness`, expected one of `compensate`, `swing`, `friction_velocity`, `joint_damping`, `max_joint_speed`"),
        ("terrain.slope_deg=45", "`terrain.slope_deg` = 45 is out of range (allowed: [-30, 30] °)"),
        ("terrain.kind=\"lava\"", "after overrides [\"terrain.kind=\\\"lava\\\"\"]: unknown variant `lava`, expected one of `flat`, `slope`, `steps`, `rough`"),
        ("controller.critic.w_max_relative=0", "`controller.critic.w_max_relative` = 0 is out of range (allowed: > 0, finite)"),
        ("controller.critic.batch=0", "`controller.critic.batch` = 0 is out of range (allowed: [1, 4096])"),
        ("controller.critic.model=\"cnn\"", "controller.critic: unknown variant `cnn`, expected one of `diagonal`, `full`, `mlp`"),
        ("controller.sqp_tolerance=nan", "`controller.sqp_tolerance` = NaN is out of range (allowed: > 0)"),
        ("commands=[{t = 0.0, vx = inf}]", "`commands[0].vx` = inf is out of range (allowed: [-5, 5] m/s)"),
        ("commands=[{t = 0.0, yaw_rate = nan}]", "`commands[0].yaw_rate` = NaN is out of range (allowed: [-5, 5] rad/s)"),
        ("pushes=[{t = 1.0, duration = 0.2, force = [nan, 0.0, 0.0]}]", "`pushes[0].force` = [NaN, 0.0, 0.0] is out of range (allowed: each finite, within ±10000 N)"),
        ("pushes=[{t = 1.0, duration = 0.2, force = [1.0, 0.0, 0.0], point = [inf, 0.0, 0.0]}]", "`pushes[0].point` = [inf, 0.0, 0.0] is out of range (allowed: each finite, within ±1 m)"),
        ("footholds.feedback_gain=nan", "`footholds.feedback_gain` = NaN is out of range (allowed: [0, 2] s)"),
        ("footholds.max_reach=0", "`footholds.max_reach` = 0 is out of range (allowed: (0, 1] m)"),
        ("leg_dynamics.joint_damping=-1", "`leg_dynamics.joint_damping` = -1 is out of range (allowed: [0, 1000] N·m·s/rad)"),
        ("leg_dynamics.max_joint_speed=0", "`leg_dynamics.max_joint_speed` = 0 is out of range (allowed: (0, 1000] rad/s)"),
        ("swing.kp=-3", "`swing.kp` = -3 is out of range (allowed: [0, 10000] N/m)"),
        ("gait.period=1e-9", "`gait.period` = 0.000000001 is out of range (allowed: [0.05, 10] s)"),
        ("controller.sqp_iterations=0", "`controller.sqp_iterations` = 0 is out of range (allowed: 1..=100)"),
        ("termination.min_height=inf", "`termination.min_height` = inf is out of range (allowed: [0, 1] m)"),
        ("mismatch.joint_damping_scale=-1", "`mismatch.joint_damping_scale` = -1 is out of range (allowed: [0, 100])"),
        ("mismatch.joint_friction_scale=nan", "`mismatch.joint_friction_scale` = NaN is out of range (allowed: [0, 100])"),
        ("mismatch.motor_speed_limit=0", "`mismatch.motor_speed_limit` = 0 is out of range (allowed: > 0)"),
        ("estimator.kind=\"ekf\"", "unknown variant `ekf`, expected `ground_truth` or `kf`"),
        ("estimator.noise.gyro=-0.1", "`estimator.noise.gyro` = -0.1 is out of range (allowed: [0, 10] rad/s)"),
        ("estimator.noise.accelerometer_bias=[0.0, 0.0, inf]", "`estimator.noise.accelerometer_bias` = [0.0, 0.0, inf] is out of range (allowed: each within ±100 m/s²)"),
        ("estimator.kf.measurement_velocity=0", "`estimator.kf.measurement_velocity` = 0 is out of range (allowed: (0, 1000])"),
        ("estimator.kf.trust_window=0.7", "`estimator.kf.trust_window` = 0.7 is out of range (allowed: [0, 0.5])"),
    ];
    for (o, expected) in cases {
        let got = refused(&[o]);
        assert!(
            got.ends_with(expected),
            "--set {o}:\n  got      {got}\n  expected …{expected}"
        );
        assert!(got.starts_with("scenario "), "{got}");
    }
}

#[test]
fn the_riccati_solver_refuses_the_friction_cone() {
    let got = refused(&[
        "controller.solver=\"riccati\"",
        "controller.friction=\"cone\"",
    ]);
    assert!(
        got.ends_with(
            "`controller.solver` = \"riccati\" is out of range (allowed: \"clarabel\" or \"auto\" with friction = \"cone\" (riccati knows only the pyramid))"
        ),
        "{got}"
    );
    assert!(refused(&["controller.solver=\"fast\""])
        .ends_with("unknown variant `fast`, expected one of `auto`, `riccati`, `clarabel`"));
}

#[test]
fn a_duration_shorter_than_one_step_is_refused_before_running() {
    let s = Scenario::load(
        format!("{ROOT}/scenarios/trot.toml"),
        &[
            "duration=0.001".into(),
            format!("plant.mjcf={ROOT}/mjcf/scene_flat.xml"),
        ],
    )
    .unwrap();
    let e = quadlab::sim::run(&s, &Default::default(), &mut ())
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "duration = 0.001 s is shorter than one plant timestep (0.002 s)"
    );
}

/// The shipped robot with one textual change, as a file.
fn mutated(name: &str, from: &str, to: &str) -> std::path::PathBuf {
    let a1 = std::fs::read_to_string(format!("{ROOT}/mjcf/a1.xml")).unwrap();
    let scene = std::fs::read_to_string(format!("{ROOT}/mjcf/scene_flat.xml")).unwrap();
    assert!(
        a1.contains(from) || scene.contains(from),
        "`{from}` is not in the model"
    );
    let dir = std::env::temp_dir().join(format!("quadlab-bad-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("a1.xml"), a1.replacen(from, to, 1)).unwrap();
    std::fs::write(dir.join("scene.xml"), scene.replacen(from, to, 1)).unwrap();
    dir.join("scene.xml")
}

#[test]
fn mjcf_properties_the_plant_relies_on_are_checked_at_load() {
    let scene = std::fs::read_to_string(format!("{ROOT}/mjcf/scene_flat.xml")).unwrap();
    let a1 = std::fs::read_to_string(format!("{ROOT}/mjcf/a1.xml")).unwrap();
    let motor = a1
        .lines()
        .find(|l| l.contains("<motor"))
        .unwrap()
        .trim()
        .to_string();
    let check = |name: &str, from: &str, to: &str, expected: &str| {
        let path = mutated(name, from, to);
        let e = MujocoPlant::load(&path)
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default();
        assert!(e.contains(expected), "{name}: {e}");
    };
    if scene.contains("timestep=\"0.002\"") || a1.contains("timestep=\"0.002\"") {
        check(
            "ts0",
            "timestep=\"0.002\"",
            "timestep=\"0\"",
            "option timestep = 0 s must be in (0, 0.1]",
        );
        check(
            "tsneg",
            "timestep=\"0.002\"",
            "timestep=\"-0.002\"",
            "must be in (0, 0.1]",
        );
    }
    // A motor with its range removed: no torque limit at all.
    let unlimited = motor.replace(
        "ctrlrange=\"-33.5 33.5\" ctrllimited=\"true\"",
        "ctrllimited=\"false\"",
    );
    assert_ne!(unlimited, motor);
    check("unlimited", &motor, &unlimited, "has no torque limit");
    // A negative gear gives a valid (reordered) range, not a panic.
    if motor.contains("gear=") {
        let path = mutated("gear", "gear=\"1\"", "gear=\"-1\"");
        let plant = MujocoPlant::load(&path).unwrap();
        let [lo, hi] = plant.torque_limits()[0];
        assert!(lo < 0.0 && hi > 0.0 && lo < hi, "[{lo}, {hi}]");
    }
}

/// MuJoCo uses the larger of two geoms' friction: a floor (or foot) friction below the other
/// side's would change nothing, so it is refused; set together, both apply.
#[test]
fn a_friction_mismatch_that_cannot_act_is_refused() {
    use quadlab::plant::mismatch::Mismatch;
    let scene = format!("{ROOT}/mjcf/scene_flat.xml");
    let load = |floor_friction, foot_friction| {
        let m = Mismatch {
            floor_friction,
            foot_friction,
            ..Mismatch::default()
        };
        MujocoPlant::load_with(&scene, &m, &Default::default(), None).map(|_| ())
    };
    let e = load(Some(0.4), None).unwrap_err().to_string();
    assert_eq!(
        e,
        "invalid mismatch: `floor_friction` = 0.4 has no effect: MuJoCo uses the larger of two geoms' friction and the feet's is 0.8; set both `floor_friction` and `foot_friction`"
    );
    let e = load(None, Some(0.4)).unwrap_err().to_string();
    assert!(e.contains("`foot_friction` = 0.4 has no effect"), "{e}");
    load(Some(0.4), Some(0.4)).expect("floor and feet at 0.4 together are accepted");
}
