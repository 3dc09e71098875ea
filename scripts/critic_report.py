#!/usr/bin/env python3
"""Does live learning adapt where a fixed terminal weight does not, and does a nonlinear
critic beat the diagonal one? (studies/critic.toml)

Reads OUT/results.csv and writes OUT/report.md (and prints it): per condition (nominal,
payload, latency, floor friction, rough ground) and horizon, the mean running cost of MPC, of the critic
frozen at 10×, 3× and 1×, of each critic model learning from 10× and 1×, and of the diagonal
critic with the settings studies/critic_design.toml chose (`design1`) (mean ± 95 % CI over
seeds, Student t; completed fraction in brackets when < 1), then the paired differences
(same seeds, same perturbations; negative = the first is better): learning − frozen for each
model, and the nonlinear models against the diagonal one; last, how much each mismatch
costs the frozen and the learning critics against the nominal robot; and the paper's claims
on the nominal robot (MPC/RQL is the mean over seeds of each seed's ratio).

    scripts/critic_report.py runs/studies/critic
"""
import csv
import os
import sys
from collections import defaultdict

from studylib import (aggregate, fmt, interval, paired as studylib_paired, spread,
                      with_fraction, write_report)

CONDITIONS = ["nominal", "payload4", "latency20ms", "latency20ms_comp", "floor_mu04", "rough3cm",
              "exact", "kf"]
# What each condition is compared with in the cost table: the nominal robot with the same
# observation model (`kf` replaces the white observation noise, so its baseline is `exact`).
BASELINE = {"kf": "exact"}
CONTROLLERS = ["mpc", "fixed10", "rql10", "full10", "mlp10", "fixed3", "fixed1", "rql1", "design1",
               "full1", "mlp1"]
# (first, second) pairs of the paired-difference tables: each learner against its frozen
# start, and the learners from 1× against the fixed 3× weight (chosen on other seeds by
# studies/ablation.toml) that they would have to find.
LEARNING = ([(f"{m}{s}", f"fixed{s}") for s in ("10", "1") for m in ("rql", "full", "mlp")]
            + [("design1", "fixed1")] + [(m, "fixed3") for m in ("rql1", "design1", "full1", "mlp1")])
MODELS = [(a + s, b + s) for s in ("10", "1") for a, b in (("full", "rql"), ("mlp", "rql"), ("mlp", "full"))]
LABEL = {"nominal": "nominal", "payload4": "4 kg payload", "latency20ms": "20 ms latency",
         "latency20ms_comp": "20 ms latency, compensated",
         "floor_mu04": "floor μ 0.4", "rough3cm": "rough ground ±3 cm",
         "exact": "true state, no observation noise", "kf": "Kalman filter on noisy sensors"}


def main(out, doc=None):
    cost = defaultdict(dict)  # (variant, N) -> seed -> mean running cost
    roll = defaultdict(dict)  # (variant, N) -> seed -> RMS roll (degrees)
    for r in csv.DictReader(open(os.path.join(out, "results.csv"))):
        key = (r["variant"], int(r["controller.horizon"]))
        cost[key][int(r["seed"])] = float(r["mean_running_cost"])
        roll[key][int(r["seed"])] = float(r["rms_roll_deg"])
    horizons = sorted({n for (_, n) in cost})
    lines = ["# Live learning vs a frozen critic under mismatch (mean ± 95 % CI over seeds)", ""]

    agg = aggregate(out, "variant", "controller.horizon")

    def cell(v, n):
        # The cell's mean and interval as the study computed them (aggregate.csv).
        m, h, frac = interval(agg.get((v, str(n))), "mean_running_cost")
        return with_fraction(fmt(m, h), frac)

    def paired(a, b, n):
        return studylib_paired(cost[(a, n)], cost[(b, n)])

    for c in CONDITIONS:
        lines += [f"## {LABEL[c]}", "", "| controller | " + " | ".join(f"N = {n}" for n in horizons) + " |",
                  "|---|" + "---|" * len(horizons)]
        for k in CONTROLLERS:
            lines.append(f"| {k} | " + " | ".join(cell(f"{c}_{k}", n) for n in horizons) + " |")
        lines += ["", "| learner − baseline | " + " | ".join(f"N = {n}" for n in horizons) + " |",
                  "|---|" + "---|" * len(horizons)]
        for learn, frozen in LEARNING:
            lines.append(f"| {learn} − {frozen} | " + " | ".join(
                fmt(*paired(f"{c}_{learn}", f"{c}_{frozen}", n)[:2]) for n in horizons) + " |")
        lines += ["", "| model − model | " + " | ".join(f"N = {n}" for n in horizons) + " |",
                  "|---|" + "---|" * len(horizons)]
        for a, b in MODELS:
            lines.append(f"| {a} − {b} | " + " | ".join(
                fmt(*paired(f"{c}_{a}", f"{c}_{b}", n)[:2]) for n in horizons) + " |")
        lines.append("")
    lines += ["## What each mismatch costs (mismatched − baseline, paired by seed; the baseline is "
              "the nominal robot, and for the Kalman filter the true state without observation noise)", "",
              "| condition | baseline | controller | " + " | ".join(f"N = {n}" for n in horizons) + " |",
              "|---|---|---|" + "---|" * len(horizons)]
    for c in CONDITIONS[1:]:
        base = BASELINE.get(c, "nominal")
        for k in ["mpc", "fixed10", "rql10", "full10", "mlp10", "fixed3", "design1"]:
            lines.append(f"| {LABEL[c]} | {base} | {k} | " + " | ".join(
                fmt(*paired(f"{c}_{k}", f"{base}_{k}", n)[:2]) for n in horizons) + " |")
    lines += claims(cost, roll)
    write_report(out, lines, doc)


def claims(cost, roll):
    """The paper's claims on the nominal robot, for its RQL (`rql10`) and the best learner
    (`design1`): ratios are the mean of each seed's MPC/RQL, differences are paired."""
    def ratio(a, b):
        return spread([a[s] / b[s] for s in a if s in b and b[s] > 0])

    rows = [("cost ~3× lower than MPC at N = 2", "MPC/RQL",
             lambda k: ratio(cost[("nominal_mpc", 2)], cost[(f"nominal_{k}", 2)])),
            ("roll ~10× lower than MPC at N = 2", "MPC/RQL",
             lambda k: ratio(roll[("nominal_mpc", 2)], roll[(f"nominal_{k}", 2)])),
            ("RQL at N = 2 beats MPC at N = 10", "RQL − MPC",
             lambda k: studylib_paired(cost[(f"nominal_{k}", 2)], cost[("nominal_mpc", 10)])),
            ("RQL at N = 3 beats MPC at N = 10", "RQL − MPC",
             lambda k: studylib_paired(cost[(f"nominal_{k}", 3)], cost[("nominal_mpc", 10)])),
            ("alike at N = 10", "MPC/RQL",
             lambda k: ratio(cost[("nominal_mpc", 10)], cost[(f"nominal_{k}", 10)]))]
    lines = ["", "## The paper's claims (nominal robot; MPC/RQL: mean of the seeds' ratios; "
             "RQL − MPC: paired by seed)", "",
             "| claim (paper) | measure | paper's RQL (rql10) | RQL γ_c 0.5 from 1× (design1) |",
             "|---|---|---|---|"]
    for claim, measure, f in rows:
        lines.append(f"| {claim} | {measure} | {fmt(*f('rql10')[:2])} | {fmt(*f('design1')[:2])} |")
    return lines


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "runs/studies/critic",
         sys.argv[2] if len(sys.argv) > 2 else None)
