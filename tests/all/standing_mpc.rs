//! The MPC holds the A1 standing in MuJoCo for 10 s: CoM height within 1 cm of the
//! command, roll and pitch under 1°.

use crate::common;

use common::run::{assert_completed, run_scenario};

#[test]
fn mpc_stands_ten_seconds_level_at_the_commanded_height() {
    let (_, summary, sink) = run_scenario("stand", &[]);
    assert_completed(&summary, "stand");
    assert!((summary.sim_time_s - 10.0).abs() < 1e-6);
    // Every tick after the first 0.5 s.
    let ticks: Vec<_> = sink.ticks.iter().filter(|t| t.time >= 0.5).collect();
    assert!(ticks.len() > 300);
    for t in &ticks {
        let (z, z_cmd) = (t.x[2], t.x_des[2]);
        assert!(
            (z - z_cmd).abs() < 0.01,
            "t = {:.2}: CoM height {z:.4} vs command {z_cmd:.4}",
            t.time
        );
        assert!(
            t.x[3].abs().to_degrees() < 1.0,
            "t = {:.2}: roll {:.3}°",
            t.time,
            t.x[3].to_degrees()
        );
        assert!(
            t.x[4].abs().to_degrees() < 1.0,
            "t = {:.2}: pitch {:.3}°",
            t.time,
            t.x[4].to_degrees()
        );
    }
    assert_eq!(summary.solver_fallbacks, 0);
}
