#!/usr/bin/env python3
"""How good could a quadratic terminal cost of each class be? (`make bound`)

1. **Rollouts.** Plain MPC at N = 20 (a long horizon: its cost-to-go is what a short
   horizon's terminal should stand for) on the randomised trot, 30 s each, training seeds
   200-219, with `output.timeseries`: each tick's critic sample z_k = [x_k - x_des,k;
   Σ f - m g] and its cost r_k = r(x_k, x_des,k, u_{k-1}).
2. **Offline fits** to the Monte Carlo returns G_k = Σ_j γ^j r_{k+j}, for γ in GAMMAS, of
   each class: `diagonal` (non-negative least squares on z∘z) and `full` (least squares
   on every product ẑ_i ẑ_j, ẑ = S z the critic's own scaling, projected onto the PSD
   cone), kept where the truncated tail weighs γ^(T-k) <= 1 %. Each fit is written as a
   critic file and loaded frozen (`learn = false`, no floor).
3. **Pre-training** with the paper's TD update: the diagonal critic from 1x, K = 10
   episodes at each N (seeds 300-309), the weights carried from run to run (`save` ->
   `load`), at the default γ_c = 0.95 and at the 0.5 studies/critic_design.toml chose;
   then frozen, and still learning.
4. **Evaluation** at N in {2, 3, 5} beside MPC, frozen 1x/3x/10x and RQL from 1x and 10x:
   on the design seeds 100-119, which choose each class's γ, and on the evaluation seeds
   0-19, which report it (never the seeds that chose).

    scripts/bound.py OUT [DOC]       (e.g. runs/bound docs/results/bound.md)

Writes OUT/report.md (and DOC). Every step resumes: finished runs are kept unless their scenario
changed since (`quadlab run --resume`; saved weight files are compared by path, not content).
"""
import csv
import json
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from studylib import fmt, paired as studylib_paired, spread, with_fraction, write_report

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
BIN = os.path.join(os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target")), "release", "quadlab")
SCENARIO = os.path.join(ROOT, "scenarios", "trot_randomized.toml")
TRAIN_SEEDS = range(200, 220)
TRAIN_DURATION = 30.0
TRAIN_HORIZON = 20
GAMMAS = [0.5, 0.8, 0.95, 0.99]
HORIZONS = [2, 3, 5]
PRETRAIN_SEEDS = range(300, 310)
# The default discount, and the one studies/critic_design.toml chose (on its design seeds).
PRETRAIN_GAMMAS = [0.95, 0.5]
DESIGN_GAMMA = 0.5
SELECT_SEEDS = list(range(100, 120))
EVAL_SEEDS = list(range(0, 20))
JOBS = os.cpu_count() or 2
NZ = 15
GROUPS = [("position", 0, 3), ("orientation", 3, 6), ("velocity", 6, 9),
          ("angular velocity", 9, 12), ("net force", 12, 15)]


def quadlab(*args):
    subprocess.run([BIN, *args], check=True, stdout=subprocess.DEVNULL)


def run(out, sets):
    """`quadlab run` into `out` unless its summary was written for the same resolved
    scenario (`--resume`: a default or a setting changed since runs it again); returns the
    summary."""
    args = ["run", SCENARIO, "--out", out, "--resume"]
    for s in sets:
        args += ["--set", s]
    quadlab(*args)
    return json.load(open(os.path.join(out, "summary.json")))


def rollouts(out):
    def one(seed):
        d = os.path.join(out, "train", f"seed{seed}")
        s = run(d, [f"seed={seed}", f"duration={TRAIN_DURATION}", "controller.kind=mpc",
                    f"controller.horizon={TRAIN_HORIZON}", "output.timeseries=true",
                    "output.record=false"])
        return d, s["status"]
    with ThreadPoolExecutor(JOBS) as pool:
        return list(pool.map(one, TRAIN_SEEDS))


def samples(folder):
    """(z, r) of every tick but the first, from a run's timeseries."""
    rows = list(csv.DictReader(open(os.path.join(folder, "timeseries.csv"))))
    names = [k for k in rows[0] if k.startswith("sample_") and k != "sample_cost"]
    assert len(names) == NZ, names
    rows = [r for r in rows if r["sample_cost"] != ""]
    z = np.array([[float(r[k]) for k in names] for r in rows])
    return z, np.array([float(r["sample_cost"]) for r in rows])


def returns(r, gamma):
    """G_k = Σ_j γ^j r_{k+j} to the run's end, and which k have a tail weight <= 1 %."""
    g = np.zeros_like(r)
    acc = 0.0
    for k in range(len(r) - 1, -1, -1):
        acc = r[k] + gamma * acc
        g[k] = acc
    keep = gamma ** (len(r) - np.arange(len(r))) <= 0.01
    return g, keep


def nnls(a, b):
    """min ‖a w − b‖ over w >= 0 (Lawson-Hanson), on column-normalised a."""
    scale = np.linalg.norm(a, axis=0)
    scale[scale == 0] = 1.0
    a = a / scale
    n = a.shape[1]
    w = np.zeros(n)
    free = np.zeros(n, bool)
    for _ in range(10 * n):
        grad = a.T @ (b - a @ w)
        if free.all() or grad[~free].max(initial=-np.inf) <= 1e-10 * np.abs(grad).max():
            break
        free[np.argmax(np.where(free, -np.inf, grad))] = True
        while True:
            s = np.zeros(n)
            s[free] = np.linalg.lstsq(a[:, free], b, rcond=None)[0]
            if (s[free] > 0).all():
                w = s
                break
            bad = free & (s <= 0)
            alpha = np.min(w[bad] / (w[bad] - s[bad]))
            w = w + alpha * (s - w)
            free &= w > 1e-15
    return w / scale


def fit_diagonal(z, g):
    return nnls(z * z, g)


def fit_full(z, g, scale):
    """M (in z) of the PSD quadratic zᵀ M z closest to g, fitted in ẑ = S z."""
    zh = z * scale
    iu = np.triu_indices(NZ)
    feats = zh[:, iu[0]] * zh[:, iu[1]]
    coef = np.linalg.lstsq(feats, g, rcond=None)[0]
    mh = np.zeros((NZ, NZ))
    mh[iu] = coef
    mh = (mh + mh.T) / 2  # off-diagonal coefficients count twice in zᵀ M z
    vals, vecs = np.linalg.eigh(mh)
    mh = (vecs * np.maximum(vals, 0)) @ vecs.T
    return mh


def r2(pred, g):
    return 1 - np.sum((pred - g) ** 2) / np.sum((g - g.mean()) ** 2)


def fits(out, train):
    probe = os.path.join(out, "probe")
    run(probe, ["duration=0.1", "controller.kind=rql", "controller.critic.model=full",
                "controller.critic.learn=false", "controller.critic.floor_at_running_cost=false",
                f"controller.critic.save={os.path.join(out, 'probe_full.json')}",
                "output.record=false"])
    scale = np.array(json.load(open(os.path.join(out, "probe_full.json")))["input_scale"])
    data = [samples(d) for d, status in train if status == "completed"]
    os.makedirs(os.path.join(out, "critics"), exist_ok=True)
    table = []
    for gamma in GAMMAS:
        zs, gs = [], []
        for z, r in data:
            g, keep = returns(r, gamma)
            zs.append(z[keep])
            gs.append(g[keep])
        z, g = np.vstack(zs), np.concatenate(gs)
        w = fit_diagonal(z, g)
        json.dump({"model": "diagonal", "weights": list(w)},
                  open(os.path.join(out, "critics", f"diag_g{gamma}.json"), "w"), indent=1)
        mh = fit_full(z, g, scale)
        l = np.linalg.cholesky(mh + 1e-10 * max(np.abs(mh).max(), 1e-300) * np.eye(NZ))
        tri = [l[i, j] for i in range(NZ) for j in range(i + 1)]
        json.dump({"model": "full", "input_scale": list(scale), "l": tri},
                  open(os.path.join(out, "critics", f"full_g{gamma}.json"), "w"), indent=1)
        zh = z * scale
        table.append((gamma, len(g), g.mean(), r2((z * z) @ w, g),
                      r2(np.einsum("ki,ij,kj->k", zh, mh, zh), g), w, np.diag(mh) * scale ** 2))
    return table, len(data)


def pretrain(out):
    """The last file of each chain, by (N, γ_c)."""
    def chain(job):
        n, gamma = job
        previous = None
        for i, seed in enumerate(PRETRAIN_SEEDS):
            path = os.path.join(out, "critics", f"pre_N{n}_g{gamma}_ep{i}.json")
            sets = [f"seed={seed}", "controller.kind=rql", f"controller.horizon={n}",
                    "controller.critic.initial_scale=1.0", f"controller.critic.gamma={gamma}",
                    f"controller.critic.save={path}", "output.record=false"]
            if previous:
                sets.append(f"controller.critic.load={previous}")
            run(os.path.join(out, "pretrain", f"N{n}_g{gamma}_ep{i}"), sets)
            previous = path
        return job, previous
    jobs = [(n, g) for n in HORIZONS for g in PRETRAIN_GAMMAS]
    with ThreadPoolExecutor(JOBS) as pool:
        return dict(pool.map(chain, jobs))


def variants(out, pre):
    """(name, N, overrides) of every evaluated controller."""
    rql = '"controller.kind" = "rql"'
    frozen = f'{rql}, "controller.critic.learn" = false'
    out_v = []
    for n in HORIZONS:
        def v(name, body):
            out_v.append((f"N{n}_{name}", n, f'"controller.horizon" = {n}, {body}'))
        v("mpc", '"controller.kind" = "mpc"')
        for s in (1, 3, 10):
            v(f"fixed{s}", f'{frozen}, "controller.critic.initial_scale" = {s}.0')
        for s in (1, 10):
            v(f"rql{s}", f'{rql}, "controller.critic.initial_scale" = {s}.0')
        v("design1", f'{rql}, "controller.critic.initial_scale" = 1.0, "controller.critic.gamma" = {DESIGN_GAMMA}')
        for cls, model in (("diag", "diagonal"), ("full", "full")):
            for gamma in GAMMAS:
                path = os.path.join(out, "critics", f"{cls}_g{gamma}.json")
                v(f"bound_{cls}_g{gamma}", f'{frozen}, "controller.critic.model" = "{model}", '
                  f'"controller.critic.floor_at_running_cost" = false, "controller.critic.load" = "{path}"')
        for g in PRETRAIN_GAMMAS:
            v(f"pre_g{g}_frozen", f'{frozen}, "controller.critic.load" = "{pre[(n, g)]}"')
            v(f"pre_g{g}_learning", f'{rql}, "controller.critic.gamma" = {g}, "controller.critic.load" = "{pre[(n, g)]}"')
    return out_v


def evaluate(out, name, seeds, vs):
    study = os.path.join(out, f"{name}.toml")
    lines = [f'name = "bound_{name}"', f'base = "{SCENARIO}"',
             "seeds = [" + ", ".join(map(str, seeds)) + "]", ""]
    for v, _, body in vs:
        lines += ["[[variants]]", f'name = "{v}"', "set = { " + body + " }", ""]
    open(study, "w").write("\n".join(lines))
    quadlab("study", study, "--out", os.path.join(out, name))
    cost, done, weights = {}, {}, {}
    for r in csv.DictReader(open(os.path.join(out, name, "results.csv"))):
        cost.setdefault(r["variant"], {})[int(r["seed"])] = float(r["mean_running_cost"])
        done.setdefault(r["variant"], []).append(r["status"] == "completed")
        summary = json.load(open(os.path.join(out, name, "cases", r["case"], "summary.json")))
        if summary.get("critic"):
            weights.setdefault(r["variant"], []).append(summary["critic"]["weights"])
    return cost, done, weights


def group_ratios(w, running):
    """Per feature group, the mean of weight / running weight over its entries."""
    w = np.asarray(w, float)
    return [float(np.mean(w[a:b] / running[a:b])) for _, a, b in GROUPS]


def main(out, doc=None):
    out = os.path.abspath(out)
    os.makedirs(out, exist_ok=True)
    train = rollouts(out)
    table, used = fits(out, train)
    pre = pretrain(out)
    vs = variants(out, pre)
    sel, _, _ = evaluate(out, "select", SELECT_SEEDS, vs)
    cost, done, weights = evaluate(out, "eval", EVAL_SEEDS, vs)
    running = np.array(json.load(open(os.path.join(out, "probe_full.json")))["input_scale"]) ** 2

    def cell(v):
        m, h, n = spread(list(cost[v].values()))
        frac = sum(done[v]) / len(done[v])
        return with_fraction(fmt(m, h), frac)

    def paired(a, b):
        return studylib_paired(cost[a], cost[b])

    lines = ["# The bound: terminal costs fitted offline to long-horizon returns, and pre-trained critics",
             "",
             f"Rollouts: MPC N = {TRAIN_HORIZON}, {used} of {len(TRAIN_SEEDS)} training seeds completed "
             f"({TRAIN_DURATION:g} s each, seeds {TRAIN_SEEDS.start}-{TRAIN_SEEDS.stop - 1}). "
             f"Evaluation: mean running cost per tick, mean ± 95 % CI over {len(EVAL_SEEDS)} seeds "
             f"({EVAL_SEEDS[0]}-{EVAL_SEEDS[-1]}; completed fraction in brackets when < 1); each "
             f"class's γ chosen on the design seeds {SELECT_SEEDS[0]}-{SELECT_SEEDS[-1]}.",
             "", "## The fits", "",
             "| γ | samples | mean return | R² diagonal | R² full |", "|---|---|---|---|---|"]
    for gamma, n, mean, r2d, r2f, _, _ in table:
        lines.append(f"| {gamma} | {n} | {mean:.3g} | {r2d:.3f} | {r2f:.3f} |")
    lines += ["", "Fitted weights per feature group, as the mean over the group of weight / running-cost "
              "weight (the frozen 3× terminal is 3 in every group; `full`: its diagonal):", "",
              "| critic | " + " | ".join(g for g, _, _ in GROUPS) + " |", "|---|" + "---|" * len(GROUPS)]
    for gamma, _, _, _, _, w, dfull in table:
        lines.append(f"| diagonal γ {gamma} | " + " | ".join(f"{x:.3g}" for x in group_ratios(w, running)) + " |")
        lines.append(f"| full γ {gamma} | " + " | ".join(f"{x:.3g}" for x in group_ratios(dfull, running)) + " |")

    chosen = {}
    for n in HORIZONS:
        for cls in ("diag", "full"):
            best = min(GAMMAS, key=lambda g: spread(list(sel[f"N{n}_bound_{cls}_g{g}"].values()))[0])
            chosen[(n, cls)] = best
    rows = [("MPC", "mpc"), ("frozen 1×", "fixed1"), ("frozen 3×", "fixed3"), ("frozen 10×", "fixed10"),
            ("RQL from 1× (γ_c 0.95, the default)", "rql1"), ("RQL from 10× (γ_c 0.95)", "rql10"),
            (f"RQL from 1×, γ_c {DESIGN_GAMMA} (critic_design's choice)", "design1"),
            ("bound, diagonal (γ chosen)", "bound_diag"), ("bound, full (γ chosen)", "bound_full")]
    for g in PRETRAIN_GAMMAS:
        rows += [(f"TD pre-trained {len(PRETRAIN_SEEDS)} episodes at γ_c {g}, frozen", f"pre_g{g}_frozen"),
                 (f"TD pre-trained at γ_c {g}, still learning", f"pre_g{g}_learning")]

    def key(n, k):
        if k in ("bound_diag", "bound_full"):
            return f"N{n}_{k}_g{chosen[(n, k[6:])]}"
        return f"N{n}_{k}"

    lines += ["", "## Evaluation", "", "| controller | " + " | ".join(f"N = {n}" for n in HORIZONS) + " |",
              "|---|" + "---|" * len(HORIZONS)]
    for label, k in rows:
        lines.append(f"| {label} | " + " | ".join(cell(key(n, k)) for n in HORIZONS) + " |")
    lines.append("| chosen γ (diagonal / full) | " + " | ".join(
        f"{chosen[(n, 'diag')]} / {chosen[(n, 'full')]}" for n in HORIZONS) + " |")
    lines += ["", "Every fitted γ on the evaluation seeds (for the record; the choice above was made "
              "on the design seeds):", "", "| fit | " + " | ".join(f"N = {n}" for n in HORIZONS) + " |",
              "|---|" + "---|" * len(HORIZONS)]
    for cls in ("diag", "full"):
        for g in GAMMAS:
            lines.append(f"| {cls} γ {g} | " + " | ".join(cell(f"N{n}_bound_{cls}_g{g}") for n in HORIZONS) + " |")
    lines += ["", "## Paired differences (same seeds; negative = the first is better)", "",
              "| comparison | " + " | ".join(f"N = {n}" for n in HORIZONS) + " |", "|---|" + "---|" * len(HORIZONS)]
    for label, a, b in [("bound diagonal − frozen 3×", "bound_diag", "fixed3"),
                        ("bound full − frozen 3×", "bound_full", "fixed3"),
                        ("bound full − bound diagonal", "bound_full", "bound_diag"),
                        ("RQL from 1× − bound diagonal", "rql1", "bound_diag"),
                        ("RQL from 1× − frozen 3×", "rql1", "fixed3"),
                        (f"RQL from 1× at γ_c {DESIGN_GAMMA} − frozen 1×", "design1", "fixed1"),
                        (f"RQL from 1× at γ_c {DESIGN_GAMMA} − frozen 3×", "design1", "fixed3"),
                        (f"RQL from 1× at γ_c {DESIGN_GAMMA} − bound diagonal", "design1", "bound_diag"),
                        ("pre-trained (γ_c 0.95) frozen − frozen 1×", "pre_g0.95_frozen", "fixed1"),
                        ("pre-trained (γ_c 0.5) frozen − frozen 1×", "pre_g0.5_frozen", "fixed1"),
                        ("pre-trained (γ_c 0.5) frozen − frozen 3×", "pre_g0.5_frozen", "fixed3"),
                        ("pre-trained (γ_c 0.95): learning − frozen", "pre_g0.95_learning", "pre_g0.95_frozen"),
                        ("pre-trained (γ_c 0.5): learning − frozen", "pre_g0.5_learning", "pre_g0.5_frozen"),
                        ("bound diagonal − MPC", "bound_diag", "mpc")]:
        cells = []
        for n in HORIZONS:
            m, h, _ = paired(key(n, a), key(n, b))
            cells.append(fmt(m, h))
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    lines += ["", "## What was learned", "",
              "Final weights of the live and pre-trained diagonal critics per feature group (mean over "
              "the group of weight / running-cost weight, averaged over the evaluation seeds' final weights):",
              "", "| critic | N | " + " | ".join(g for g, _, _ in GROUPS) + " |", "|---|---|" + "---|" * len(GROUPS)]
    for n in HORIZONS:
        for label, k in [("RQL from 1×", "rql1"), ("RQL from 10×", "rql10"),
                         (f"RQL from 1×, γ_c {DESIGN_GAMMA}", "design1"),
                         ("pre-trained γ_c 0.95", "pre_g0.95_frozen"), ("pre-trained γ_c 0.95, still learning", "pre_g0.95_learning"),
                         ("pre-trained γ_c 0.5", "pre_g0.5_frozen"), ("pre-trained γ_c 0.5, still learning", "pre_g0.5_learning")]:
            ws = weights.get(key(n, k), [])
            if ws:
                ratios = np.mean([group_ratios(w, running) for w in ws], axis=0)
                lines.append(f"| {label} | {n} | " + " | ".join(f"{x:.3g}" for x in ratios) + " |")
    write_report(out, lines, doc)


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    main(*sys.argv[1:])
