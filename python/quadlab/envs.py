"""gymnasium environments (registered on `import quadlab` when gymnasium is installed).

`quadlab/TerminalCost-v0`: learn plain MPC's terminal cost. One step is one planner tick:
the action is the 15 diagonal weights of the terminal `Σ wᵢ zᵢ²` in the critic's
coordinates `z = [x − x_des; Σ f − m g]` (used from the next plan on), the observation is
the SRB state error `x − x_des` (12) and the gait phase (the scheduled stance of the four
feet now), the reward is minus the tick's running cost on the true state; `terminated` when
the robot falls or the simulation diverges, `truncated` at the scenario's duration.
`reset(seed=)` is the scenario's seed. Any scenario and overrides:
`gymnasium.make("quadlab/TerminalCost-v0", scenario="trot_randomized", overrides={...})`.
"""
from typing import Any, Mapping, Optional

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from . import NZ, Simulation

#: Upper bound of each action weight (the running cost's weights are at most 500).
W_MAX = 1e4


class TerminalCostEnv(gym.Env):
    """See the module docs."""

    metadata = {"render_modes": []}

    def __init__(self, scenario: str = "trot_randomized", overrides: Optional[Mapping[str, Any]] = None,
                 w_max: float = W_MAX):
        self.scenario = scenario
        self.overrides = {**(overrides or {}), "controller.kind": "mpc"}
        self.action_space = spaces.Box(0.0, w_max, shape=(NZ,), dtype=np.float32)
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(12 + 4,), dtype=np.float32)
        self._sim: Optional[Simulation] = None

    def _observation(self) -> np.ndarray:
        plan = self._sim.plan
        state_error = self._x() - plan["reference"]
        return np.concatenate([state_error, plan["contacts"][0]]).astype(np.float32)

    def _x(self) -> np.ndarray:
        s = self._sim.state
        return np.concatenate([s["com_position"], s["euler"], s["com_velocity"], s["omega_body"]])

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


def register() -> None:
    if "quadlab/TerminalCost-v0" not in gym.registry:
        gym.register(id="quadlab/TerminalCost-v0", entry_point=TerminalCostEnv)
