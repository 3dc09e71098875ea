"""quadlab from Python: SRB MPC and roll-out Q-learning against a MuJoCo Unitree A1.

The simulation is the Rust harness itself (the `quadlab._quadlab` extension), so a Python
loop runs at the CLI's speed and reproduces its runs bit for bit::

    import quadlab
    quadlab.scenarios()                                   # the shipped scenarios
    summary = quadlab.run("trot", overrides={"controller.horizon": 4})
    with quadlab.Simulation("trot_randomized", seed=3) as sim:
        while sim.tick():                                 # one planner tick at a time
            x = sim.state["com_position"]
        summary = sim.finish()

Bad input raises `ValueError` with the CLI's message.
"""
import json
import math
import threading
from typing import Any, Mapping, Optional

import numpy as np

from . import _quadlab

MUJOCO_VERSION: str = _quadlab.MUJOCO_VERSION
#: Entries of the critic's coordinates `z = [x − x_des; Σ f − m g]`.
NZ = 15

#: Joints, leg-major in quadlab's (and the MJCF's) order FR, FL, RR, RL; hip, thigh, calf.
NJOINTS = 12
#: quadlab's leg order (`state["foot_positions"]` rows, the torques' legs).
LEGS = ("FR", "FL", "RR", "RL")

__all__ = ["scenarios", "run", "study", "Simulation", "MUJOCO_VERSION", "NZ", "NJOINTS", "LEGS"]


def _literal(value: Any) -> str:
    """A Python value as the TOML literal of a `--set key=value` override."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        if not math.isfinite(value):
            raise ValueError(f"override value {value!r} is not finite")
        return repr(float(value))
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, (list, tuple, np.ndarray)):
        return "[" + ", ".join(_literal(v) for v in value) + "]"
    if isinstance(value, Mapping):
        return "{ " + ", ".join(f"{json.dumps(str(k))} = {_literal(v)}" for k, v in value.items()) + " }"
    raise ValueError(f"override value {value!r} has an unsupported type {type(value).__name__}")


def _overrides(overrides: Optional[Mapping[str, Any]], seed: Optional[int] = None) -> list:
    out = [f"{k}={_literal(v)}" for k, v in (overrides or {}).items()]
    if seed is not None:
        out.append(f"seed={int(seed)}")
    return out


def scenarios() -> list:
    """The names of the shipped scenarios (`quadlab run NAME`)."""
    return list(_quadlab.scenarios())


def run(scenario: str, overrides: Optional[Mapping[str, Any]] = None, out: Optional[str] = None,
        seed: Optional[int] = None, mjcf: Optional[str] = None) -> dict:
    """Runs `scenario` (a shipped name or a file) to its end and returns its summary.

    `overrides` are the CLI's `--set` keys (`{"controller.horizon": 4}`); with `out`, writes
    `out/summary.json` and `out/recording.rrd` as `quadlab run --out` does. Ctrl-C ends the
    run with status "interrupted", writes both and raises `KeyboardInterrupt`."""
    return json.loads(_quadlab.run(scenario, _overrides(overrides, seed), out, mjcf))


def study(path: str, jobs: Optional[int] = None, out: Optional[str] = None) -> dict:
    """Runs the study file at `path` as `quadlab study` does (in parallel, `jobs` at a time,
    default the cores; resuming: a case whose record was written for the same resolved
    scenario is not run again, one whose record was written for other settings is) into
    `out` (default: the study's own folder). Returns the folder (`out`, holding results.csv,
    results.json and aggregate.csv) and the counts of cases: `cases`, `ran`, `skipped`,
    `stale` (run again: their record was for other settings), `other_build` (skipped, but
    run by a build from other sources), `interrupted`, `gathered`. Ctrl-C stops the running
    cases (they write no record, so the same call resumes them) and raises
    `KeyboardInterrupt`."""
    if jobs is not None and int(jobs) < 1:
        raise ValueError(f"study: jobs must be >= 1, got {jobs}")
    return json.loads(_quadlab.study(path, None if jobs is None else int(jobs), out))


class Simulation:
    """A scenario run stepped from Python; a context manager that finishes the run.

    `step(n)` advances `n` physics steps, `tick()` through the next planner tick (`False`
    once the run has ended); `state` and `plan` are dicts of float64 arrays;
    `set_terminal(M, g)` replaces plain MPC's terminal cost by `zᵀ M z + gᵀ z` in the
    critic's coordinates from the next plan on; `finish()` writes the outputs and returns
    the summary.

    A simulation belongs to the thread that made it (MuJoCo's data is not shared between
    threads): using it from another raises `RuntimeError`; make one per thread, or use the
    native vector envs. Ctrl-C during a long `step(n)` raises `KeyboardInterrupt` between
    two physics steps, leaving the run usable where it got to."""

    def __init__(self, scenario: str, overrides: Optional[Mapping[str, Any]] = None,
                 seed: Optional[int] = None, mjcf: Optional[str] = None, rrd: Optional[str] = None):
        self._owner = threading.get_ident()
        self._native = _quadlab.Simulation(scenario, _overrides(overrides, seed), mjcf, rrd)

    @property
    def _sim(self):
        """The native simulation, refused to any thread but the one that made it."""
        if threading.get_ident() != self._owner:
            raise RuntimeError(
                f"quadlab.Simulation: made on thread {self._owner}, used from thread "
                f"{threading.get_ident()}; a simulation belongs to the thread that made it")
        return self._native

    def step(self, n: int = 1) -> bool:
        """`n` physics steps; whether the run is still going."""
        if int(n) < 0:
            raise ValueError(f"step: n must be >= 0, got {n}")
        return self._sim.step(int(n))

    def tick(self) -> bool:
        """Physics steps through the next planner tick; `False` once the run has ended."""
        return self._sim.tick()

    def step_torques(self, torques) -> bool:
        """One physics step under these 12 joint torques (N·m, leg-major FR, FL, RR, RL; hip,
        thigh, calf; clamped to `torque_limits`) instead of the controller's. Nothing plans;
        the estimator trusts the feet its contact sensors read in contact. `step()` or
        `tick()` hands back to the controller at any time. MuJoCo plant only."""
        t = np.ascontiguousarray(torques, dtype=np.float64)
        if t.shape != (NJOINTS,):
            raise ValueError(f"step_torques: torques must be {NJOINTS} long, got shape {t.shape}")
        if not np.isfinite(t).all():
            raise ValueError(f"step_torques: torques must be finite, got {t.tolist()}")
        return self._sim.step_torques(t)

    @property
    def duration(self) -> float:
        """The scenario's duration (s)."""
        return self._sim.duration

    @property
    def timestep(self) -> float:
        """Physics timestep (s)."""
        return self._sim.timestep

    @property
    def torque_limits(self) -> np.ndarray:
        """The motor ranges (12×2: min, max; N·m) of the controller's model."""
        return self._sim.torque_limits

    @property
    def estimate(self) -> dict:
        """What the controller saw at the latest step, with the keys of `state`: the
        estimator's output (the truth under `estimator.kind = "ground_truth"`, the default),
        completed by the nominal model, with any observation noise. Feed a controller this,
        not `state`."""
        return self._sim.estimate

    @property
    def command(self) -> dict:
        """The commanded motion as of the latest planner tick: vx, vy (heading frame, m/s),
        yaw_rate (rad/s), height (m)."""
        return self._sim.command

    @property
    def gait_phase(self) -> np.ndarray:
        """Each leg's phase in its gait cycle (FR, FL, RR, RL), in [0, 1), at the latest
        step's instant (as `estimate`); a leg is in scheduled stance while its phase is below
        the gait's duty."""
        return self._sim.gait_phase

    @property
    def time(self) -> float:
        """Simulation time (s)."""
        return self._sim.time

    @property
    def status(self) -> Optional[str]:
        """How the run ended ("completed", "fell", "diverged", "interrupted"); `None` while it
        runs."""
        return self._sim.status

    @property
    def state(self) -> dict:
        """The robot's true state: time, com_position, com_velocity, trunk_position,
        trunk_velocity (world), trunk_quaternion (w, x, y, z), rotation (3×3, body to world),
        euler (roll, pitch, yaw), omega_body, joint_positions, joint_velocities (12), and per
        foot (rows FR, FL, RR, RL) foot_positions, foot_velocities, foot_forces (world, 4×3)
        and contacts (4, 1 = touching). For analysis; a controller reads `estimate`."""
        return self._sim.state

    @property
    def plan(self) -> Optional[dict]:
        """The latest plan: forces (N×4×3), states (N×12), references (N×12), contacts
        (N×4), time, reference (the desired state now) and running_cost (the tick's);
        `None` before the first planner tick."""
        return self._sim.plan

    def set_terminal(self, m, g=None) -> None:
        """Plain MPC's terminal cost becomes `zᵀ M z + gᵀ z` (M 15×15 symmetric PSD, g 15)
        from the next plan on; `diag(w)` with `g = 0` plans exactly as the critic frozen at
        `w` does."""
        m = np.ascontiguousarray(m, dtype=np.float64)
        g = np.zeros(NZ) if g is None else np.ascontiguousarray(g, dtype=np.float64)
        if m.shape != (NZ, NZ) or g.shape != (NZ,):
            raise ValueError(f"set_terminal: M must be {NZ}×{NZ} and g {NZ} long, got M {m.shape} and g {g.shape}")
        if not (np.isfinite(m).all() and np.isfinite(g).all()):
            raise ValueError("set_terminal: M and g must be finite")
        self._sim.set_terminal(m, g)

    def finish(self) -> dict:
        """Ends the run, writes its outputs (the recording) and returns the summary."""
        return json.loads(self._sim.finish())

    def summary(self) -> dict:
        """The summary: the finished run's, or the run's so far (status "running"; nothing
        is written)."""
        return json.loads(self._sim.summary())

    def __enter__(self) -> "Simulation":
        return self

    def __exit__(self, *exc) -> None:
        if not self._sim.finished:
            try:
                self._sim.finish()
            except RuntimeError:
                pass

    def __reduce__(self):
        raise TypeError("quadlab.Simulation cannot be pickled (it holds a running MuJoCo "
                        "simulation); pickle the gymnasium envs, which pickle their settings")


try:  # gymnasium is optional (`pip install quadlab[gym]`)
    from .envs import register as _register_envs
except ImportError:  # pragma: no cover
    pass
else:
    _register_envs()
