//! Models written the ways published quadrupeds are: the foot as a body `{leg}_foot`, as an
//! unnamed geom at the end of the calf, a keyframe with the feet below the floor, knees that
//! bend the other way. Each is authored here as a variant of `mjcf/a1.xml`.

use quadlab::model::legs;
use std::path::{Path, PathBuf};

use quadlab::plant::mujoco::{FootRule, MujocoPlant};
use quadlab::sim::SimOptions;
use quadlab::telemetry::memory::MemorySink;

use crate::common::run::{assert_completed, load_scenario};

const MJCF: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/mjcf");
const LEGS: [&str; 4] = ["FR", "FL", "RR", "RL"];

/// The A1 with `edit` applied, in a scene of its own; returns the scene.
fn variant(name: &str, edit: impl Fn(String) -> String) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("quadlab-feet-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let robot = std::fs::read_to_string(format!("{MJCF}/a1.xml")).unwrap();
    let edited = edit(robot.clone());
    assert_ne!(edited, robot, "the edit changed nothing");
    std::fs::write(dir.join("a1.xml"), edited).unwrap();
    std::fs::copy(format!("{MJCF}/scene_flat.xml"), dir.join("scene_flat.xml")).unwrap();
    dir.join("scene_flat.xml")
}

/// Removes every foot site and the touch sensors on them.
fn without_foot_sites(mut s: String) -> String {
    for leg in LEGS {
        s = s
            .replace(
                &format!(
                    "<site name=\"{leg}_foot\" pos=\"0 0 -0.2\" size=\"0.022\" rgba=\"0.9 0.4 0.1 0.5\"/>"
                ),
                "",
            )
            .replace(
                &format!("<touch name=\"{leg}_foot_force\" site=\"{leg}_foot\"/>"),
                "",
            );
    }
    s
}

fn run_on(
    scene: &Path,
    name: &str,
    overrides: &[&str],
) -> (quadlab::sim::metrics::Summary, MemorySink) {
    let scenario = load_scenario(name, overrides);
    let options = SimOptions {
        mjcf: Some(scene.to_path_buf()),
        ..Default::default()
    };
    let mut sink = MemorySink::default();
    let summary = quadlab::sim::run(&scenario, &options, &mut sink).unwrap();
    (summary, sink)
}

fn rules(scene: &Path) -> Vec<(FootRule, String)> {
    let mut plant = MujocoPlant::load(scene).unwrap();
    let info = plant.info().unwrap();
    info.feet
        .iter()
        .map(|f| (f.rule, f.point.clone()))
        .collect()
}

#[test]
fn an_unnamed_foot_geom_at_the_end_of_the_calf_is_the_foot_and_trots_as_the_site_does() {
    let scene = variant("calfgeom", |s| {
        let mut s = without_foot_sites(s);
        for leg in LEGS {
            s = s.replace(
                &format!("<geom name=\"{leg}_foot\" class=\"foot\""),
                "<geom class=\"foot\"",
            );
        }
        s
    });
    for (rule, point) in rules(&scene) {
        assert_eq!(rule, FootRule::CalfGeom);
        assert!(point.starts_with("geom `#"), "{point}");
    }
    // The geom's centre is where the site was: the same run, bit for bit.
    let (calf, _) = run_on(&scene, "trot", &["duration=6.0"]);
    assert_completed(&calf, "calf-geom feet");
    let scenario = load_scenario("trot", &["duration=6.0"]);
    let site = quadlab::sim::run(&scenario, &SimOptions::default(), &mut ()).unwrap();
    assert_eq!(calf.deterministic(), site.deterministic());
}

#[test]
fn a_foot_body_is_the_foot_and_trots() {
    let scene = variant("footbody", |s| {
        let mut s = without_foot_sites(s);
        for leg in LEGS {
            s = s.replace(
                &format!("<geom name=\"{leg}_foot\" class=\"foot\" pos=\"0 0 -0.2\"/>"),
                &format!("<body name=\"{leg}_foot\" pos=\"0 0 -0.2\"><geom name=\"{leg}_sole\" class=\"foot\"/></body>"),
            );
        }
        s
    });
    for ((rule, point), leg) in rules(&scene).into_iter().zip(LEGS) {
        assert_eq!(rule, FootRule::FootBody);
        assert_eq!(point, format!("geom `{leg}_sole`"));
    }
    let (summary, _) = run_on(&scene, "trot", &["duration=8.0"]);
    assert_completed(&summary, "foot-body feet");
    assert!(summary.distance_m > 3.0, "{} m", summary.distance_m);
    // The estimator needs a touch sensor on each foot; this model has none.
    let scenario = load_scenario("trot", &["duration=1.0", "estimator.kind=\"kf\""]);
    let options = SimOptions {
        mjcf: Some(scene.clone()),
        ..Default::default()
    };
    let err = quadlab::sim::run(&scenario, &options, &mut ())
        .unwrap_err()
        .to_string();
    assert!(
        err.ends_with("no `touch` sensor on a site of body `FR_foot` (leg FR)"),
        "{err}"
    );
}

#[test]
fn a_keyframe_with_the_feet_below_the_floor_is_raised_onto_it() {
    let scene = variant("sunk", |s| {
        s.replace("qpos=\"0 0 0.2687 ", "qpos=\"0 0 0.2300 ")
    });
    let plant = MujocoPlant::load(&scene).unwrap();
    let lift = plant.keyframe_lift();
    assert!((lift - 0.0387).abs() < 2e-3, "raised {lift} m");
    let soles = plant
        .state()
        .feet
        .iter()
        .map(|f| f.position.z - 0.02)
        .fold(f64::INFINITY, f64::min);
    assert!(soles.abs() < 1e-9, "lowest sole at {soles} m");
    let (summary, sink) = run_on(&scene, "trot", &["duration=4.0"]);
    assert_completed(&summary, "raised keyframe");
    let start = sink.events[0].1.to_string();
    assert!(
        start.ends_with(&format!(
            "from keyframe `stand` raised {:.1} cm so that its lowest foot rests on the floor",
            lift * 100.0
        )),
        "{start}"
    );
}

#[test]
fn knees_that_bend_the_other_way_stand_and_trot() {
    // The calf joint's range and the keyframe mirrored: the knee points backward.
    let scene = variant("reversed", |s| {
        s.replace(
            "<joint axis=\"0 1 0\" range=\"-2.6965 -0.9163\"/>",
            "<joint axis=\"0 1 0\" range=\"0.9163 2.6965\"/>",
        )
        .replace(
            "<joint axis=\"0 1 0\" range=\"-1.0472 4.1888\"/>",
            "<joint axis=\"0 1 0\" range=\"-4.1888 1.0472\"/>",
        )
        .replace(
            "qpos=\"0 0 0.2687 1 0 0 0 0 0.9 -1.8 0 0.9 -1.8 0 0.9 -1.8 0 0.9 -1.8\"",
            "qpos=\"0 0 0.2687 1 0 0 0 0 -0.9 1.8 0 -0.9 1.8 0 -0.9 1.8 0 -0.9 1.8\"",
        )
    });
    let plant = MujocoPlant::load(&scene).unwrap();
    let a1 = MujocoPlant::load(format!("{MJCF}/scene_flat.xml")).unwrap();
    for (mine, theirs) in plant.state().feet.iter().zip(&a1.state().feet) {
        // Mirrored about the knee: the same foot positions, the knee behind instead of ahead.
        assert!((mine.position - theirs.position).norm() < 1e-9);
    }
    let (stand, _) = run_on(&scene, "stand", &["duration=3.0"]);
    assert_completed(&stand, "reversed-knee stand");
    let (summary, _) = run_on(&scene, "trot", &["duration=8.0"]);
    assert_completed(&summary, "reversed-knee trot");
    assert!(summary.distance_m > 3.0, "{} m", summary.distance_m);
}

#[test]
fn a_keyframe_that_cannot_be_stood_on_is_replaced_by_a_stand_pose_from_the_model() {
    // The knees at +1.8 rad, outside the calf joints' range [−2.6965, −0.9163].
    let scene = variant("badkey", |s| {
        s.replace(
            "qpos=\"0 0 0.2687 1 0 0 0 0 0.9 -1.8 0 0.9 -1.8 0 0.9 -1.8 0 0.9 -1.8\"",
            "qpos=\"0 0 0.2687 1 0 0 0 0 0.9 1.8 0 0.9 1.8 0 0.9 1.8 0 0.9 1.8\"",
        )
    });
    let plant = MujocoPlant::load(&scene).unwrap();
    let start = plant.start_pose();
    assert_eq!(
        start.replaced.as_deref(),
        Some("it puts joint `FR_calf_joint` at 1.800 rad, outside its range [-2.6965, -0.9163]")
    );
    // Knees clamped into the range, each foot under its thigh joint, the soles on the floor.
    let state = plant.state();
    for (leg, foot) in state.feet.iter().enumerate() {
        assert!((state.joint_positions[legs::index(leg, legs::KNEE)] + 0.9163).abs() < 1e-9);
        assert!((foot.position.z - 0.02).abs() < 1e-9, "{}", foot.position.z);
    }
    let (stand, sink) = run_on(&scene, "stand", &["duration=3.0"]);
    assert_completed(&stand, "made stand pose");
    let event = sink.events[0].1.to_string();
    assert!(
        event.ends_with("from keyframe `stand` replaced by a stand pose made from the model (it puts joint `FR_calf_joint` at 1.800 rad, outside its range [-2.6965, -0.9163])"),
        "{event}"
    );
}
