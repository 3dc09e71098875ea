#!/usr/bin/env python3
"""How exactly each QP is solved, against the closed loop: the interior-point tolerance
(studies/qp_tolerance.toml) or the log-barrier weight (studies/qp_barrier.toml).

Reads OUT/results.csv and writes OUT/report.md (and prints it): per controller and
horizon, the mean running cost at the default (tolerance 1e-6, barrier 0), then for each
other value the paired difference from it over seeds (mean ± 95 % CI, Student t; negative
= cheaper) and the mean interior-point iterations per tick, with the completed fraction in
brackets when < 1.

    scripts/qp_tolerance_report.py runs/studies/qp_tolerance
    scripts/qp_tolerance_report.py runs/studies/qp_barrier
"""
import csv
import os
import sys
from collections import defaultdict

from studylib import fmt, paired, spread, with_fraction, write_report

#: The swept key, its default and what the page calls it.
KNOBS = [("controller.qp_tolerance", 1e-6, "interior-point tolerance"),
         ("controller.qp_barrier", 0.0, "log-barrier weight τ")]


def main(out, doc=None):
    header = next(csv.reader(open(os.path.join(out, "results.csv"))))
    TOL, DEFAULT, what = next(k for k in KNOBS if k[0] in header)
    cost = defaultdict(dict)  # (variant, N, tol) -> seed -> cost
    iters = defaultdict(dict)
    done = defaultdict(dict)
    for r in csv.DictReader(open(os.path.join(out, "results.csv"))):
        key = (r["variant"], int(r["controller.horizon"]), float(r[TOL]))
        seed = int(r["seed"])
        cost[key][seed] = float(r["mean_running_cost"])
        iters[key][seed] = float(r["qp_iterations_mean"])
        done[key][seed] = r["status"] == "completed"
    variants = sorted({k[0] for k in cost})
    horizons = sorted({k[1] for k in cost})
    tols = sorted({k[2] for k in cost if k[2] != DEFAULT})
    seeds = sorted({s for c in cost.values() for s in c})
    lines = [f"# Mean running cost by {what} ({len(seeds)} seeds, "
             f"{seeds[0]}–{seeds[-1]})", "",
             f"Each other value: the paired difference from {DEFAULT:g} (mean ± 95 % CI), then the "
             "interior-point iterations per tick.", "",
             f"| controller | N | {DEFAULT:g} | " + " | ".join(f"{t:g}" for t in tols) + " |",
             "|---|---|---|" + "---|" * len(tols)]
    for v in variants:
        for n in horizons:
            base = cost[(v, n, DEFAULT)]
            m0, h0, _ = spread(list(base.values()))
            it0 = sum(iters[(v, n, DEFAULT)].values()) / len(base)
            cells = [f"{fmt(m0, h0)}, {it0:.2f} it"]
            for t in tols:
                c = cost[(v, n, t)]
                m, h, _ = paired(c, base)
                it = sum(iters[(v, n, t)].values()) / len(c)
                frac = sum(done[(v, n, t)].values()) / max(1, len(c))
                cells.append(with_fraction(f"{fmt(m, h)}, {it:.2f} it", frac, 1))
            lines.append(f"| {v} | {n} | " + " | ".join(cells) + " |")
    write_report(out, lines, doc)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "runs/studies/qp_tolerance",
         sys.argv[2] if len(sys.argv) > 2 else None)
