#!/usr/bin/env python3
"""The locomotion envelope (studies/envelope.toml): completed fraction over seeds per
controller and command or push, with the mean measured velocity (whole run, standing start
and acceleration included, so below the command even when tracked) as mean ± 95 % CI.

    scripts/envelope_report.py runs/studies/envelope
"""
import csv
import os
import re
import sys
from collections import defaultdict

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ablation_report import fmt, spread  # noqa: E402

AXES = [("vx", "forward speed (m/s)", "mean_forward_speed_mps"),
        ("vy", "lateral speed (m/s)", "mean_lateral_speed_mps"),
        ("yaw", "yaw rate at 0.5 m/s (rad/s)", "mean_yaw_rate_rps"),
        ("pushy", "lateral push, 0.2 s (N)", None),
        ("pushx", "forward push, 0.2 s (N)", None),
        ("rough", "rough ground amplitude (m)", None),
        ("slope", "hill slope (°)", None),
        ("steps", "step height (m), with the stairs scenario's swing", None)]


def main(out):
    runs = defaultdict(list)
    for r in csv.DictReader(open(os.path.join(out, "results.csv"))):
        m = re.fullmatch(r"(mpc|rql)_([a-z]+)(-?[0-9.]+)", r["variant"])
        runs[(m.group(1), m.group(2), float(m.group(3)))].append(r)
    lines = ["# Locomotion envelope (MuJoCo, N = 10, 10 seeds of the randomised trot)", ""]
    for axis, label, metric in AXES:
        values = sorted({v for (_, a, v) in runs if a == axis})
        lines += [f"## {label}", "",
                  "| controller | " + " | ".join(f"{v:g}" for v in values) + " |",
                  "|---|" + "---|" * len(values)]
        for ctrl in ["mpc", "rql"]:
            cells = []
            for v in values:
                rs = runs[(ctrl, axis, v)]
                done = sum(r["status"] == "completed" for r in rs) / len(rs)
                cell = f"{done:.1f}"
                if metric:
                    ok = [float(r[metric]) for r in rs if r["status"] == "completed"]
                    if ok:
                        m, h, _ = spread(ok)
                        cell += f" ({fmt(m, h)})"
                cells.append(cell)
            lines.append(f"| {ctrl.upper()} | " + " | ".join(cells) + " |")
        lines.append("")
    text = "\n".join(lines) + "\n"
    open(os.path.join(out, "report.md"), "w").write(text)
    print(text)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "runs/studies/envelope")
