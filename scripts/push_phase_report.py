#!/usr/bin/env python3
"""Push recovery at every phase of the gait (studies/push_phase.toml): per stack and push,
the fraction of seeds that complete the run for each of the 8 push phases, and the worst.

    scripts/push_phase_report.py runs/studies/push_phase [docs/results/push_phase.md]
"""
import re
import sys

from studylib import aggregate, num, write_report

STACKS = [("default", "today's defaults (measured contact, swing feed-forward and lead)"),
          ("clock", "the gait clock without them (the defaults before)")]
PUSHES = [("left", "200 N left (+y)"), ("right", "200 N right (−y)"),
          ("forward", "300 N forward"), ("backward", "200 N backward")]
PHASES = 8


def main():
    out = sys.argv[1]
    doc = sys.argv[2] if len(sys.argv) > 2 else None
    cells = aggregate(out, "variant")
    lines = ["# Study `push_phase`: a 0.2 s push at each phase of the trot", "",
             "From `studies/push_phase.toml` (written by `scripts/push_phase_study.py`); "
             "rerun with `make study-push_phase`. The 0.5 m/s randomised trot, plain MPC "
             "N = 10, 10 evaluation seeds (0–9); each cell is the fraction of seeds that "
             "complete the 15 s run. Phase k/8 is of the FR leg's 0.3 s cycle: FR and RL "
             "are in stance at phases 0–3 and swing at 4–7.", ""]
    for stack, title in STACKS:
        lines += [f"## {title} (`{stack}`)", "",
                  "| push | " + " | ".join(f"p{k}" for k in range(PHASES)) + " | worst | all |",
                  "|---|" + "---|" * (PHASES + 2)]
        for push, label in PUSHES:
            fr = []
            for k in range(PHASES):
                row = cells.get((f"{stack}_{push}_p{k}",))
                fr.append(num(row["completed_fraction"]) if row else float("nan"))
            lines.append(f"| {label} | " + " | ".join(f"{f:.1f}" for f in fr)
                         + f" | {min(fr):.1f} | {sum(fr) / len(fr):.2f} |")
        lines.append("")
    write_report(out, lines, doc)


if __name__ == "__main__":
    main()
