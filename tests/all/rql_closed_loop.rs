//! RQL learns live, with no pre-training: on the rigid-body plant and on MuJoCo it stands
//! 10 s and trots 15 s at 0.5 m/s without falling, at N = 4 and N = 10.

use crate::common;
use quadlab::model::legs;

use common::run::{assert_completed, run_scenario};

#[test]
fn rql_stands_and_trots_on_both_plants() {
    for plant in ["mujoco", "rigid_body"] {
        for n in [4, 10] {
            let kind = "controller.kind=rql".to_string();
            let horizon = format!("controller.horizon={n}");
            let plant_kind = format!("plant.kind={plant}");
            let (_, stand, _) = run_scenario("stand", &[&kind, &horizon, &plant_kind]);
            assert_completed(&stand, &format!("RQL stand, {plant}, N = {n}"));
            assert!((stand.sim_time_s - 10.0).abs() < 1e-6);
            let (_, trot, sink) = run_scenario("trot", &[&kind, &horizon, &plant_kind]);
            assert_completed(&trot, &format!("RQL trot, {plant}, N = {n}"));
            assert!((trot.sim_time_s - 15.0).abs() < 1e-6);
            let after: Vec<_> = sink.ticks.iter().filter(|t| t.time >= 2.0).collect();
            let v = after.iter().map(|t| t.x[6]).sum::<f64>() / after.len() as f64;
            assert!(
                (v - 0.5).abs() < 0.15,
                "{plant}, N = {n}: mean speed {v:.3}"
            );
            // The critic learned: it updated every tick after the warm-up.
            let critic = trot.critic.as_ref().expect("RQL reports its critic");
            // One update per tick once the buffer holds the warm-up of 100 transitions.
            assert_eq!(critic.updates, trot.mpc_ticks - 100 - 1);
            // A sample from every tick but the first (it pairs a state with the command
            // that led to it), one transition per pair of samples, up to M = 500.
            assert_eq!(critic.buffer_fill, (trot.mpc_ticks - 2).min(500));
            assert!(critic.weights.iter().all(|w| w.is_finite() && *w >= 0.0));
        }
    }
}

#[test]
fn weights_are_saved_and_loaded_for_warm_starts() {
    let dir = std::env::temp_dir().join(format!("quadlab-rql-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let saved = dir.join("weights.json");
    let save = format!("controller.critic.save=\"{}\"", saved.display());
    let (_, cold, _) = run_scenario(
        "trot",
        &[
            "controller.kind=rql",
            "controller.horizon=4",
            "duration=6.0",
            &save,
        ],
    );
    assert_completed(&cold, "cold start");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&saved).unwrap()).unwrap();
    let weights: Vec<f64> = json["weights"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert_eq!(weights, cold.critic.as_ref().unwrap().weights);
    // A warm start from those weights runs, and its critic starts from them: with a warm-up
    // longer than the run the weights never change.
    let load = format!("controller.critic.load=\"{}\"", saved.display());
    let (_, warm, _) = run_scenario(
        "trot",
        &[
            "controller.kind=rql",
            "controller.horizon=4",
            "duration=3.0",
            &load,
            "controller.critic.warmup=400",
        ],
    );
    assert_completed(&warm, "warm start");
    assert_eq!(warm.critic.as_ref().unwrap().weights, weights);
    assert_eq!(warm.critic.as_ref().unwrap().updates, 0);
    // A malformed file is a clear error naming it.
    std::fs::write(&saved, "{\"weights\": [1, 2]}").unwrap();
    let path = format!("{}/scenarios/trot.toml", env!("CARGO_MANIFEST_DIR"));
    let scenario =
        quadlab::scenario::Scenario::load(&path, &["controller.kind=rql".into(), load.clone()])
            .unwrap();
    let err = quadlab::sim::run(&scenario, &quadlab::sim::SimOptions::default(), &mut ())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("critic.load")
            && err.contains(&saved.display().to_string())
            && err.contains("2 weights"),
        "{err}"
    );
}

/// The critic pairs each state with the command that led to it — the convention of the
/// actor's stages and terminal (`x̂ᵢ = Φ(x̂ᵢ₋₁, uᵢ)`, terminal `Q(x̂_N, u_N)`): the force
/// entries of the sample observed at tick k are Σ f − m g of tick k − 1's applied forces,
/// not of tick k's.
#[test]
fn the_critic_pairs_a_state_with_the_force_that_led_to_it() {
    use quadlab::sim::{SimOptions, Simulation};
    let scenario = common::run::load_scenario("trot", &["controller.kind=rql", "duration=1.5"]);
    let mut sink = ();
    let mut sim = Simulation::new(&scenario, &SimOptions::default(), &mut sink).unwrap();
    let total = |f: &quadlab::model::srb::Forces| -> [f64; 3] {
        std::array::from_fn(|k| (0..4).map(|leg| f[legs::index(leg, k)]).sum())
    };
    let (mut last_time, mut previous) = (f64::NAN, None::<[f64; 3]>);
    let (mut ticks, mut differs_from_current) = (0, 0);
    let mut weight = None::<f64>;
    while sim.step().unwrap().running() {
        let plan = sim.plan().unwrap();
        if plan.time == last_time {
            continue;
        }
        last_time = plan.time;
        let current = total(&plan.plan.forces[0]);
        let latest = sim.critic().unwrap().latest;
        match previous {
            None => assert!(latest.is_none(), "no sample before a command was applied"),
            Some(p) => {
                let z = latest.expect("a sample every tick after the first");
                assert_eq!([z[12], z[13]], [p[0], p[1]], "tick at {}", plan.time);
                // z's vertical entry is Σ f_z − m g with the planner's own m g.
                let mg = p[2] - z[14];
                assert!((mg - *weight.get_or_insert(mg)).abs() < 1e-9, "m g {mg}");
                differs_from_current += usize::from([z[12], z[13]] != [current[0], current[1]]);
                ticks += 1;
            }
        }
        previous = Some(current);
    }
    assert!(ticks >= 45, "{ticks} ticks");
    // The A1 of A1_FACTS.md: 12.45 kg in all.
    assert!(
        (weight.unwrap() - 12.45 * 9.81).abs() < 0.5,
        "m g = {:?}",
        weight
    );
    assert!(
        differs_from_current > ticks / 2,
        "{differs_from_current} of {ticks}"
    );
}
