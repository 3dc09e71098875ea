//! Terrain (`[terrain]`): the shipped slope, stairs and rough scenarios complete on MuJoCo and
//! cross their feature; the feet rest where the leg stack's terrain query says the ground
//! is (the scene and the query agree); the rigid-body plant refuses uneven ground.

use quadlab::plant::terrain::Terrain;
use quadlab::scenario::Scenario;
use quadlab::sim::{run, SimOptions};
use quadlab::telemetry::{Sink, TickRecord};

/// Keeps the CoM height and, for every foot in contact, `(x, y, z)`.
#[derive(Default)]
struct Feet {
    com_z: Vec<f64>,
    contacts: Vec<[f64; 3]>,
}

impl Sink for Feet {
    fn tick(&mut self, r: &TickRecord) {
        self.com_z.push(r.state.com_position.z);
        for f in r
            .state
            .feet
            .iter()
            // Resting on a tread: loaded, the force within 45° of vertical (the scene's
            // μ = 0.8 bounds a tread's tangential force; a foot pressed against a riser's
            // face pushes mostly sideways and is not resting where the query is).
            .filter(|f| f.contact && f.force.z > 20.0 && f.force.xy().norm() <= f.force.z)
        {
            self.contacts
                .push([f.position.x, f.position.y, f.position.z]);
        }
    }
}

fn run_shipped(name: &str, overrides: &[&str]) -> (Scenario, quadlab::sim::metrics::Summary, Feet) {
    let path = format!("{}/scenarios/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let s = Scenario::load(&path, &o).unwrap();
    let mut feet = Feet::default();
    let summary = run(&s, &SimOptions::default(), &mut feet).unwrap();
    (s, summary, feet)
}

#[test]
fn slope_stairs_and_rough_ground_are_crossed_and_the_feet_land_on_the_ground() {
    // (scenario, top of the feature above the floor (m), what it is)
    for (name, top) in [
        ("slope", 1.5 * 10f64.to_radians().tan()),
        ("stairs", 0.24),
        ("rough", 0.0),
    ] {
        let (s, summary, feet) = run_shipped(name, &[]);
        assert_eq!(
            summary.status,
            quadlab::sim::metrics::Status::Completed,
            "{name}: {:?}",
            summary.reason
        );
        // Past the far end of the feature (slope and stairs end by x = 5.0, rough at 5.0).
        assert!(
            summary.final_position[0] > 5.5,
            "{name}: x = {:?}",
            summary.final_position
        );
        // The body went up with the ground: 0.25 m above its highest part, within 4 cm.
        let highest = feet.com_z.iter().copied().fold(0.0, f64::max);
        assert!(
            highest > top + 0.21,
            "{name}: highest CoM {highest:.3} m, top {top:.3} m"
        );
        // Every loaded foot rests on the ground the leg stack plans with: its height above
        // the terrain query is the same everywhere (the foot sphere's radius less the soft
        // contact's give under load: 0.5–1.2 cm on the flat, up to 2 cm on a ramp's edge) to
        // within 2.5 cm. Near a step's edge the sphere rests on either level within its
        // radius, so the level that fits best counts. A scene that disagreed with the query
        // by a step or a slope would spread it by centimetres.
        let mut terrain: Terrain = s.terrain.clone();
        terrain.resolve(s.seed);
        let above: Vec<f64> = feet
            .contacts
            .iter()
            .map(|[x, y, z]| {
                [
                    (0.0, 0.0),
                    (0.02, 0.0),
                    (-0.02, 0.0),
                    (0.0, 0.02),
                    (0.0, -0.02),
                ]
                .iter()
                .map(|(dx, dy)| z - terrain.height(x + dx, y + dy))
                .min_by(|a, b| (a - 0.01).abs().total_cmp(&(b - 0.01).abs()))
                .unwrap_or(f64::NAN)
            })
            .collect();
        let lo = above.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = above.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        assert!(
            lo > -0.005 && hi < 0.035 && hi - lo < 0.025,
            "{name}: loaded feet {lo:.4}…{hi:.4} m above the queried ground"
        );
    }
}

#[test]
fn the_rigid_body_plant_refuses_uneven_terrain() {
    let path = format!("{}/scenarios/slope.toml", env!("CARGO_MANIFEST_DIR"));
    let err = Scenario::load(&path, &["plant.kind=\"rigid_body\"".into()])
        .map(|_| ())
        .unwrap_err()
        .to_string();
    assert!(
        err.ends_with("`terrain.kind`: the rigid-body plant has flat ground only; uneven terrain needs plant.kind = \"mujoco\""),
        "{err}"
    );
}

#[test]
fn the_mujoco_scene_has_the_ground_the_terrain_query_gives() {
    use quadlab::plant::mujoco::MujocoPlant;
    use quadlab::plant::terrain::TerrainKind;
    // (kind, largest allowed difference): boxes are exact; the heightfield is triangulated
    // where the query interpolates bilinearly.
    for (kind, tolerance) in [
        (TerrainKind::Slope, 1e-9),
        (TerrainKind::Steps, 1e-9),
        (TerrainKind::Rough, 2e-3),
    ] {
        let mut t = Terrain::default();
        t.kind = kind;
        t.resolve(0);
        let mut plant = MujocoPlant::load_on("<shipped>/scene_flat.xml", &t).unwrap();
        let mut worst: f64 = 0.0;
        for i in 0..400 {
            let x = 1.0 + (i % 40) as f64 * 0.1 + 0.013;
            let y = -1.0 + (i / 40) as f64 * 0.2 + 0.007;
            let h = plant
                .surface_height(x, y)
                .expect("ground under every point");
            worst = worst.max((h - t.height(x, y)).abs());
        }
        assert!(
            worst <= tolerance,
            "{kind:?}: scene and query differ by {worst:e} m"
        );
    }
}

#[test]
fn the_recorded_heightfield_is_the_ground_the_robot_walks_on() {
    use quadlab::plant::mujoco::MujocoPlant;
    use quadlab::plant::terrain::TerrainKind;
    use quadlab::plant::visual::Shape;
    use quadlab::plant::Plant;
    let mut t = Terrain::default();
    t.kind = TerrainKind::Rough;
    t.resolve(0);
    let plant = MujocoPlant::load_on("<shipped>/scene_flat.xml", &t).unwrap();
    let visual = plant.visual();
    let geom = visual
        .geoms
        .iter()
        .find(|g| matches!(g.shape, Shape::Heightfield { .. }))
        .expect("the heightfield is drawn");
    let Shape::Heightfield {
        half_size,
        top,
        rows,
        cols,
        data,
    } = &geom.shape
    else {
        unreachable!()
    };
    // Vertex (r, c) at x = ±half_size[0] across columns, y across rows (row 0 at −y).
    let mut worst: f64 = 0.0;
    for r in (0..*rows).step_by(7) {
        for c in (0..*cols).step_by(5) {
            let x = geom.position.x + half_size[0] * (2.0 * c as f64 / (*cols - 1) as f64 - 1.0);
            let y = geom.position.y + half_size[1] * (2.0 * r as f64 / (*rows - 1) as f64 - 1.0);
            let z = geom.position.z + f64::from(data[r * cols + c]) * top;
            worst = worst.max((z - t.height(x, y)).abs());
        }
    }
    assert!(
        worst < 1e-5,
        "drawn vertices differ from the ground by {worst:e} m"
    );
}
