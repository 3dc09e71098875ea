#!/usr/bin/env python3
"""The chosen barrier weights on the evaluation seeds (studies/qp_barrier_eval.toml).

Reads OUT/results.csv and writes OUT/report.md (and prints it): per controller and
horizon, the mean running cost with the exact QP and with the barrier weight τ the design
sweep chose (mean ± 95 % CI over seeds), their paired difference (negative = the barrier
helps), the interior-point iterations per tick of each, and the completed fraction in
brackets when < 1.

    scripts/qp_barrier_eval_report.py runs/studies/qp_barrier_eval
"""
import csv
import json
import os
import re
import sys
from collections import defaultdict

from studylib import completed, fmt, paired, spread, with_fraction, write_report


def main(out, doc=None):
    cost = defaultdict(dict)  # (controller, N, label) -> seed -> cost
    iters = defaultdict(dict)
    done = defaultdict(dict)
    tau = {}
    scaled = {}  # row name -> the controller whose exact QP it is compared with
    for r in csv.DictReader(open(os.path.join(out, "results.csv"))):
        c, label, n = re.fullmatch(r"(.+)_(exact|barrier|scaled)_N(\d+)", r["variant"]).groups()
        if label == "scaled":
            # The horizon-scaled weight: its own row, against the same controller's exact QP.
            scaled[f"{c}, τ = 5e-4 · N"] = c
            c, label = f"{c}, τ = 5e-4 · N", "barrier"
        key = (c, int(n), label)
        seed = int(r["seed"])
        cost[key][seed] = float(r["mean_running_cost"])
        iters[key][seed] = float(r["qp_iterations_mean"])
        done[key][seed] = r["status"] == "completed"
        if label == "barrier" and (c, int(n)) not in tau:
            record = json.load(open(os.path.join(out, "cases", r["case"], "summary.json")))
            tau[(c, int(n))] = record["scenario"]["controller"]["qp_barrier"]
    for row, c in scaled.items():
        for (c2, n, label) in list(cost):
            if c2 == c and label == "exact":
                for table in (cost, iters, done):
                    table[(row, n, "exact")] = table[(c, n, "exact")]
    seeds = sorted({s for v in cost.values() for s in v})
    lines = [f"# Exact QP against the chosen barrier, evaluation seeds ({len(seeds)} seeds, "
             f"{seeds[0]}–{seeds[-1]})", "",
             "Mean running cost per tick (mean ± 95 % CI); barrier − exact paired over seeds "
             "(negative = the barrier helps); interior-point iterations per tick.", "",
             "| controller | N | τ | exact | barrier | barrier − exact | iterations exact → barrier |",
             "|---|---|---|---|---|---|---|"]

    def cell(key):
        m, h, _ = spread(list(cost[key].values()))
        return with_fraction(fmt(m, h), completed(done[key]))

    for c in sorted({k[0] for k in cost}, key=lambda c: (not c.startswith("mpc"), c)):
        for n in sorted({k[1] for k in cost if k[0] == c}):
            ex, ba = cost[(c, n, "exact")], cost[(c, n, "barrier")]
            m, h, _ = paired(ba, ex)
            it = [sum(iters[(c, n, l)].values()) / len(iters[(c, n, l)]) for l in ("exact", "barrier")]
            t = tau.get((c, n))
            lines.append(f"| {c} | {n} | {t:g} | {cell((c, n, 'exact'))} | "
                         f"{cell((c, n, 'barrier'))} | {fmt(m, h)} | {it[0]:.2f} → {it[1]:.2f} |")
    write_report(out, lines, doc)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "runs/studies/qp_barrier_eval",
         sys.argv[2] if len(sys.argv) > 2 else None)
