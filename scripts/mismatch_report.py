#!/usr/bin/env python3
"""The mismatch study (studies/mismatch.toml) as tables.

Reads OUT/aggregate.csv (mean and 95 % CI half-width per cell, as the study computed them)
and OUT/results.csv (one row per case, for paired differences over the same seeds), and
writes OUT/report.md (and DOC, the results page, if given) and prints it.

    scripts/mismatch_report.py runs/studies/mismatch [docs/results/mismatch.md]
"""
import csv
import os
import sys
from collections import defaultdict

from studylib import interval_text, num, spread, write_report

METRICS = [
    ("mean_running_cost", "mean cost / tick", 1.0, 3),
    ("rms_roll_deg", "RMS roll (°)", 1.0, 2),
    ("rms_pitch_deg", "RMS pitch (°)", 1.0, 2),
    ("rms_height_error_m", "RMS height error (mm)", 1e3, 2),
    ("estimator_velocity_rms_mps", "estimator velocity RMS (m/s)", 1.0, 2),
]


def main(out, doc=None):
    agg = list(csv.DictReader(open(os.path.join(out, "aggregate.csv"))))
    rows = list(csv.DictReader(open(os.path.join(out, "results.csv"))))
    variants = list(dict.fromkeys(r["variant"] for r in agg))
    n_seeds = max(int(r["n"]) for r in agg)
    lines = [f"# Mismatch ({n_seeds} seeds of the randomised trot; mean ± 95 % CI)", "",
             "| condition | controller | payload (kg) | completed | "
             + " | ".join(label for _, label, _, _ in METRICS) + " |",
             "|---|---|---|---|" + "---|" * len(METRICS)]
    for v in variants:
        for r in agg:
            if r["variant"] != v:
                continue
            lines.append(f"| {v} | {r['controller.kind'].upper()} | {num(r['mismatch.payload_mass']):g} | "
                         f"{num(r['completed_fraction']):.2f} | "
                         + " | ".join(interval_text(r, m, s, d) for m, _, s, d in METRICS) + " |")
    # Paired: each condition against the nominal MuJoCo robot with the same noise model.
    by = defaultdict(dict)
    for r in rows:
        key = (r["variant"], r["controller.kind"], num(r["mismatch.payload_mass"]))
        by[key][r["seed"]] = num(r["mean_running_cost"])
    lines += ["", "Mean cost per tick, paired over seeds against its baseline (the same "
              "controller, payload and seeds): the condition's cost over the baseline's. The "
              "baseline of `kf` is `exact` (the true state without the base scenario's white "
              "observation noise, which the filter's sensor noise replaces); every other "
              "condition's is `mujoco` (the nominal robot, the same noise).", "",
              "| condition | baseline | controller | payload (kg) | ratio | difference |",
              "|---|---|---|---|---|---|"]
    for v in variants:
        base = "exact" if v == "kf" else "mujoco"
        if v == base:
            continue
        for (var, kind, payload), seeds in sorted(by.items()):
            if var != v or (base, kind, payload) not in by:
                continue
            ref = by[(base, kind, payload)]
            common = [s for s in seeds if s in ref]
            m, h, _ = spread([seeds[s] - ref[s] for s in common])
            b = sum(ref[s] for s in common) / max(len(common), 1)
            ratio = (b + m) / b if b else float("nan")
            lines.append(f"| {v} | {base} | {kind.upper()} | {payload:g} | {ratio:.2f}× | "
                         f"{m:+.3g} ± {h:.2g} |")
    write_report(out, lines, doc)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "runs/studies/mismatch",
         sys.argv[2] if len(sys.argv) > 2 else None)
