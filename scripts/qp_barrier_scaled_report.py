#!/usr/bin/env python3
"""One barrier weight for every horizon, τ = c · N (studies/qp_barrier_scaled.toml).

Reads OUT/results.csv and writes OUT/report.md (and prints it): per c and horizon, the
paired difference in mean running cost from the exact QP (c = 0) over seeds (mean ± 95 %
CI, Student t; negative = cheaper), with the completed fraction in brackets when < 1.

    scripts/qp_barrier_scaled_report.py runs/studies/qp_barrier_scaled
"""
import csv
import os
import re
import sys
from collections import defaultdict

from studylib import completed, fmt, paired, spread, with_fraction, write_report


def main(out, doc=None):
    cost = defaultdict(dict)  # (c, N) -> seed -> cost
    done = defaultdict(dict)
    for r in csv.DictReader(open(os.path.join(out, "results.csv"))):
        c, n = re.fullmatch(r"c(.+)_N(\d+)", r["variant"]).groups()
        cost[(float(c), int(n))][int(r["seed"])] = float(r["mean_running_cost"])
        done[(float(c), int(n))][int(r["seed"])] = r["status"] == "completed"
    cs = sorted({k[0] for k in cost})
    horizons = sorted({k[1] for k in cost})
    seeds = sorted({s for v in cost.values() for s in v})
    lines = [f"# MPC with τ = c · N against the exact QP ({len(seeds)} seeds, {seeds[0]}–{seeds[-1]})", "",
             "Mean running cost at c = 0, then for each c the paired difference from it (mean ± 95 % CI).", "",
             "| c | " + " | ".join(f"N = {n}" for n in horizons) + " |",
             "|---|" + "---|" * len(horizons)]
    for c in cs:
        cells = []
        for n in horizons:
            base, got = cost[(0.0, n)], cost[(c, n)]
            if c == 0.0:
                m, h, _ = spread(list(base.values()))
            else:
                m, h, _ = paired(got, base)
            cells.append(with_fraction(fmt(m, h), completed(done[(c, n)])))
        lines.append(f"| {c:g} | " + " | ".join(cells) + " |")
    write_report(out, lines, doc)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "runs/studies/qp_barrier_scaled",
         sys.argv[2] if len(sys.argv) > 2 else None)
