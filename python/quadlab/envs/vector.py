"""Native vector environments: `gymnasium.make_vec("quadlab/Torque-v0", num_envs=n)` (and
`quadlab/TerminalCost-v0`) step n simulations in Rust, split over `threads` worker threads
(default: the cores, at most n), with the GIL released. Observations, rewards and flags are
written into arrays allocated once; each step returns copies of them (`copy=False` returns
the arrays themselves, overwritten by the next step).

Each environment is the single environment of the same name, step for step: the same
observation (fields, frames, order), reward, `terminated` and `truncated`. Autoreset is
gymnasium 1.x's default, `AutoresetMode.NEXT_STEP`: the step after an environment ends
resets it (its action is ignored; reward 0, flags false); with
`autoreset_mode=AutoresetMode.SAME_STEP` the step that ends an environment resets it at once
and returns the new episode's first observation, the ended one's last in
`info["final_obs"]` (masked by `info["_final_obs"]`), as stable-baselines3's vector envs do.
`reset(seed=s)` seeds environment
i with `s + i` (a list gives one seed each; `None` draws them from `np_random`); an
environment's later episodes, started by autoreset, use seeds derived from its reset seed
(`splitmix64(s + k·φ)`, k the episode), so a batch is reproducible from its reset seeds.
`info["time"]` holds each environment's simulation time.
"""
import os
import threading
from typing import Any, Mapping, Optional, Sequence

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode
from gymnasium.vector.utils import batch_space

from .. import LEGS, NZ, _overrides, _quadlab
from .terminal_cost import NOBS, W_MAX
from .torque import DEFAULT_LEGS_ORDER, DEFAULT_OBS, FIELDS, torque_spaces


class _Held:
    """Releases a lock taken with `acquire(blocking=False)` at the end of a `with` block."""

    def __init__(self, lock: threading.Lock):
        self.lock = lock

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.lock.release()


class _NativeVectorEnv(gym.vector.VectorEnv):
    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}

    def _start(self, num_envs: int, threads: Optional[int], scenario: str, overrides: list,
               kind: str, fields: Sequence[str] = (), legs: Sequence[int] = (0, 1, 2, 3), copy: bool = True,
               autoreset_mode=AutoresetMode.NEXT_STEP):
        if int(num_envs) < 1:
            raise ValueError(f"num_envs must be >= 1, got {num_envs}")
        threads = min(int(num_envs), os.cpu_count() or 1) if threads is None else int(threads)
        if threads < 1:
            raise ValueError(f"threads must be >= 1, got {threads}")
        self.num_envs, self.copy = int(num_envs), bool(copy)
        # One batch call at a time: the native batch runs with the GIL released.
        self._busy = threading.Lock()
        mode = AutoresetMode(autoreset_mode)
        if mode not in (AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP):
            raise ValueError(f"autoreset_mode must be NEXT_STEP or SAME_STEP, got {mode}")
        self.metadata = {**self.metadata, "autoreset_mode": mode}
        self._same_step = mode == AutoresetMode.SAME_STEP
        self._native = _quadlab.VectorEnv(scenario, overrides, self.num_envs, threads, kind,
                                          list(fields), list(legs), None, self._same_step)
        self.threads = self._native.threads
        n = self.num_envs
        self._obs = np.zeros((n, self._native.obs_len))
        self._rewards = np.zeros(n)
        self._terminated = np.zeros(n, dtype=np.bool_)
        self._truncated = np.zeros(n, dtype=np.bool_)
        self._times = np.zeros(n)
        self.observation_space = batch_space(self.single_observation_space, n)
        self.action_space = batch_space(self.single_action_space, n)

    def _read(self):
        self._native.read(self._obs.reshape(-1), self._rewards, self._terminated, self._truncated, self._times)
        obs = self._observations()
        return obs, {"time": self._times.copy()}

    def reset(self, *, seed=None, options: Optional[dict] = None):
        if options and "reset_mask" in options:
            raise ValueError("reset: options['reset_mask'] is not supported; autoreset restarts each ended env")
        super().reset(seed=int(seed) if isinstance(seed, (int, np.integer)) else None)
        if seed is None:
            seeds = [int(s) for s in self.np_random.integers(0, 2**31 - 1, size=self.num_envs)]
        elif isinstance(seed, (int, np.integer)):
            seeds = [int(seed) + i for i in range(self.num_envs)]
        else:
            seeds = [int(s) for s in seed]
        with self._exclusive("reset"):
            self._native.reset(seeds)
            return self._read()

    def _exclusive(self, call: str):
        if not self._busy.acquire(blocking=False):
            raise RuntimeError(f"{type(self).__name__}: {call}() is running on another thread; one batch step at a time")
        return _Held(self._busy)

    def step(self, actions):
        a = np.asarray(actions, dtype=np.float64)
        if a.shape != (self.num_envs, self.single_action_space.shape[0]):
            raise ValueError(f"VectorEnv.step: actions must be {self.num_envs}×{self.single_action_space.shape[0]}, "
                             f"got {list(a.shape)}")
        with self._exclusive("step"):
            self._native.step(a)
            obs, info = self._read()
            if self._same_step:
                self._add_final(info)
        if self.copy:
            return obs, self._rewards.copy(), self._terminated.copy(), self._truncated.copy(), info
        return obs, self._rewards, self._terminated, self._truncated, info

    def _add_final(self, info: dict):
        """`info["final_obs"]` (one entry per env, the ended ones' last observation) and its
        mask `info["_final_obs"]`, as gymnasium's SAME_STEP vector envs give them."""
        ended = self._terminated | self._truncated
        if not ended.any():
            return
        final = np.empty(self._obs.shape)
        self._native.read_final(final.reshape(-1))
        entries = np.empty(self.num_envs, dtype=object)
        for i in np.flatnonzero(ended):
            entries[i] = self._final_observation(final[i])
        info["final_obs"], info["_final_obs"] = entries, ended.copy()

    def close_extras(self, **kwargs):
        self._native.close()


class TorqueVectorEnv(_NativeVectorEnv):
    """n `quadlab/Torque-v0` environments in Rust (see the module docs)."""

    def __init__(self, num_envs: int = 1, scenario: str = "trot", overrides: Optional[Mapping[str, Any]] = None,
                 state_obs_names: Sequence[str] = DEFAULT_OBS, legs_order: Sequence[str] = DEFAULT_LEGS_ORDER,
                 threads: Optional[int] = None, copy: bool = True, autoreset_mode=AutoresetMode.NEXT_STEP):
        self.state_obs_names = tuple(state_obs_names)
        self.single_action_space, self.single_observation_space, _, self.dt = torque_spaces(
            scenario, overrides, state_obs_names, legs_order)
        legs = [LEGS.index(leg) for leg in legs_order]
        self._start(num_envs, threads, scenario, _overrides(overrides), "torque", self.state_obs_names, legs, copy,
                    autoreset_mode)
        # Views of the observation buffer, one per field (columns of `_obs`).
        self._views, at = {}, 0
        for name in self.state_obs_names:
            self._views[name] = self._obs[:, at:at + FIELDS[name]]
            at += FIELDS[name]

    def _observations(self):
        if self.copy:
            return {name: v.copy() for name, v in self._views.items()}
        return self._views

    def _final_observation(self, row: np.ndarray) -> dict:
        out, at = {}, 0
        for name in self.state_obs_names:
            out[name] = row[at:at + FIELDS[name]].copy()
            at += FIELDS[name]
        return out


class TerminalCostVectorEnv(_NativeVectorEnv):
    """n `quadlab/TerminalCost-v0` environments in Rust (see the module docs)."""

    def __init__(self, num_envs: int = 1, scenario: str = "trot_randomized",
                 overrides: Optional[Mapping[str, Any]] = None, w_max: float = W_MAX,
                 threads: Optional[int] = None, copy: bool = True, autoreset_mode=AutoresetMode.NEXT_STEP):
        self.single_action_space = spaces.Box(0.0, w_max, shape=(NZ,), dtype=np.float32)
        self.single_observation_space = spaces.Box(-np.inf, np.inf, shape=(NOBS,), dtype=np.float32)
        overrides = {**(overrides or {}), "controller.kind": "mpc"}
        self._start(num_envs, threads, scenario, _overrides(overrides), "terminal_cost", copy=copy,
                    autoreset_mode=autoreset_mode)
        self._obs32 = np.zeros((self.num_envs, NOBS), dtype=np.float32)

    def _observations(self):
        np.copyto(self._obs32, self._obs, casting="same_kind")
        return self._obs32.copy() if self.copy else self._obs32

    def _final_observation(self, row: np.ndarray) -> np.ndarray:
        return row.astype(np.float32)
