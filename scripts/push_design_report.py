#!/usr/bin/env python3
"""A design study of scripts/push_design_study.py (studies/contact_threshold.toml,
studies/f_max_design.toml, studies/push_design.toml, studies/joint_speed_design.toml) as a results page: per value of its grid key, the flat run's and
each condition's completed fraction, mean running cost and stance steps without sensed
contact, then the completed fraction of the pushes at each of the 8 phases.

    scripts/push_design_report.py runs/studies/contact_threshold [docs/results/contact_threshold.md]
"""
import csv
import os
import sys

from studylib import interval_text, num, write_report

PUSHES = [("left", "200 N left"), ("right", "200 N right"),
          ("forward", "300 N forward"), ("backward", "200 N backward")]
PHASES = 8


def main():
    out = sys.argv[1]
    doc = sys.argv[2] if len(sys.argv) > 2 else None
    rows = list(csv.DictReader(open(os.path.join(out, "aggregate.csv"))))
    header = list(rows[0].keys())
    # The grid key the study varies (a key with one value is a setting of all its cells).
    key = next(k for k in header[: header.index("n")]
               if k != "variant" and len({r[k] for r in rows}) > 1)
    values = list(dict.fromkeys(r[key] for r in rows))
    cell = {(r["variant"], r[key]): r for r in rows}
    name = os.path.basename(os.path.normpath(out))
    seeds = max(int(r["n"]) for r in rows)
    drawn = sorted({int(r["seed"]) for r in csv.DictReader(open(os.path.join(out, "results.csv")))})
    # A fraction of ten seeds has one decimal; of more, two.
    fd = 1 if seeds <= 10 else 2
    lines = [f"# Study `{name}`: `{key}` on design seeds", "",
             f"From `studies/{name}.toml` (written by `scripts/push_design_study.py`); rerun "
             f"with `make study-{name}`. The 0.5 m/s randomised trot, plain MPC N = 10, "
             f"{seeds} design seeds ({drawn[0]}–{drawn[-1]}) per cell; mean ± 95 % CI over seeds.", "",
             f"| `{key}` | condition | completed | mean cost / tick | stance without contact |",
             "|---|---|---|---|---|"]
    conditions = [v for v in dict.fromkeys(r["variant"] for r in rows)
                  if not any(v.startswith(p + "_p") for p, _ in PUSHES)]
    for v in values:
        for c in conditions:
            r = cell[(c, v)]
            lines.append(f"| {v} | {c} | {num(r['completed_fraction']):.2f} | "
                         f"{interval_text(r, 'mean_running_cost')} | "
                         f"{interval_text(r, 'stance_without_contact_fraction', digits=2)} |")
    lines += ["", "Pushes of 0.2 s at phase k/8 of the FR leg's 0.3 s cycle (FR and RL stand at "
              "0–3), completed fraction:", "",
              f"| `{key}` | push | " + " | ".join(f"p{k}" for k in range(PHASES))
              + " | worst | all |", "|---|---|" + "---|" * (PHASES + 2)]
    for v in values:
        for push, label in PUSHES:
            fr = [num(cell[(f"{push}_p{k}", v)]["completed_fraction"]) for k in range(PHASES)]
            lines.append(f"| {v} | {label} | " + " | ".join(f"{f:.{fd}f}" for f in fr)
                         + f" | {min(fr):.{fd}f} | {sum(fr) / len(fr):.{2 if fd == 1 else 3}f} |")
    write_report(out, lines, doc)


if __name__ == "__main__":
    main()
