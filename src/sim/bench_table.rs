//! The table `quadlab bench` prints: every rate beside the raw step measured in the same
//! run, so the ratios stay comparable across machines and days.

use std::fmt::Write;
use std::path::Path;

use super::bench::BenchReport;

/// `report` as the text table `quadlab bench` prints (`mjcf`, `scenario` and `duration`
/// name what was run).
pub fn table(report: &BenchReport, mjcf: &Path, scenario: &str, duration: f64) -> String {
    let mut out = String::new();
    // Writing to a String cannot fail.
    macro_rules! row {
        ($($arg:tt)*) => { let _ = writeln!(out, $($arg)*); };
    }
    let raw = report.raw_steps_per_s;
    row!("raw MuJoCo step ({}, PD hold, state extraction): {raw:.0} steps/s = {:.1} µs/step = {:.0}x real time",
        mjcf.display(), 1e6 / raw, raw * report.timestep);
    row!(
        "closed loop, scenario `{}` ({} s simulated each):",
        scenario,
        duration
    );
    row!(
        "  {:>3}  {:>9}  {:>10}  {:>8}  {:>10}  {:>8}  {:>9}  {:>7}  {:>9}",
        "N",
        "estimate",
        "steps/s",
        "vs raw",
        "x realtime",
        "MPC ms",
        "MPC share",
        "IP it",
        "plant µs"
    );
    for l in &report.loops {
        row!(
            "  {:>3}  {:>9}  {:>10.0}  {:>8.3}  {:>10.1}  {:>8.3}  {:>8.1}%  {:>7.2}  {:>9.1}",
            l.horizon,
            l.estimator,
            l.steps_per_s,
            l.steps_per_s / raw,
            l.real_time_factor,
            l.mpc_ms,
            l.mpc_share * 100.0,
            l.qp_iterations,
            1e6 / raw
        );
    }
    if let Some(r) = &report.recording {
        row!(
            "recording (N = {}, {} s): telemetry off {:.3} s wall, Rerun sink on {:.3} s wall ({:+.0} %), {:.1} MB .rrd",
            r.horizon,
            duration,
            r.off_s,
            r.on_s,
            (r.on_s / r.off_s - 1.0) * 100.0,
            r.bytes as f64 / 1e6
        );
    }
    row!("RQL tick outside the loop (synthetic trot, full buffer; each learning block timed beside a frozen one):");
    row!(
        "  {:>3}  {:>8}  {:>10}  {:>11}  {:>16}  {:>17}  {:>13}",
        "N",
        "critic",
        "frozen µs",
        "learning µs",
        "learning/frozen",
        "pairs' quartiles",
        "IP it f / l"
    );
    for c in &report.critic_ticks {
        row!(
            "  {:>3}  {:>8}  {:>10.1}  {:>11.1}  {:>15.3}x  {:>8.3}–{:.3}x  {:>6.2} / {:.2}",
            c.horizon,
            c.model.name(),
            c.frozen_us,
            c.learning_us,
            c.ratio,
            c.ratio_quartiles.0,
            c.ratio_quartiles.1,
            c.qp_iterations.0,
            c.qp_iterations.1
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::critic::CriticModel;
    use crate::sim::critic_bench::CriticTickTime;

    #[test]
    fn the_table_gives_each_ratio_beside_its_baseline() {
        let report = BenchReport {
            raw_steps_per_s: 80_000.0,
            timestep: 0.002,
            loops: vec![],
            recording: None,
            critic_ticks: vec![CriticTickTime {
                model: CriticModel::Diagonal,
                horizon: 5,
                frozen_us: 18.0,
                learning_us: 20.5,
                ratio: 1.1341,
                ratio_quartiles: (1.07, 1.23),
                qp_iterations: (3.0, 3.0),
            }],
        };
        let t = table(&report, Path::new("scene.xml"), "trot", 10.0);
        assert!(t.starts_with("raw MuJoCo step (scene.xml, PD hold, state extraction): 80000 steps/s = 12.5 µs/step = 160x real time\n"), "{t}");
        let row = t.lines().last().unwrap();
        let cells: Vec<&str> = row.split_whitespace().collect();
        assert_eq!(
            cells,
            [
                "5",
                "diagonal",
                "18.0",
                "20.5",
                "1.134x",
                "1.070–1.230x",
                "3.00",
                "/",
                "3.00"
            ],
            "{t}"
        );
    }
}
