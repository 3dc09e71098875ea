"""`quadlab/TerminalCost-v0`: learn plain MPC's terminal cost.

One step is one planner tick. The action is the 15 diagonal weights of the terminal
`Σ wᵢ zᵢ²` in the critic's coordinates `z = [x − x_des; Σ f − m g]` (used from the next
plan on). The observation is what the controller knows at the tick, float32 of 20: the SRB
state error `x̂ − x_des` (12; `x̂` the estimate the plan started from) and the gait phase
(sin and cos of each leg's phase in its cycle, FR, FL, RR, RL). The reward is minus the
tick's running cost on the true state (what the studies score); `terminated` when the robot
falls or the simulation diverges, `truncated` at the scenario's duration. `reset(seed=)` is
the scenario's seed. Any scenario and overrides:
`gymnasium.make("quadlab/TerminalCost-v0", scenario="trot_randomized", overrides={...})`.
"""
from typing import Any, Mapping, Optional

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from .. import NZ, Simulation
from .settings import PickledBySettings

#: Upper bound of each action weight (the running cost's weights are at most 500).
W_MAX = 1e4
#: Observation length: the state error and the sin/cos gait phase of the four legs.
NOBS = 12 + 8


def srb_state(s: dict) -> np.ndarray:
    """The SRB state `x = [p, Θ, v, ω_B]` (12) of a `state` or `estimate` dict."""
    return np.concatenate([s["com_position"], s["euler"], s["com_velocity"], s["omega_body"]])


class TerminalCostEnv(PickledBySettings, gym.Env):
    """See the module docs; pickles as its settings (`settings.py`)."""

    metadata = {"render_modes": []}

    def __init__(self, scenario: str = "trot_randomized", overrides: Optional[Mapping[str, Any]] = None,
                 w_max: float = W_MAX):
        self._settings = dict(scenario=scenario, overrides=overrides, w_max=w_max)
        self.scenario = scenario
        self.overrides = {**(overrides or {}), "controller.kind": "mpc"}
        self.action_space = spaces.Box(0.0, w_max, shape=(NZ,), dtype=np.float32)
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(NOBS,), dtype=np.float32)
        self._sim: Optional[Simulation] = None

    def _observation(self) -> np.ndarray:
        # The estimate is the latest step's view: at a tick, the one the plan started from.
        state_error = srb_state(self._sim.estimate) - self._sim.plan["reference"]
        phase = 2.0 * np.pi * self._sim.gait_phase
        return np.concatenate([state_error, np.sin(phase), np.cos(phase)]).astype(np.float32)

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        super().reset(seed=seed)
        if seed is None:
            seed = int(self.np_random.integers(0, 2**31 - 1))
        self._sim = Simulation(self.scenario, self.overrides, seed=seed)
        if not self._sim.tick():
            raise ValueError(f"scenario `{self.scenario}` ends before its first planner tick")
        return self._observation(), {"time": self._sim.time}

    def step(self, action):
        if self._sim is None:
            raise RuntimeError("call reset() before step()")
        w = np.clip(np.asarray(action, dtype=np.float64), 0.0, None)
        self._sim.set_terminal(np.diag(w))
        running = self._sim.tick()
        if running:
            reward = -float(self._sim.plan["running_cost"])
            return self._observation(), reward, False, False, {"time": self._sim.time}
        status = self._sim.status
        # The last observation is the final state's (the plan is the last tick's).
        obs = self._observation()
        terminated = status in ("fell", "diverged")
        return obs, 0.0, terminated, not terminated, {"time": self._sim.time, "status": status}

    def close(self):
        self._sim = None
