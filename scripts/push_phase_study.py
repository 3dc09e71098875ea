#!/usr/bin/env python3
"""Writes studies/push_phase.toml: a 0.2 s push on the trunk during the 0.5 m/s trot at each
of 8 phases of the gait cycle, in four directions, for plain MPC (N = 10) with today's
defaults (measured contact, the swing feed-forward and lead) and on the gait clock without
them (the defaults before).

    scripts/push_phase_study.py > studies/push_phase.toml
"""

PERIOD = 0.3    # the trot's cycle (s)
START = 0.3     # the base scenario's gait start (s)
FIRST = 5.1     # the first push: 16 cycles after the gait starts, phase 0 of FR's stance
PHASES = 8

HEADER = f'''# Push recovery at every phase of the gait (written by scripts/push_phase_study.py): a
# 0.2 s push on the trunk during the 0.5 m/s randomised trot, starting at phase k/8 of the
# FR leg's cycle (k = 0..7; stance is phases 0-3, FR+RL are then on the ground, swing 4-7;
# t = {FIRST} + k * {PERIOD}/8 s), in four directions: left (+y) and right (-y) at 200 N
# (40 N s on the A1), forward at 300 N (60 N s) and backward at 200 N, scaled with the
# robot's mass. Plain MPC, N = 10, with today's defaults (`default`: measured contact, the
# swing feed-forward and lead) and on the gait clock without them (`clock`:
# `gait.contact = "schedule"`, `leg_dynamics.swing = false`, `swing.lead = 0`, the defaults
# before). 10 evaluation seeds (0-9) of the
# randomised start and observation noise; the base's random push and command jitter are
# off. Variants are named `<stack>_<direction>_p<k>`; scripts/push_phase_report.py writes
# the completed fraction per phase.
name = "push_phase"
base = "../scenarios/trot_randomized.toml"
seeds = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]

[set]
"randomize.pushes" = []
"randomize.command" = {{}}
"controller.kind" = "mpc"
'''

DIRECTIONS = [("left", 0.0, 200.0), ("right", 0.0, -200.0),
              ("forward", 300.0, 0.0), ("backward", -200.0, 0.0)]

STACKS = [("default", ""),
          ("clock", '"gait.contact" = "schedule", "leg_dynamics.swing" = false, '
                    '"swing.lead" = 0.0, ')]


def main():
    out = [HEADER]
    for stack, settings in STACKS:
        for direction, fx, fy in DIRECTIONS:
            for k in range(PHASES):
                t = round(FIRST + k * PERIOD / PHASES, 4)
                push = (f'"pushes" = [{{ t = {t}, duration = 0.2, force = [{fx}, {fy}, 0.0], '
                        'scale_with_mass = true }]')
                out.append(f'[[variants]]\nname = "{stack}_{direction}_p{k}"\n'
                           f'set = {{ {settings}{push} }}\n')
    print("\n".join(out))


if __name__ == "__main__":
    main()
