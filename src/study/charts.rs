//! A study's plots: one PNG per metric of `[plot] y` against the grid key `x`, one line per
//! combination of the other keys, each point the mean over seeds with its 95 % interval as
//! an error bar.

use std::collections::BTreeMap;

use super::gather::Row;
use super::metrics;
use super::plot;
use super::stats::spread;
use super::{Study, StudyError};

/// Writes `OUT/<metric>.png` for every plotted metric.
pub(super) fn write_plots(study: &Study, rows: &[Row]) -> Result<(), StudyError> {
    let numeric = |v: &str| v.parse::<f64>().ok();
    let x_key = study.plot.x.clone().or_else(|| {
        study
            .axes
            .iter()
            .find(|(_, vals)| vals.len() > 1 && vals.iter().all(|v| numeric(v).is_some()))
            .map(|(k, _)| k.clone())
    });
    let Some(x_key) = x_key else { return Ok(()) };
    for metric in &study.plot.y {
        let Some(get) = metrics::by_name(metric) else {
            continue;
        };
        // series label -> x -> values over seeds
        let mut series: BTreeMap<String, BTreeMap<i64, (f64, Vec<f64>)>> = BTreeMap::new();
        for (case, summary) in rows {
            let Some(x) = case
                .values
                .iter()
                .find(|(k, _)| k == &x_key)
                .and_then(|(_, v)| numeric(v))
            else {
                continue;
            };
            let label = case
                .values
                .iter()
                .filter(|(k, _)| k != &x_key && k != "seed")
                .map(|(_, v)| v.trim_matches('"').to_string())
                .collect::<Vec<_>>()
                .join(" ");
            series
                .entry(label)
                .or_default()
                .entry((x * 1e6).round() as i64)
                .or_insert((x, Vec::new()))
                .1
                .push(get(summary).number());
        }
        let lines = series
            .into_iter()
            .map(|(label, pts)| {
                let (points, errors) = pts
                    .into_values()
                    .map(|(x, ys)| {
                        let s = spread(&ys);
                        ((x, s.mean), s.ci95)
                    })
                    .unzip();
                plot::Line {
                    label,
                    points,
                    errors,
                }
            })
            .collect();
        let chart = plot::Chart {
            title: format!("{}: {metric} (mean, 95% CI)", study.name),
            x_label: x_key.clone(),
            y_label: metric.clone(),
            lines,
        };
        let path = study.out.join(format!("{metric}.png"));
        if let Err(message) = plot::write_png(&chart, &path) {
            if message != "nothing to plot" {
                return Err(StudyError::Write { path, message });
            }
        }
    }
    Ok(())
}
