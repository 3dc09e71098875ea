#!/usr/bin/env python3
"""Writes studies/envelope.toml: one variant per controller and cell of the envelope.

    scripts/envelope_study.py > studies/envelope.toml
    scripts/envelope_study.py --clock > studies/envelope_clock.toml
    scripts/envelope_study.py --exact > studies/envelope_exact.toml

`--clock` writes the same envelope on the gait clock without the swing feed-forward and lead
(`gait.contact = "schedule"`, `leg_dynamics.swing = false`, `swing.lead = 0`: the defaults
before measured contact, the feed-forward and the lead became them).
`--exact` writes it with every controller's QP solved exactly (`controller.qp_barrier = 0`,
the default before the horizon-scaled barrier τ = 5e-4 · N).
"""
import sys

HEADER = '''# The locomotion envelope on the MuJoCo plant (written by scripts/envelope_study.py):
# completed fraction, and command tracking over the last 5 s, over 10 seeds of the
# randomised start and observation noise, for MPC and RQL (N = 10) and MPC at N = 30
# (`mpc30`), against the commanded
# speed (trot in place for 1 s, then the command, 15 s): forward/backward, lateral, yaw
# rate in place, and yaw rate at 0.5, 1.0 and 2.0 m/s; against a 0.2 s push on the trunk at
# t = 5 s during the 0.5 m/s trot (lateral and forward, in N); and against terrain during
# the 0.5 m/s trot: rough ground amplitude (m, scenarios/rough.toml's patch), hill slope
# (degrees, scenarios/slope.toml's hill) and step height (m, scenarios/stairs.toml's
# stairs and its stiffer swing). Variants are named `<controller>_<axis><value>`;
# `scripts/envelope_report.py OUT` writes the tables.
name = "envelope"
base = "../scenarios/trot_randomized.toml"
seeds = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]

# The seeds draw the start and the observation noise; the base's random push and command
# jitter are off, so each cell's push and command are the only ones.
[set]
"randomize.pushes" = []
"randomize.command" = {}
'''

WALK = '{ t = 0.0, vx = 0.0 }'



def cmd(vx=0.5, vy=0.0, yaw=0.0):
    return f'"commands" = [{WALK}, {{ t = 1.0, vx = {float(vx)}, vy = {float(vy)}, yaw_rate = {float(yaw)} }}]'


def push(fx, fy):
    return f'"pushes" = [{{ t = 5.0, duration = 0.2, force = [{float(fx)}, {float(fy)}, 0.0] }}]'


STAIRS_SWING = '"swing.kp" = 1000.0, "swing.kd" = 20.0, "swing.height" = 0.1'

CELLS = (
    [("vx", v, cmd(vx=v)) for v in [-1.5, -1.0, -0.5, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0]]
    + [("vy", v, cmd(vx=0.0, vy=v)) for v in [0.3, 0.5, 0.7, 1.0]]
    + [("yaw", v, cmd(vx=0.0, yaw=v)) for v in [1.0, 1.5, 2.0, 3.0]]
    + [("turn0.5_", v, cmd(vx=0.5, yaw=v)) for v in [1.0, 1.5, 2.0]]
    + [("turn1_", v, cmd(vx=1.0, yaw=v)) for v in [0.5, 1.0, 1.5]]
    + [("turn2_", v, cmd(vx=2.0, yaw=v)) for v in [0.5, 1.0]]
    + [("pushy", f, f"{cmd()}, {push(0, f)}") for f in [60, 100, 120, 150, 200, 250]]
    + [("pushx", f, f"{cmd()}, {push(f, 0)}") for f in [100, 200, 250, 300, 400]]
    + [("rough", a, f'{cmd()}, "terrain.kind" = "rough", "terrain.rough_amplitude" = {a}')
       for a in [0.01, 0.02, 0.03, 0.04, 0.05, 0.06]]
    + [("slope", d, f'{cmd()}, "terrain.kind" = "slope", "terrain.slope_deg" = {float(d)}, '
        '"terrain.slope_length" = 1.5') for d in [5, 10, 15, 20, 25]]
    + [("steps", h, f'{cmd()}, "terrain.kind" = "steps", "terrain.steps_height" = {h}, '
        f'{STAIRS_SWING}') for h in [0.04, 0.08, 0.12, 0.15]]
)

# (name in the variant, controller.kind, extra settings)
CONTROLLERS = [("mpc", "mpc", ""), ("rql", "rql", ""),
               ("mpc30", "mpc", '"controller.horizon" = 30, ')]


CLOCK = '''"gait.contact" = "schedule"
"leg_dynamics.swing" = false
"swing.lead" = 0.0
'''


def main():
    header = HEADER
    if "--clock" in sys.argv[1:]:
        header = (HEADER.replace('name = "envelope"', 'name = "envelope_clock"')
                  .replace("# The locomotion envelope on the MuJoCo plant",
                           "# The locomotion envelope on the gait clock without the swing feed-forward and\n"
                           "# lead (the defaults before), on the MuJoCo plant") + CLOCK)
    if "--exact" in sys.argv[1:]:
        header = (header.replace('name = "envelope"', 'name = "envelope_exact"')
                  .replace("# The locomotion envelope on the MuJoCo plant",
                           "# The locomotion envelope with the exact QP (`controller.qp_barrier = 0`, the default until\n"
                           "# the horizon-scaled barrier replaced it), on the MuJoCo plant")
                  + '"controller.qp_barrier" = 0.0\n')
    out = [header]
    for ctrl, kind, extra in CONTROLLERS:
        for axis, value, sets in CELLS:
            out.append(f'\n[[variants]]\nname = "{ctrl}_{axis}{value:g}"\n'
                       f'set = {{ "controller.kind" = "{kind}", {extra}{sets} }}\n')
    print("".join(out), end="")


if __name__ == "__main__":
    main()
