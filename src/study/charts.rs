//! A study's plots: one PNG per metric of `[plot] y` against the grid key `x`, one line per
//! combination of the other keys, each point the mean over seeds with its 95 % interval as
//! an error bar.

use std::collections::BTreeMap;

use super::gather::Row;
use super::metrics;
use super::plot;
use super::stats::spread;
use super::{Study, StudyError};

/// One series' values over seeds by x (keyed by x in millionths, to group equal x).
type Points = BTreeMap<i64, (f64, Vec<f64>)>;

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
    // One group of charts per value of the split key (or one group of all rows).
    let mut groups: Vec<(Option<&str>, Vec<&Row>)> = Vec::new();
    for row in rows {
        let v = study.plot.split.as_deref().and_then(|k| row.0.value(k));
        match groups.iter_mut().find(|(g, _)| *g == v) {
            Some((_, members)) => members.push(row),
            None => groups.push((v, vec![row])),
        }
    }
    for (group, members) in &groups {
        write_group(study, &x_key, *group, members)?;
    }
    Ok(())
}

fn write_group(
    study: &Study,
    x_key: &str,
    group: Option<&str>,
    rows: &[&Row],
) -> Result<(), StudyError> {
    let numeric = |v: &str| v.parse::<f64>().ok();
    let split = study.plot.split.as_deref();
    for metric in &study.plot.y {
        let Some(get) = metrics::by_name(metric) else {
            continue;
        };
        // series label -> x -> values over seeds, series in case order
        let mut series: Vec<(String, Points)> = Vec::new();
        for (case, summary) in rows.iter().copied() {
            let Some(x) = case.value(x_key).and_then(numeric) else {
                continue;
            };
            let label = case
                .values
                .iter()
                .filter(|(k, _)| k != x_key && k != "seed" && Some(k.as_str()) != split)
                .map(|(_, v)| v.trim_matches('"').to_string())
                .collect::<Vec<_>>()
                .join(" ");
            let at = match series.iter().position(|(l, _)| *l == label) {
                Some(i) => i,
                None => {
                    series.push((label, BTreeMap::new()));
                    series.len() - 1
                }
            };
            series[at]
                .1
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
            title: match group {
                Some(g) => format!("{} {g}: {metric} (95% CI)", study.name),
                None => format!("{}: {metric} (95% CI)", study.name),
            },
            x_label: x_key.to_string(),
            y_label: metric.clone(),
            lines,
        };
        let path = match group {
            Some(g) => study.out.join(format!("{metric}_{g}.png")),
            None => study.out.join(format!("{metric}.png")),
        };
        if let Err(message) = plot::write_png(&chart, &path) {
            if message != "nothing to plot" {
                return Err(StudyError::Write { path, message });
            }
        }
    }
    Ok(())
}
