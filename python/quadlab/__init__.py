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
from typing import Any, Mapping, Optional

import numpy as np

from . import _quadlab

MUJOCO_VERSION: str = _quadlab.MUJOCO_VERSION
#: Entries of the critic's coordinates `z = [x − x_des; Σ f − m g]`.
NZ = 15

__all__ = ["scenarios", "run", "Simulation", "MUJOCO_VERSION", "NZ"]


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
    `out/summary.json` and `out/recording.rrd` as `quadlab run --out` does."""
    return json.loads(_quadlab.run(scenario, _overrides(overrides, seed), out, mjcf))


class Simulation:
    """A scenario run stepped from Python; a context manager that finishes the run.

    `step(n)` advances `n` physics steps, `tick()` through the next planner tick (`False`
    once the run has ended); `state` and `plan` are dicts of float64 arrays;
    `set_terminal(M, g)` replaces plain MPC's terminal cost by `zᵀ M z + gᵀ z` in the
    critic's coordinates from the next plan on; `finish()` writes the outputs and returns
    the summary."""

    def __init__(self, scenario: str, overrides: Optional[Mapping[str, Any]] = None,
                 seed: Optional[int] = None, mjcf: Optional[str] = None, rrd: Optional[str] = None):
        self._sim = _quadlab.Simulation(scenario, _overrides(overrides, seed), mjcf, rrd)

    def step(self, n: int = 1) -> bool:
        """`n` physics steps; whether the run is still going."""
        if int(n) < 0:
            raise ValueError(f"step: n must be >= 0, got {n}")
        return self._sim.step(int(n))

    def tick(self) -> bool:
        """Physics steps through the next planner tick; `False` once the run has ended."""
        return self._sim.tick()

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
        """The robot's state: time, com_position, com_velocity, euler, omega_body,
        joint_positions, joint_velocities, foot_positions (4×3), contacts (4, 1 = touching)."""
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

    def summary(self) -> Optional[dict]:
        """The summary once the run has finished, else `None`."""
        s = self._sim.summary()
        return None if s is None else json.loads(s)

    def __enter__(self) -> "Simulation":
        return self

    def __exit__(self, *exc) -> None:
        if self._sim.summary() is None:
            try:
                self._sim.finish()
            except RuntimeError:
                pass


try:  # gymnasium is optional (`pip install quadlab[gym]`)
    from .envs import register as _register_envs
except ImportError:  # pragma: no cover
    pass
else:
    _register_envs()
