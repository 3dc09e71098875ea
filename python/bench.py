#!/usr/bin/env python3
"""Python's overhead on the Rust loop, measured in one run (`make python` first):

- `rust`: `quadlab.run` — the whole closed loop in Rust (what `quadlab run` does);
- `tick loop`: a Python `while sim.tick()` loop reading `sim.state` every tick;
- `TerminalCost env`: `quadlab/TerminalCost-v0` stepped with constant weights (a
  `set_terminal` and an observation every tick);
- `Torque env`: `quadlab/Torque-v0` under a joint PD hold computed in numpy, one env step
  (and one observation dict) per physics step: the time inside `env.step` against the raw
  MuJoCo step (the policy's numpy is the user's, timed beside it); and its `reset`, in raw
  MuJoCo steps.
- `vector`: `gym.make_vec("quadlab/Torque-v0", 8)` (the native vector env) on 1 and 2
  threads under the same PD hold (batched), per env-step inside `env.step` against the raw
  step, beside gymnasium's `AsyncVectorEnv` over 2 single envs; and `TerminalCost-v0`'s
  native vector env (2 envs) against `AsyncVectorEnv`, in planner ticks/s.

Each is the fastest of three 10 s trots at N = 10; the raw MuJoCo step comes from
`quadlab bench` in the same run. Prints steps/s and the ratio to the Rust loop.

    .venv/bin/python python/bench.py
"""
import os
import re
import subprocess
import sys
import time

import numpy as np

# The installed package, not the source folder next to this script (it has no extension).
sys.path = [p for p in sys.path if os.path.abspath(p or ".") != os.path.dirname(os.path.abspath(__file__))]
import quadlab  # noqa: E402

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
CLI = os.path.join(os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target")), "release", "quadlab")
SCENARIO, DURATION = "trot", 10.0
OVERRIDES = {"duration": DURATION, "controller.horizon": 10}
STEPS = DURATION / 0.002  # the shipped scene's timestep


def fastest(f, n=3):
    best = float("inf")
    for _ in range(n):
        start = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - start)
    return best


def rust():
    quadlab.run(SCENARIO, OVERRIDES)


def tick_loop():
    with quadlab.Simulation(SCENARIO, OVERRIDES) as sim:
        while sim.tick():
            sim.state


def env_loop():
    import gymnasium as gym
    env = gym.make("quadlab/TerminalCost-v0", scenario=SCENARIO, overrides=OVERRIDES)
    env.reset(seed=0)
    w = np.full(15, 3.0, dtype=np.float32)
    done = False
    while not done:
        _, _, terminated, truncated, _ = env.step(w)
        done = terminated or truncated


def torque_env(steps=2000):
    """Seconds per `env.step` (the policy's numpy outside it), and per loop step with it."""
    import gymnasium as gym
    env = gym.make("quadlab/Torque-v0", scenario=SCENARIO, overrides={"duration": steps * 0.002},
                   state_obs_names=("qpos_js", "qvel_js"))
    obs, _ = env.reset(seed=0)
    stand = np.tile([0.0, 0.9, -1.8], 4)
    clock, in_step = time.perf_counter, 0.0
    start = clock()
    for _ in range(steps):
        action = (80.0 * (stand - obs["qpos_js"]) - 3.0 * obs["qvel_js"]).astype(np.float32)
        t = clock()
        obs, *_ = env.step(action)
        in_step += clock() - t
    return in_step / steps, (clock() - start) / steps


def torque_reset(resets=50):
    """Seconds per `reset` of `Torque-v0` (each a new simulation from the cached model)."""
    import gymnasium as gym
    env = gym.make("quadlab/Torque-v0", scenario=SCENARIO)
    env.reset(seed=0)
    start = time.perf_counter()
    for seed in range(1, resets + 1):
        env.reset(seed=seed)
    return (time.perf_counter() - start) / resets


STAND = np.tile([0.0, 0.9, -1.8], 4)


def pd_hold(obs):
    return (80.0 * (STAND - obs["qpos_js"]) - 3.0 * obs["qvel_js"]).astype(np.float32)


def vector_torque(num_envs, threads=None, mode="vector_entry_point", steps=1000):
    """Seconds per env-step of `num_envs` Torque-v0 envs under the PD hold (inside
    `env.step`: the batched policy's numpy is outside it)."""
    import gymnasium as gym
    kwargs = dict(scenario=SCENARIO, overrides={"duration": 2.0}, state_obs_names=("qpos_js", "qvel_js"))
    if mode == "vector_entry_point":
        kwargs["threads"] = threads
    env = gym.make_vec("quadlab/Torque-v0", num_envs, vectorization_mode=mode, **kwargs)
    obs, _ = env.reset(seed=0)
    clock, in_step = time.perf_counter, 0.0
    for _ in range(steps):
        action = pd_hold(obs)
        t = clock()
        obs, *_ = env.step(action)
        in_step += clock() - t
    env.close()
    return in_step / (steps * num_envs)


def vector_ticks(mode, num_envs=2, ticks=300):
    """Planner ticks per second of `num_envs` TerminalCost-v0 envs under constant weights."""
    import gymnasium as gym
    env = gym.make_vec("quadlab/TerminalCost-v0", num_envs, vectorization_mode=mode, scenario=SCENARIO)
    env.reset(seed=0)
    w = np.full((num_envs, 15), 3.0, dtype=np.float32)
    start = time.perf_counter()
    for _ in range(ticks):
        env.step(w)
    dt = time.perf_counter() - start
    env.close()
    return ticks * num_envs / dt


def main():
    out = subprocess.run([CLI, "bench", "--duration", "2"], capture_output=True, text=True, check=True).stdout
    raw = re.search(r"= ([0-9.]+) µs/step", out).group(1)
    base = fastest(rust)
    print(f"raw MuJoCo step: {raw} µs (quadlab bench, this run); {SCENARIO}, N = 10, {DURATION:g} s simulated")
    print(f"{'loop':<18} {'steps/s':>9} {'vs rust':>8}")
    for name, f in [("rust", rust), ("tick loop", tick_loop), ("TerminalCost env", env_loop)]:
        t = base if f is rust else fastest(f)
        print(f"{name:<18} {STEPS / t:>9.0f} {base / t:>8.3f}")
    step, loop = min(torque_env() for _ in range(3))
    print(f"Torque env: {step * 1e6:.1f} µs per env.step = {step * 1e6 / float(raw):.2f}× the raw MuJoCo step "
          f"({1 / step:.0f} steps/s; {loop * 1e6:.1f} µs per loop step with the numpy PD policy)")
    reset = min(torque_reset() for _ in range(3))
    print(f"Torque env reset: {reset * 1e3:.2f} ms = {reset * 1e6 / float(raw):.0f} raw MuJoCo steps")
    one = min(vector_torque(8, threads=1) for _ in range(3))
    two = min(vector_torque(8, threads=2) for _ in range(3))
    asy = min(vector_torque(2, mode="async") for _ in range(2))
    print(f"vector Torque env, 8 envs: 1 thread {one * 1e6:.1f} µs per env-step = {one * 1e6 / float(raw):.2f}× raw; "
          f"2 threads {1 / two:.0f} env-steps/s = {one / two:.2f}× 1 thread; "
          f"AsyncVectorEnv of 2 {1 / asy:.0f} env-steps/s, native 2 threads {asy / two:.1f}× that")
    native, async_ = vector_ticks("vector_entry_point"), vector_ticks("async")
    print(f"vector TerminalCost env, 2 envs: native {native:.0f} ticks/s, AsyncVectorEnv {async_:.0f} ticks/s "
          f"({native / async_:.1f}×)")


if __name__ == "__main__":
    main()
