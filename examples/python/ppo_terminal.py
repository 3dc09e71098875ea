"""PPO (stable-baselines3) learns plain MPC's terminal weights on `quadlab/TerminalCost-v0`.

The paper's question with an off-the-shelf RL client: does a learned terminal cost help a
short horizon? PPO trains on quadlab's native vector env (2 envs stepped in Rust, "same
step" autoreset as stable-baselines3 expects) at N = 2 on the randomised trot, then its
deterministic policy is scored on the studies' evaluation seeds beside plain MPC and the
frozen 3x critic (the same settings, the same seeds; mean running cost per tick, 95 %
intervals over seeds, paired differences). Run with `make ppo` (it builds a venv of its own
with torch and stable-baselines3, about 6 GB, out of `make test`'s way).

Choices, all written here:
- The action a in [-1, 1]^15 sets the terminal weights w = r * 10^(SPAN a), r the running
  cost's weights in the critic's coordinates: a = 0 is the running cost itself, SPAN = 1.5
  reaches 0.03x to 30x (the frozen 3x is inside, not the start).
- A fall ends an episode early, which would spare the agent the rest of its costs: the
  step that falls is charged FALL_COST per tick that the episode had left.
- Training seeds start at 1000 (each env's later episodes derive theirs); evaluation seeds
  are 0-19, never trained on.

Usage: python examples/python/ppo_terminal.py [--steps N] [--out DIR]
"""
import argparse
import json
import math
import os
import sys
import time

import gymnasium as gym
import numpy as np
import torch
from gymnasium.vector import AutoresetMode
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import VecEnv, VecNormalize

import quadlab

SCENARIO = "trot_randomized"
HORIZON = 2
SETTINGS = {"controller.horizon": HORIZON}
EVAL_SEEDS = list(range(20))
TRAIN_SEED = 1000
SPAN = 1.5
FALL_COST = 1.0
# The running cost's weights on z = [x - x_des; sum f - m g] (the critic's coordinates).
STATE_WEIGHTS = [100, 100, 500, 25, 25, 50, 1, 1, 2, 0.5, 0.5, 1]
FORCE_WEIGHTS = [1e-6 / 4] * 3  # P_u / 4 on the summed force
R = np.array(STATE_WEIGHTS + FORCE_WEIGHTS, dtype=np.float64)
# Student-t 97.5 % quantiles by degrees of freedom (19 for 20 seeds).
T975 = {9: 2.262, 19: 2.093, 29: 2.045}


def weights(action: np.ndarray) -> np.ndarray:
    """The terminal weights of actions in [-1, 1]^15."""
    return R * 10.0 ** (SPAN * np.clip(action, -1.0, 1.0))


class QuadlabVecEnv(VecEnv):
    """stable-baselines3's VecEnv over quadlab's native vector env ("same step" autoreset:
    a done env's returned observation is its next episode's first, the ended one's last is
    `infos[i]["terminal_observation"]`). Keeps each episode's mean cost per tick."""

    def __init__(self, num_envs: int, seed: int):
        self.envs = gym.make_vec("quadlab/TerminalCost-v0", num_envs=num_envs, scenario=SCENARIO,
                                 overrides=SETTINGS, autoreset_mode=AutoresetMode.SAME_STEP)
        action = gym.spaces.Box(-1.0, 1.0, shape=(15,), dtype=np.float32)
        super().__init__(num_envs, self.envs.single_observation_space, action)
        self.seed_next, self.actions = seed, None
        self.cost, self.ticks, self.episodes = np.zeros(num_envs), np.zeros(num_envs, int), []
        self.ticks_per_episode = None

    def reset(self):
        obs, _ = self.envs.reset(seed=self.seed_next)
        self.cost[:], self.ticks[:] = 0.0, 0
        return obs

    def step_async(self, actions):
        self.actions = np.asarray(actions)

    def step_wait(self):
        w = np.stack([weights(a) for a in self.actions]).astype(np.float32)
        obs, reward, term, trunc, info = self.envs.step(w)
        reward = reward.astype(np.float64)
        dones = term | trunc
        infos = [{} for _ in range(self.num_envs)]
        self.cost -= reward
        self.ticks += 1
        for i in np.flatnonzero(dones):
            if self.ticks_per_episode is None and trunc[i]:
                self.ticks_per_episode = int(self.ticks[i])
            if term[i]:  # fell: the ticks it spared are charged
                left = (self.ticks_per_episode or 500) - self.ticks[i]
                reward[i] -= FALL_COST * max(left, 0)
            infos[i] = {"terminal_observation": info["final_obs"][i],
                        "TimeLimit.truncated": bool(trunc[i] and not term[i])}
            self.episodes.append((self.cost[i] / self.ticks[i], bool(term[i])))
            self.cost[i], self.ticks[i] = 0.0, 0
        return obs, reward.astype(np.float32), dones, infos

    def close(self):
        self.envs.close()

    def get_attr(self, attr_name, indices=None):
        return [getattr(self, attr_name)] * len(list(self._get_indices(indices)))

    def set_attr(self, attr_name, value, indices=None):
        setattr(self, attr_name, value)

    def env_method(self, method_name, *args, indices=None, **kwargs):
        raise NotImplementedError(f"QuadlabVecEnv.env_method({method_name!r})")

    def env_is_wrapped(self, wrapper_class, indices=None):
        return [False] * len(list(self._get_indices(indices)))


def interval(values):
    """Mean and 95 % half-width over seeds."""
    v = np.asarray(values, dtype=np.float64)
    return float(v.mean()), T975[len(v) - 1] * float(v.std(ddof=1)) / math.sqrt(len(v))


def evaluate_policy(model, norm, deterministic: bool) -> list:
    """The policy's mean running cost per tick on each evaluation seed (and how the run
    ended): its mean action, or actions drawn as in training (torch seeded by the seed)."""
    out = []
    for seed in EVAL_SEEDS:
        torch.manual_seed(seed)
        env = gym.make("quadlab/TerminalCost-v0", scenario=SCENARIO, overrides=SETTINGS).unwrapped
        obs, _ = env.reset(seed=seed)
        done = False
        while not done:
            action, _ = model.predict(norm.normalize_obs(obs[None]), deterministic=deterministic)
            obs, _, terminated, truncated, _ = env.step(weights(action[0]).astype(np.float32))
            done = terminated or truncated
        summary = env._sim.finish()
        out.append((summary["mean_running_cost"], summary["status"]))
    return out


def evaluate_run(settings: dict) -> list:
    return [(s["mean_running_cost"], s["status"])
            for s in (quadlab.run(SCENARIO, {**SETTINGS, **settings}, seed=seed) for seed in EVAL_SEEDS)]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=200_000, help="PPO's training steps (planner ticks)")
    parser.add_argument("--out", default="docs/results", help="where ppo_terminal.md and .png go")
    args = parser.parse_args()
    # One torch thread: the two envs' simulations have the other core (torch's own pool
    # spinning beside them was 10x slower here).
    torch.set_num_threads(1)
    start = time.monotonic()
    venv = QuadlabVecEnv(2, TRAIN_SEED)
    norm = VecNormalize(venv, norm_obs=True, norm_reward=True, gamma=0.99)
    model = PPO("MlpPolicy", norm, n_steps=1024, batch_size=256, learning_rate=3e-4, gamma=0.99,
                seed=0, verbose=0, device="cpu")
    model.learn(total_timesteps=args.steps)
    trained_s = time.monotonic() - start
    norm.training = False
    ppo = evaluate_policy(model, norm, deterministic=True)
    drawn = evaluate_policy(model, norm, deterministic=False)
    mpc = evaluate_run({"controller.kind": "mpc"})
    frozen = evaluate_run({"controller.kind": "rql", "controller.critic.learn": False,
                           "controller.critic.initial_scale": 3.0})
    write_page(args, venv.episodes, (ppo, drawn, mpc, frozen), trained_s, time.monotonic() - start)


def write_page(args, episodes, results, trained_s, total_s):
    ppo, drawn, mpc, frozen = results
    os.makedirs(args.out, exist_ok=True)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    costs = np.array([c for c, _ in episodes])
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(np.arange(1, len(costs) + 1), costs, ".", alpha=0.4, label="training episodes")
    if len(costs) >= 10:
        k = 10
        ax.plot(np.arange(k, len(costs) + 1), np.convolve(costs, np.ones(k) / k, "valid"), label="mean of 10")
    for name, rows, style in [("plain MPC", mpc, "--"), ("frozen 3×", frozen, ":")]:
        ax.axhline(interval([c for c, _ in rows])[0], linestyle=style, color="k", label=f"{name} (evaluation seeds)")
    ax.set_xlabel("training episode (15 s of trot, 2 envs)")
    ax.set_ylabel("mean running cost per tick")
    ax.set_yscale("log")
    ax.set_title(f"PPO on TerminalCost-v0, N = {HORIZON}, {args.steps} ticks")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "ppo_terminal.png"), dpi=110)
    rows = [("PPO, its mean action", ppo), ("PPO, actions drawn as in training", drawn),
            ("plain MPC", mpc), ("frozen 3× critic", frozen)]
    lines = [
        "# PPO learns the terminal cost (`examples/python/ppo_terminal.py`)", "",
        f"From `make ppo` (stable-baselines3 PPO, {args.steps} training ticks on 2 native envs, "
        f"{trained_s:.0f} s of training, {total_s:.0f} s in all on this machine). The randomised trot "
        f"at N = {HORIZON}, evaluation seeds {EVAL_SEEDS[0]}–{EVAL_SEEDS[-1]} ({len(EVAL_SEEDS)} seeds; "
        f"training seeds from {TRAIN_SEED}); mean running cost per tick ± 95 % CI over seeds.", "",
        "| controller | completed | mean cost / tick |", "|---|---|---|",
    ]
    for name, r in rows:
        m, h = interval([c for c, _ in r])
        done = sum(s == "completed" for _, s in r)
        lines.append(f"| {name} | {done}/{len(r)} | {m:.3f} ± {h:.3f} |")
    lines += ["", "Paired differences (PPO − baseline, same seed):", ""]
    for who, mine in rows[:2]:
        for name, r in rows[2:]:
            m, h = interval([a - b for (a, _), (b, _) in zip(mine, r)])
            lines.append(f"- {who} − {name}: {m:+.3f} ± {h:.3f}")
    lines += ["", f"![learning curve](ppo_terminal.png)", "",
              f"Action: w = r · 10^({SPAN} a), a ∈ [−1, 1]^15 (a = 0 is the running cost itself); a fall is "
              f"charged {FALL_COST} per tick the episode had left; observations and rewards normalised "
              "(VecNormalize, frozen for the evaluation). One training run (seed 0): a single PPO seed, "
              "so the table says what this run found, not what PPO finds in general.", ""]
    path = os.path.join(args.out, "ppo_terminal.md")
    with open(path, "w") as f:
        f.write("\n".join(lines))
    print("\n".join(lines))
    print(json.dumps({"page": path, "episodes": len(episodes)}))


if __name__ == "__main__":
    sys.exit(main())
