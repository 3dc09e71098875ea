#!/usr/bin/env python3
"""Research from Python: a cross-entropy search over the 15 diagonal terminal weights of
plain MPC at N = 2 on the randomised trot — a closed-loop search of the class the RQL
critic learns in (the critic frozen at the candidate weights).

Weights are `w = r ∘ exp(θ)` with `r` the running cost's weights; CEM samples θ from a
Gaussian, scores each candidate by its mean running cost over the training seeds
(1000-1003), and refits the Gaussian to the best. The result is then evaluated on seeds
0-19 (never used to choose) beside plain MPC and the frozen 3× weight, with 95 % intervals
and paired differences. About a minute on 2 cores (`make python` first); `make cem` writes
the results page docs/results/cem_terminal.md:

    .venv/bin/python examples/python/cem_terminal.py [--out docs/results]
"""
import math
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

import quadlab

SCENARIO = "trot_randomized"
N = 2
TRAIN_SEEDS = [1000, 1001, 1002, 1003]
EVAL_SEEDS = list(range(20))
POPULATION, ELITES, ITERATIONS = 12, 3, 5
GROUPS = [("position", 0, 3), ("orientation", 3, 6), ("velocity", 6, 9),
          ("angular velocity", 9, 12), ("net force", 12, 15)]
T975 = {19: 2.093}


def cost(args):
    weights, seed = args
    over = {"controller.horizon": N}
    if weights is None:
        over["controller.kind"] = "mpc"
    else:
        over.update({"controller.kind": "rql", "controller.critic.learn": False,
                     "controller.critic.floor_at_running_cost": False,
                     "controller.critic.initial_weights": [float(w) for w in weights]})
    s = quadlab.run(SCENARIO, over, seed=seed)
    # A fall scores by what it cost until then, times a penalty.
    return s["mean_running_cost"] * (1.0 if s["status"] == "completed" else 10.0)


def interval(xs):
    xs = np.asarray(xs)
    h = T975.get(len(xs) - 1, 1.96) * xs.std(ddof=1) / math.sqrt(len(xs))
    return f"{xs.mean():.3f} ± {h:.3f}"


def main():
    out = sys.argv[sys.argv.index("--out") + 1] if "--out" in sys.argv else None
    start = time.monotonic()
    probe = quadlab.run(SCENARIO, {"duration": 0.1, "controller.kind": "rql", "controller.critic.learn": False,
                                   "controller.critic.initial_scale": 1.0})
    running = np.array(probe["critic"]["initial_weights"])
    rng = np.random.default_rng(0)
    mean, std = np.zeros(15), np.full(15, 1.0)
    lines = []
    with ProcessPoolExecutor(os.cpu_count() or 2) as pool:
        for it in range(ITERATIONS):
            thetas = mean + std * rng.standard_normal((POPULATION, 15))
            jobs = [(running * np.exp(t), s) for t in thetas for s in TRAIN_SEEDS]
            scores = np.array(list(pool.map(cost, jobs))).reshape(POPULATION, len(TRAIN_SEEDS)).mean(axis=1)
            elite = thetas[np.argsort(scores)[:ELITES]]
            mean, std = elite.mean(axis=0), elite.std(axis=0) + 0.05
            lines.append(f"| {it + 1} | {scores.min():.3f} | {scores.mean():.3f} |")
            print(f"iteration {it + 1}: best training cost {scores.min():.3f}, mean of the population {scores.mean():.3f}")
        search = time.monotonic() - start
        learned = running * np.exp(mean)
        controllers = [("plain MPC", None), ("frozen 3×", 3 * running), ("CEM weights", learned)]
        results = {name: list(pool.map(cost, [(w, s) for s in EVAL_SEEDS])) for name, w in controllers}
    page = [
        "# CEM over the 15 diagonal terminal weights (`examples/python/cem_terminal.py`)",
        "",
        f"Plain MPC at N = {N} on `{SCENARIO}` with a fixed terminal cost `w = r ∘ exp(θ)` (`r` the "
        "running cost's weights; the critic frozen at the candidate). CEM: population "
        f"{POPULATION}, {ELITES} elites, {ITERATIONS} iterations, scored on training seeds "
        f"{TRAIN_SEEDS[0]}–{TRAIN_SEEDS[-1]} (a fall scores 10× its mean cost); evaluated on "
        f"seeds {EVAL_SEEDS[0]}–{EVAL_SEEDS[-1]}, never used to choose. Rerun with `make cem`; "
        f"the search took {search:.0f} s on {os.cpu_count()} cores.",
        "",
        "| iteration | best training cost | population mean |",
        "|---|---|---|",
        *lines,
        "",
        "## Learned weights / running-cost weights (mean per group)",
        "",
        "| group | ratio |",
        "|---|---|",
        *[f"| {g} | {np.mean(learned[a:b] / running[a:b]):.3g} |" for g, a, b in GROUPS],
        "",
        f"## Evaluation (seeds {EVAL_SEEDS[0]}–{EVAL_SEEDS[-1]}, N = {N}; mean running cost per tick, "
        "mean ± 95 % CI; a fall counts 10× its mean cost)",
        "",
        "| controller | cost |",
        "|---|---|",
        *[f"| {name} | {interval(results[name])} |" for name, _ in controllers],
        "| CEM − frozen 3× (paired) | "
        f"{interval(np.array(results['CEM weights']) - np.array(results['frozen 3×']))} |",
        "| CEM − plain MPC (paired) | "
        f"{interval(np.array(results['CEM weights']) - np.array(results['plain MPC']))} |",
        "",
    ]
    print("\n".join(page))
    if out:
        with open(os.path.join(out, "cem_terminal.md"), "w") as f:
            f.write("\n".join(page))


if __name__ == "__main__":
    main()
