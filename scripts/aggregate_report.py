#!/usr/bin/env python3
"""Any study's aggregate.csv as a results page: one row per cell (its grid keys and
variant), the completed fraction and, for every metric that is not zero everywhere, the
mean ± 95 % CI half-width over seeds as the study computed them.

    scripts/aggregate_report.py runs/studies/horizon [docs/results/horizon.md]
"""
import csv
import math
import os
import sys

from studylib import interval_text, num, write_report

METRICS = [
    ("mean_running_cost", "mean cost / tick", 1.0),
    ("rms_roll_deg", "RMS roll (°)", 1.0),
    ("rms_pitch_deg", "RMS pitch (°)", 1.0),
    ("rms_height_error_m", "RMS height error (mm)", 1e3),
    ("mean_forward_speed_mps", "forward speed (m/s)", 1.0),
    ("tracking_max_error", "worst tracking error (rel.)", 1.0),
    ("stance_without_contact_fraction", "stance without contact", 1.0),
    ("estimator_velocity_rms_mps", "estimator velocity RMS (m/s)", 1.0),
    ("solver_fallbacks", "fallbacks", 1.0),
]


def main(out, doc=None):
    rows = list(csv.DictReader(open(os.path.join(out, "aggregate.csv"))))
    if not rows:
        sys.exit(f"{out}/aggregate.csv has no rows")
    header = list(rows[0].keys())
    keys = header[: header.index("n")]
    metrics = [(m, label, s) for m, label, s in METRICS
               if f"{m}_mean" in header and any(num(r[f"{m}_mean"]) not in (0.0,) and
                                                math.isfinite(num(r[f"{m}_mean"])) for r in rows)]
    name = os.path.basename(os.path.normpath(out))
    seeds = max(int(r["n"]) for r in rows)
    lines = [f"# Study `{name}` ({seeds} seeds per cell; mean ± 95 % CI over seeds)", "",
             f"From `studies/{name}.toml`; rerun with `make study-{name}`.", "",
             "| " + " | ".join(keys) + " | completed | " + " | ".join(l for _, l, _ in metrics) + " |",
             "|" + "---|" * (len(keys) + 1 + len(metrics))]
    for r in rows:
        lines.append("| " + " | ".join(r[k] for k in keys) + f" | {num(r['completed_fraction']):.2f} | "
                     + " | ".join(interval_text(r, m, s) for m, _, s in metrics) + " |")
    write_report(out, lines, doc)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "runs/studies/horizon",
         sys.argv[2] if len(sys.argv) > 2 else None)
