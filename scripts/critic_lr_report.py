#!/usr/bin/env python3
"""Step-size sensitivity of the full and mlp critics (studies/critic_lr.toml).

Reads OUT/results.csv and writes OUT/report.md (and prints it): per condition, model and
Adam step size, the paired difference learning − frozen in mean running cost over seeds
(mean ± 95 % CI, Student t; negative = learning helps), with the completed fraction in
brackets when < 1.

    scripts/critic_lr_report.py runs/studies/critic_lr
"""
import csv
import os
import sys
from collections import defaultdict

from studylib import completed, fmt, paired, with_fraction, write_report

LR = "controller.critic.learning_rate"


def main(out, doc=None):
    cost = defaultdict(dict)  # (variant, N, lr) -> seed -> cost
    done = defaultdict(dict)
    for r in csv.DictReader(open(os.path.join(out, "results.csv"))):
        key = (r["variant"], int(r["controller.horizon"]), float(r[LR]))
        cost[key][int(r["seed"])] = float(r["mean_running_cost"])
        done[key][int(r["seed"])] = r["status"] == "completed"
    horizons = sorted({k[1] for k in cost})
    rates = sorted({k[2] for k in cost})
    lines = ["# Learning − frozen (1× start) by Adam step size (mean ± 95 % CI over seeds)", "",
             "| condition | model | step size | " + " | ".join(f"N = {n}" for n in horizons) + " |",
             "|---|---|---|" + "---|" * len(horizons)]
    for cond in ["nominal", "payload4"]:
        for model in ["full1", "mlp1"]:
            for lr in rates:
                cells = []
                for n in horizons:
                    a, b = cost[(f"{cond}_{model}", n, lr)], cost[(f"{cond}_fixed1", n, lr)]
                    m, h, _ = paired(a, b)
                    d = done[(f"{cond}_{model}", n, lr)]
                    cells.append(with_fraction(fmt(m, h), completed(d), 1))
                lines.append(f"| {cond} | {model} | {lr:g} | " + " | ".join(cells) + " |")
    write_report(out, lines, doc)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "runs/studies/critic_lr",
         sys.argv[2] if len(sys.argv) > 2 else None)
