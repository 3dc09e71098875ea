#!/usr/bin/env python3
"""The paper's claims against the ablation study (studies/ablation.toml), with intervals.

Reads OUT/results.csv (one row per case) and writes OUT/report.md (and prints it):
per plant, the mean running cost, RMS roll and completed fraction of every variant and
horizon (mean ± 95 % CI half-width over seeds, Student t), then each claim of the paper as
a paired comparison over seeds (every variant sees the same seeded perturbations).

    scripts/ablation_report.py runs/studies/ablation
"""
import csv
import sys
from collections import defaultdict

from studylib import aggregate, fmt, interval, spread, with_fraction, write_report

def main(out, doc=None):
    rows = list(csv.DictReader(open(f"{out}/results.csv")))
    by = {}
    for r in rows:
        key = (r["plant.kind"], r["variant"], int(r["controller.horizon"]), int(r["seed"]))
        by[key] = r
    plants = sorted({k[0] for k in by})
    variants = list(dict.fromkeys(r["variant"] for r in rows))
    horizons = sorted({k[2] for k in by})
    seeds = sorted({k[3] for k in by})

    def val(plant, variant, n, seed, metric):
        r = by.get((plant, variant, n, seed))
        if r is None or r[metric] == "":
            return float("nan")
        return float(r[metric])

    agg = aggregate(out, "plant.kind", "variant", "controller.horizon")

    def cell(plant, variant, n, metric):
        # The cell's mean and interval as the study computed them (aggregate.csv).
        return interval(agg.get((plant, variant, str(n))), metric)

    def paired(plant, a, na, b, nb, metric, op):
        return spread([op(val(plant, a, na, s, metric), val(plant, b, nb, s, metric)) for s in seeds])

    lines = [f"# Ablation: MPC vs RQL vs a frozen critic ({len(seeds)} seeds, mean ± 95 % CI)", ""]
    for plant in plants:
        lines += [f"## Plant `{plant}`", "",
                  "Mean running cost per MPC tick (completed fraction in brackets when < 1):", "",
                  "| variant | " + " | ".join(f"N = {n}" for n in horizons) + " |",
                  "|---|" + "---|" * len(horizons)]
        for v in variants:
            cells = []
            for n in horizons:
                m, h, frac = cell(plant, v, n, "mean_running_cost")
                cells.append(with_fraction(fmt(m, h), frac, 1))
            lines.append(f"| {v} | " + " | ".join(cells) + " |")
        lines += ["", "RMS roll (°):", "",
                  "| variant | " + " | ".join(f"N = {n}" for n in horizons) + " |",
                  "|---|" + "---|" * len(horizons)]
        for v in variants:
            lines.append(f"| {v} | " + " | ".join(fmt(*cell(plant, v, n, "rms_roll_deg")[:2]) for n in horizons) + " |")
        short = [n for n in horizons if n <= 3]
        long_n = max(horizons)
        ratio = lambda a, b: a / b
        diff = lambda a, b: a - b
        lines += ["", "Claims of the paper (RQL = `rql_from10`, the default; paired over seeds):", "",
                  "| claim | measured | holds? |", "|---|---|---|"]
        for n in short:
            m, h, _ = paired(plant, "mpc", n, "rql_from10", n, "mean_running_cost", ratio)
            lines.append(f"| mean running cost ~3× lower for RQL at N = {n} | MPC/RQL = {fmt(m, h)} | "
                         f"{'yes' if m - h > 2 else ('lower, not 3×' if m - h > 1 else 'no')} |")
        for n in short:
            m, h, _ = paired(plant, "mpc", n, "rql_from10", n, "rms_roll_deg", ratio)
            lines.append(f"| roll ~10× lower for RQL at N = {n} | MPC/RQL = {fmt(m, h)} | "
                         f"{'yes' if m - h > 5 else ('lower, not 10×' if m - h > 1 else 'no')} |")
        for n in short:
            m, h, _ = paired(plant, "rql_from10", n, "mpc", long_n, "mean_running_cost", diff)
            lines.append(f"| RQL at N = {n} beats MPC at N = {long_n} | RQL − MPC = {fmt(m, h)} | "
                         f"{'yes' if m + h < 0 else ('no (worse)' if m - h > 0 else 'not resolved')} |")
        m, h, _ = paired(plant, "mpc", long_n, "rql_from10", long_n, "mean_running_cost", ratio)
        lines.append(f"| alike at N = {long_n} | MPC/RQL = {fmt(m, h)} | "
                     f"{'yes' if abs(m - 1) < 0.15 and h < 0.3 else 'no'} |")
        lines += ["", "Learning vs the terminal weight it starts from (mean running cost; negative = learning helps):", "",
                  "| N | MPC − fixed10 (terminal weight) | rql_from10 − fixed10 (learning) | rql_from1 − fixed1 (learning) | best fixed |",
                  "|---|---|---|---|---|"]
        for n in horizons:
            t = paired(plant, "mpc", n, "fixed10", n, "mean_running_cost", diff)
            l10 = paired(plant, "rql_from10", n, "fixed10", n, "mean_running_cost", diff)
            l1 = paired(plant, "rql_from1", n, "fixed1", n, "mean_running_cost", diff)
            fixed = [v for v in variants if v.startswith("fixed")]
            best = min(fixed, key=lambda v: cell(plant, v, n, "mean_running_cost")[0]) if fixed else "—"
            lines.append(f"| {n} | {fmt(*t[:2])} | {fmt(*l10[:2])} | {fmt(*l1[:2])} | {best} |")
        lines.append("")
    write_report(out, lines, doc)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "runs/studies/ablation",
         sys.argv[2] if len(sys.argv) > 2 else None)
