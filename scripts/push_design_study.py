#!/usr/bin/env python3
"""Writes the design studies of three choices below the MPC, on design seeds 100-109 of the
0.5 m/s randomised trot (MPC, N = 10): a 0.2 s push at each of 8 phases of the gait in four
directions (left/right 200 N, forward 300 N, backward 200 N, scaled with the mass; the base's
random push and command jitter off) and its flat run (random push on); the threshold and
force-bound studies also 20 and 30 ms of compensated delay and 12/15 cm steps.

    scripts/push_design_study.py threshold > studies/contact_threshold.toml
    scripts/push_design_study.py error_gain > studies/push_design.toml
    scripts/push_design_study.py f_max > studies/f_max_design.toml
    scripts/push_design_study.py joint_speed > studies/joint_speed_design.toml
"""
import sys

# The pushes of studies/push_phase.toml: the same phases, directions and sizes.
from push_phase_study import DIRECTIONS, FIRST, PERIOD, PHASES

STUDIES = {
    "threshold": ("contact_threshold", '''# The feet's contact sensor threshold (`plant.contact_threshold`, scaled with the mass):
# 15 N (the default before), 10, 6 (three standard deviations of the 2 N foot-force noise)
# and 5 N, with measured contact (the default). Chosen before the force bound: at the
# bound of the time, `controller.f_max` = 150 N. Written by scripts/push_design_study.py.
# Read: completed fraction, mean_running_cost, stance_without_contact_fraction; the shipped
# `gaits` and `push` scenarios are studies/contact_threshold_gaits.toml and _push.toml.''',
        '"plant.contact_threshold" = [15.0, 10.0, 6.0, 5.0]', True, '"controller.f_max" = 150.0\n'),
    "error_gain": ("push_design", '''# The footholds' extra gain on the velocity error beyond a 0.3 m/s dead band
# (`footholds.error_gain`, 0 = off, the default) against pushes at every phase.
# At today's defaults (the 200 N force bound). Written by scripts/push_design_study.py; its
# page is scripts/push_design_report.py's.''',
        '"footholds.error_gain" = [0.0, 0.3, 0.35, 0.4]\n"footholds.error_deadband" = [0.3]',
        False, ""),
    "f_max": ("f_max_design", '''# The planner's normal force bound per foot (`controller.f_max`, scaled with the mass):
# 150 N (the paper's code, the default before), 175, 200 and 225 N. The A1's knee reaches
# its 33.5 N m limit at about 215 N of vertical foot force at the stand pose, so a larger
# bound plans forces the legs cannot give. Written by scripts/push_design_study.py.''',
        '"controller.f_max" = [150.0, 175.0, 200.0, 225.0]', True, ""),
    "joint_speed": ("joint_speed_design", '''# The largest joint speed the legs' damping and friction are compensated at
# (`leg_dynamics.max_joint_speed`, scaled with the leg): none (1000 rad/s, the default
# before), 30, 21 (the A1's motor speed) and 15 rad/s. On 20 design seeds (100-119): forward
# pushes fail in one or two seeds of ten, so ten seeds cannot tell the settings apart.
# Written by scripts/push_design_study.py; its page is scripts/push_design_report.py's.''',
        '"leg_dynamics.max_joint_speed" = [1000.0, 30.0, 21.0, 15.0]', True, "",
        list(range(100, 120))),
}


def main():
    name, comment, grid, extra, pinned, *seeds = STUDIES[sys.argv[1]]
    seeds = seeds[0] if seeds else list(range(100, 110))
    out = [f'''{comment}
name = "{name}"
base = "../scenarios/trot_randomized.toml"
seeds = {seeds}

[set]
"controller.kind" = "mpc"
{pinned}
[grid]
{grid}
''']
    variants = [("flat", "")]
    if extra:
        variants += [
            ("delay20ms", '"mismatch.latency_ticks" = 10, "controller.latency_s" = 0.02'),
            ("delay30ms", '"mismatch.latency_ticks" = 15, "controller.latency_s" = 0.03'),
            ("steps0.12", '"terrain.kind" = "steps", "terrain.steps_height" = 0.12'),
            ("steps0.15", '"terrain.kind" = "steps", "terrain.steps_height" = 0.15'),
        ]
    for direction, fx, fy in DIRECTIONS:
        for k in range(PHASES):
            t = round(FIRST + k * PERIOD / PHASES, 4)
            variants.append((f"{direction}_p{k}",
                             '"randomize.pushes" = [], "randomize.command" = {}, '
                             f'"pushes" = [{{ t = {t}, duration = 0.2, force = [{fx}, {fy}, 0.0], '
                             'scale_with_mass = true }]'))
    for v, s in variants:
        out.append(f'[[variants]]\nname = "{v}"\nset = {{ {s} }}\n')
    print("\n".join(out))


if __name__ == "__main__":
    main()
