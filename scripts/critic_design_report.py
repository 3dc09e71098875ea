#!/usr/bin/env python3
"""The diagonal critic's design knobs (studies/critic_design.toml).

Reads OUT/results.csv and the cases' summaries (their final critic weights) and writes
OUT/report.md (and DOC): the baselines per horizon; each knob's main effect (the mean over
the other knobs' settings of learning − its own frozen start, paired by seed); the learned
terminal scale (final weight / running-cost weight, median over the 15 features)
against γ_c and the floor; and, per start and horizon, the best settings and whether any
reaches the best fixed weight. These are design seeds: a setting chosen here is evaluated
on other seeds (studies/critic.toml's `nominal_design1`).

    scripts/critic_design_report.py runs/studies/critic_design [docs/results/critic_design.md]
"""
import csv
import json
import os
import sys
from collections import defaultdict

from studylib import fmt, spread, with_fraction, write_report

KNOBS = [("γ_c", 1), ("floor", 2), ("bound", 3), ("buffer", 4)]
LABEL = {"floor": "Q ≥ r floor on", "nofloor": "no floor", "blind": "w_max = 1e6 (unit-blind)",
         "unit": "30× running weight (unit-aware)", "b150": "150 transitions", "b500": "500 transitions"}


def main(out, doc=None):
    cost = defaultdict(dict)    # (variant, N) -> seed -> mean running cost
    done = defaultdict(list)
    scale = defaultdict(list)   # (variant, N) -> final terminal scale per seed
    running = None
    for r in csv.DictReader(open(os.path.join(out, "results.csv"))):
        key = (r["variant"], int(r["controller.horizon"]))
        cost[key][int(r["seed"])] = float(r["mean_running_cost"])
        done[key].append(r["status"] == "completed")
        s = json.load(open(os.path.join(out, "cases", r["case"], "summary.json")))
        c = s.get("critic")
        if c:
            if r["variant"] == "fixed1":
                running = c["weights"]
            scale[key].append(c["weights"])
    horizons = sorted({n for (_, n) in cost})
    learners = sorted({v for (v, _) in cost if v.startswith("from")})

    def geo(w):
        # The median over the 15 features of weight / running weight (without the floor
        # some weights reach 0, which a geometric mean would turn into 0).
        ratios = sorted(a / b for a, b in zip(w, running))
        return ratios[len(ratios) // 2]

    def cell(v, n):
        m, h, _ = spread(list(cost[(v, n)].values()))
        frac = sum(done[(v, n)]) / len(done[(v, n)])
        return with_fraction(fmt(m, h), frac)

    def paired(a, b, n):
        sa, sb = cost[(a, n)], cost[(b, n)]
        return [sa[s] - sb[s] for s in sa if s in sb]

    seeds = len(cost[("mpc", horizons[0])])
    lines = ["# The diagonal critic's knobs: γ_c, floor, bounds, buffer (design seeds)", "",
             f"Mean running cost per tick, mean ± 95 % CI over {seeds} design seeds (100-119) of the "
             "randomised trot; completed fraction in brackets when < 1. Learning variants are "
             "`from<start>_g<γ_c>_<floor>_<bound>_b<buffer>`.", "",
             "## Baselines", "", "| controller | " + " | ".join(f"N = {n}" for n in horizons) + " |",
             "|---|" + "---|" * len(horizons)]
    for v in ["mpc", "fixed1", "fixed3", "fixed10", "from1_g0.95_floor_blind_b500", "from10_g0.95_floor_blind_b500"]:
        name = {"from1_g0.95_floor_blind_b500": "from1, the defaults",
                "from10_g0.95_floor_blind_b500": "from10, the defaults"}.get(v, v)
        lines.append(f"| {name} | " + " | ".join(cell(v, n) for n in horizons) + " |")

    lines += ["", "## Main effects", "",
              "Learning − its own frozen start (paired by seed), averaged over every setting of the "
              "other knobs (negative = learning helps):", ""]
    for start in ("1", "10"):
        lines += [f"### from {start}×", "", "| knob | value | " + " | ".join(f"N = {n}" for n in horizons) + " |",
                  "|---|---|" + "---|" * len(horizons)]
        for knob, pos in KNOBS:
            values = sorted({v.split("_")[pos] for v in learners}, key=lambda x: (len(x), x))
            for val in values:
                cells = []
                for n in horizons:
                    vs = [v for v in learners if v.startswith(f"from{start}_") and v.split("_")[pos] == val]
                    diffs = defaultdict(list)
                    for v in vs:
                        for s, d in zip(cost[(v, n)], paired(v, f"fixed{start}", n)):
                            diffs[s].append(d)
                    m, h, _ = spread([sum(d) / len(d) for d in diffs.values()])
                    cells.append(fmt(m, h))
                lines.append(f"| {knob} | {LABEL.get(val, val.lstrip('g'))} | " + " | ".join(cells) + " |")
        lines.append("")

    lines += ["## What sets the learned terminal's scale", "",
              "Final weight / running-cost weight, median over the 15 features, median over "
              "seeds and the bound and buffer settings, N = " + str(horizons[0]) + " (1/(1 − γ_c) beside it):", "",
              "| γ_c | 1/(1 − γ_c) | from 1×, floor | from 1×, no floor | from 10×, floor | from 10×, no floor |",
              "|---|---|---|---|---|---|"]
    gammas = sorted({float(v.split("_")[1][1:]) for v in learners})
    for g in gammas:
        cells = []
        for start in ("1", "10"):
            for floor in ("floor", "nofloor"):
                vals = sorted(geo(w) for v in learners if v.startswith(f"from{start}_g{g}_{floor}_")
                              for w in scale[(v, horizons[0])])
                cells.append(f"{vals[len(vals) // 2]:.3g}" if vals else "—")
        lines.append(f"| {g} | {1 / (1 - g):.3g} | " + " | ".join(cells) + " |")

    lines += ["", "## Best settings, and whether learning from 1× reaches the best fixed weight", ""]
    for n in horizons:
        fixed = min(("fixed1", "fixed3", "fixed10"), key=lambda v: spread(list(cost[(v, n)].values()))[0])
        ranked = sorted((v for v in learners if v.startswith("from1_")),
                        key=lambda v: spread(list(cost[(v, n)].values()))[0])
        gap = {v: spread(paired(v, fixed, n))[:2] for v in ranked}  # (mean, half-width)
        reach = [v for v in ranked if gap[v][0] + gap[v][1] >= 0 and gap[v][0] - gap[v][1] <= 0]
        better = [v for v in ranked if gap[v][0] + gap[v][1] < 0]
        lines += [f"### N = {n}: best fixed weight {fixed} ({cell(fixed, n)})", "",
                  f"From 1×: {len(better)} of {len(ranked)} settings are better than {fixed} beyond the "
                  f"interval, {len(reach)} within it, the rest worse. The five best:", "",
                  f"| setting | cost | − {fixed} (paired) | − fixed1 (paired) | terminal scale |", "|---|---|---|---|---|"]
        for v in ranked[:5]:
            m, h = gap[v]
            m1, h1, _ = spread(paired(v, "fixed1", n))
            sc = sorted(geo(w) for w in scale[(v, n)])
            lines.append(f"| {v} | {cell(v, n)} | {fmt(m, h)} | {fmt(m1, h1)} | {sc[len(sc) // 2]:.3g} |")
        lines.append("")
    write_report(out, lines, doc)


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    main(*sys.argv[1:])
