//! Bad models and diverging simulations are errors that name the file or the object.

use nalgebra::Vector3;
use quadlab::plant::mujoco::MujocoPlant;
use quadlab::plant::PlantError;

const MJCF: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/mjcf");

fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("quadlab-test-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn a_missing_file_names_the_path() {
    let err = MujocoPlant::load("/nonexistent/robot.xml").err().unwrap();
    assert_eq!(
        err.to_string(),
        "MJCF file /nonexistent/robot.xml not found"
    );
}

#[test]
fn malformed_xml_names_the_file() {
    let dir = temp_dir("malformed");
    let path = dir.join("broken.xml");
    std::fs::write(
        &path,
        "<mujoco><worldbody><body name=\"trunk\"></worldbody></mujoco>",
    )
    .unwrap();
    let err = MujocoPlant::load(&path).err().unwrap();
    let msg = err.to_string();
    assert!(matches!(err, PlantError::Load { .. }), "{msg}");
    assert!(
        msg.starts_with(&format!("cannot load MJCF {}: ", path.display())),
        "{msg}"
    );
    assert!(
        msg.len() > format!("cannot load MJCF {}: ", path.display()).len() + 5,
        "MuJoCo's reason is included: {msg}"
    );
}

#[test]
fn a_model_without_fr_calf_joint_names_the_joint() {
    let dir = temp_dir("nocalf");
    let robot = std::fs::read_to_string(format!("{MJCF}/a1.xml")).unwrap();
    let renamed = robot.replace("FR_calf_joint", "FR_knee");
    assert_ne!(robot, renamed);
    std::fs::write(dir.join("a1.xml"), renamed).unwrap();
    std::fs::copy(format!("{MJCF}/scene_flat.xml"), dir.join("scene_flat.xml")).unwrap();
    let path = dir.join("scene_flat.xml");
    let err = MujocoPlant::load(&path).err().unwrap();
    assert_eq!(
        err.to_string(),
        format!("MJCF {}: no joint named `FR_calf_joint`", path.display())
    );
}

#[test]
fn a_leg_without_a_foot_and_a_missing_keyframe_are_named() {
    let dir = temp_dir("nosite");
    let robot = std::fs::read_to_string(format!("{MJCF}/a1.xml")).unwrap();
    // No site, no foot body, and the calf's foot geom does not collide: no rule finds it.
    std::fs::write(
        dir.join("nosite.xml"),
        robot
            .replace("<site name=\"RL_foot\"", "<site name=\"RL_toe\"")
            .replace("site=\"RL_foot\"/>", "site=\"RL_toe\"/>")
            .replace(
                "<geom name=\"RL_foot\" class=\"foot\"",
                "<geom name=\"RL_foot\" class=\"foot\" contype=\"0\" conaffinity=\"0\"",
            ),
    )
    .unwrap();
    let err = MujocoPlant::load(dir.join("nosite.xml")).err().unwrap();
    assert_eq!(
        err.to_string(),
        format!(
            "MJCF {}: no foot found for leg `RL`: tried a site `RL_foot`, a site `RL`, a body `RL_foot` and a colliding geom on the calf body `RL_calf`",
            dir.join("nosite.xml").display()
        )
    );
    // Without a `stand` key the model's only keyframe is the start; without any, it is
    // refused.
    std::fs::write(
        dir.join("crouch.xml"),
        robot.replace("<key name=\"stand\"", "<key name=\"crouch\""),
    )
    .unwrap();
    let plant = MujocoPlant::load(dir.join("crouch.xml")).unwrap();
    assert_eq!(plant.keyframe(), "crouch");
    let start = robot.find("  <keyframe>").unwrap();
    let end = robot.find("</keyframe>").unwrap() + "</keyframe>".len();
    std::fs::write(
        dir.join("nokey.xml"),
        format!("{}{}", &robot[..start], &robot[end..]),
    )
    .unwrap();
    let err = MujocoPlant::load(dir.join("nokey.xml")).err().unwrap();
    assert!(
        err.to_string().ends_with(
            "the model has no keyframe to start from; add one (e.g. <key name=\"stand\" qpos=\"…\"/>)"
        ),
        "{err}"
    );
}

#[test]
fn a_position_servo_without_a_force_range_is_rejected() {
    let dir = temp_dir("servo");
    let robot = std::fs::read_to_string(format!("{MJCF}/a1.xml")).unwrap();
    let servo = robot.replace(
        "<motor name=\"FL_thigh\" joint=\"FL_thigh_joint\" class=\"a1_motor\"/>",
        "<position name=\"FL_thigh\" joint=\"FL_thigh_joint\" kp=\"50\"/>",
    );
    assert_ne!(robot, servo);
    std::fs::write(dir.join("a1.xml"), servo).unwrap();
    let err = MujocoPlant::load(dir.join("a1.xml")).err().unwrap();
    assert!(
        err.to_string()
            .ends_with("the servo of joint `FL_thigh_joint` has no forcerange: it is the torque limit a torque-controlled leg needs"),
        "{err}"
    );
}

#[test]
fn a_diverging_simulation_is_an_error_not_a_silent_reset() {
    let mut plant = MujocoPlant::load(format!("{MJCF}/scene_flat.xml")).unwrap();
    let tau = [0.0; 12];
    for _ in 0..10 {
        plant.step_torques(&tau).unwrap();
    }
    plant.set_trunk_force(Vector3::new(1e300, 0.0, 1e300), Vector3::zeros());
    let mut result = Ok(());
    for _ in 0..10 {
        result = plant.step_torques(&tau);
        if result.is_err() {
            break;
        }
    }
    let err = result.expect_err("the blow-up is reported");
    match &err {
        PlantError::Diverged { time, warning, .. } => {
            assert!((*time - 0.02).abs() < 1e-9, "reported at t = {time}");
            assert!(warning.starts_with("mjWARN_BAD"), "{warning}");
        }
        other => panic!("unexpected error {other}"),
    }
    assert!(
        err.to_string()
            .starts_with("simulation diverged at t = 0.0200 s: MuJoCo warning mjWARN_BAD"),
        "{err}"
    );
}

#[test]
fn nan_torques_are_an_error() {
    let mut plant = MujocoPlant::load(format!("{MJCF}/scene_flat.xml")).unwrap();
    let mut tau = [0.0; 12];
    tau[7] = f64::NAN;
    let err = plant.step_torques(&tau).err().unwrap();
    assert_eq!(err.to_string(), "invalid joint torque: torque 7 is NaN");
}

/// Compiled models are kept for the process (`plant/mujoco/cache.rs`); a model edited on
/// disk, here its included robot file, is compiled again, and a fixed model comes back the
/// same after a broken version of it was refused.
#[test]
fn an_edited_model_is_compiled_again_not_taken_from_the_cache() {
    let dir = temp_dir("cache");
    let robot = std::fs::read_to_string(format!("{MJCF}/a1.xml")).unwrap();
    std::fs::write(dir.join("a1.xml"), &robot).unwrap();
    std::fs::copy(format!("{MJCF}/scene_flat.xml"), dir.join("scene_flat.xml")).unwrap();
    let path = dir.join("scene_flat.xml");
    assert_eq!(MujocoPlant::load(&path).unwrap().timestep(), 0.002);
    let slower = robot.replacen("timestep=\"0.002\"", "timestep=\"0.0025\"", 1);
    assert_ne!(slower, robot);
    std::fs::write(dir.join("a1.xml"), &slower).unwrap();
    assert_eq!(MujocoPlant::load(&path).unwrap().timestep(), 0.0025);
    let broken = robot.replacen("FR_calf_joint", "FR_knee", 1);
    std::fs::write(dir.join("a1.xml"), broken).unwrap();
    assert!(MujocoPlant::load(&path).is_err());
    std::fs::write(dir.join("a1.xml"), &robot).unwrap();
    assert_eq!(MujocoPlant::load(&path).unwrap().timestep(), 0.002);
}

/// Two seeds' rough fields under the same settings are different ground, and the cache
/// compiles each (its key hashes the field's heights): before, every case of a study after
/// the first walked on the first case's field, so a case fell or completed by its place in
/// the queue; the same field loaded twice gives the same trajectory.
#[test]
fn each_seeds_rough_field_is_its_own_model_in_the_cache() {
    let mut terrain: quadlab::plant::terrain::Terrain =
        toml::from_str("kind = \"rough\"\nrough_amplitude = 0.06\nstart = 0.0").unwrap();
    let path = format!("{MJCF}/scene_flat.xml");
    let run = |terrain: &quadlab::plant::terrain::Terrain| {
        let mut plant = MujocoPlant::load_with(&path, &Default::default(), terrain, None).unwrap();
        for k in 0..1500 {
            let tau = [if k % 200 < 100 { 3.0 } else { -3.0 }; 12];
            plant.step_torques(&tau).unwrap();
        }
        plant.state().clone()
    };
    terrain.resolve(1);
    let first = run(&terrain);
    let again = run(&terrain);
    assert_eq!(again.com_position, first.com_position);
    assert_eq!(again.joint_positions, first.joint_positions);
    terrain.resolve(2);
    let other = run(&terrain);
    assert_ne!(
        other.com_position, first.com_position,
        "seed 2's field is not seed 1's"
    );
}
