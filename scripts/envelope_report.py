#!/usr/bin/env python3
"""The locomotion envelope (studies/envelope.toml): per controller and cell, the completed
fraction over seeds; for the speed cells also the velocity measured over the last 5 s of
the completed runs (mean ± 95 % CI) and how many of them are within 10 % of the command on
every commanded axis; for pushes, the largest force survived in every seed and in 90 % of them.

    scripts/envelope_report.py runs/studies/envelope
"""
import csv
import os
import re
import sys
from collections import defaultdict

from studylib import fmt, spread, write_report

CONTROLLERS = ["mpc", "rql", "mpc30"]

# (axis prefix in the variant name, table title, metric tracked over the last 5 s)
AXES = [("vx", "forward speed (m/s)", "tracking_vx_mps"),
        ("vy", "lateral speed (m/s)", "tracking_vy_mps"),
        ("yaw", "yaw rate in place (rad/s)", "tracking_yaw_rate_rps"),
        ("turn0.5_", "yaw rate at 0.5 m/s (rad/s)", "tracking_yaw_rate_rps"),
        ("turn1_", "yaw rate at 1.0 m/s (rad/s)", "tracking_yaw_rate_rps"),
        ("turn2_", "yaw rate at 2.0 m/s (rad/s)", "tracking_yaw_rate_rps"),
        ("pushy", "lateral push, 0.2 s (N)", None),
        ("pushx", "forward push, 0.2 s (N)", None),
        ("rough", "rough ground amplitude (m)", None),
        ("slope", "hill slope (°)", None),
        ("steps", "step height (m), with the stairs scenario's swing", None)]


def parse(variant):
    ctrl, rest = variant.split("_", 1)
    for axis, _, _ in AXES:
        m = re.fullmatch(re.escape(axis) + r"(-?[0-9.]+)", rest)
        if m:
            return ctrl, axis, float(m.group(1))
    raise ValueError(f"variant {variant}")


def largest_survived(runs, ctrl, axis, fraction):
    """The largest force whose cell completed in at least `fraction` of its seeds."""
    ok = [v for (c, a, v), rs in runs.items()
          if c == ctrl and a == axis
          and sum(r["status"] == "completed" for r in rs) >= fraction * len(rs)]
    return max(ok) if ok else None


def main(out, doc=None):
    runs = defaultdict(list)
    for r in csv.DictReader(open(os.path.join(out, "results.csv"))):
        runs[parse(r["variant"])].append(r)
    seeds = len(next(iter(runs.values())))
    lines = [f"# Locomotion envelope (MuJoCo, N = 10; MPC30: MPC at N = 30; {seeds} seeds of the"
             " randomised trot)", "",
             "Cells: completed fraction; for speeds, (the velocity over the last 5 s, mean ± 95 % CI"
             " over completed runs; k/n within 10 % on every commanded axis).", ""]
    for axis, label, metric in AXES:
        values = sorted({v for (_, a, v) in runs if a == axis})
        lines += [f"## {label}", "",
                  "| controller | " + " | ".join(f"{v:g}" for v in values) + " |",
                  "|---|" + "---|" * len(values)]
        for ctrl in CONTROLLERS:
            cells = []
            for v in values:
                rs = runs[(ctrl, axis, v)]
                done = [r for r in rs if r["status"] == "completed"]
                cell = f"{len(done) / len(rs):.1f}"
                if metric and done:
                    m, h, _ = spread([float(r[metric]) for r in done])
                    within = sum(float(r["tracking_max_error"] or "nan") <= 0.10 for r in done)
                    cell += f" ({fmt(m, h)}; {within}/{len(rs)})"
                cells.append(cell)
            lines.append(f"| {ctrl.upper()} | " + " | ".join(cells) + " |")
        lines.append("")
    lines += ["## Largest push survived (0.2 s, during the 0.5 m/s trot)", "",
              "| controller | lateral, every seed | lateral, ≥ 90 % of seeds "
              "| forward, every seed | forward, ≥ 90 % of seeds |", "|---|---|---|---|---|"]
    for ctrl in CONTROLLERS:
        cells = []
        for axis in ["pushy", "pushx"]:
            for fraction in [1.0, 0.9]:
                f = largest_survived(runs, ctrl, axis, fraction)
                cells.append("none" if f is None else f"{f:g} N ({f * 0.2:g} N·s)")
        lines.append(f"| {ctrl.upper()} | " + " | ".join(cells) + " |")
    write_report(out, lines, doc)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "runs/studies/envelope",
         sys.argv[2] if len(sys.argv) > 2 else None)
