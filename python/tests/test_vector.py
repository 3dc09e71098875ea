"""The native vector environments (`gym.make_vec`): each environment is its single
environment step for step, autoreset is gymnasium's next-step mode with seeds derived from
the reset seed, thread counts do not change results, and bad input is named."""
import numpy as np
import pytest

import quadlab
from quadlab import _quadlab

gym = pytest.importorskip("gymnasium")
from gymnasium.vector import AutoresetMode  # noqa: E402

from quadlab.envs import TerminalCostVectorEnv, TorqueVectorEnv  # noqa: E402

FIELDS = ("qpos", "qvel", "tau_ctrl_setpoint", "feet_pos:base", "feet_vel:base", "base_lin_vel_err:base",
          "base_ang_vel_err", "gravity_vector:base", "contact_state", "contact_forces:base", "base_ori_SO3", "feet_vel_rel", "feet_vel_rel:base")


def test_make_vec_builds_the_native_vector_envs():
    v = gym.make_vec("quadlab/Torque-v0", num_envs=3)
    assert isinstance(v, TorqueVectorEnv) and v.threads == 2
    assert v.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    assert v.action_space.shape == (3, 12)
    v.close()
    t = gym.make_vec("quadlab/TerminalCost-v0", num_envs=2, overrides={"duration": 0.5})
    assert isinstance(t, TerminalCostVectorEnv)
    obs, _ = t.reset(seed=0)
    assert obs.shape == (2, 20) and obs.dtype == np.float32
    t.close()


def lockstep(v, singles, seed, steps=600):
    """Steps the batch `v` and each single env under the same random torques until each has
    ended once; yields (t, i, the batch's step, env i's single step) while env i is in its
    first episode."""
    rng, ended = np.random.default_rng(seed), set()
    for t in range(steps):
        a = rng.uniform(-4.0, 4.0, size=(len(singles), 12)).astype(np.float32)
        batch = v.step(a)
        for i, e in enumerate(singles):
            if i in ended:
                continue
            single = e.step(a[i])
            if single[2] or single[3]:
                ended.add(i)
            yield t, i, batch, single
        if len(ended) == len(singles):
            return


def test_each_torque_env_is_its_single_env_until_it_ends_then_resets_next_step():
    # The randomised trot: its start state depends on the seed, so the seeds are checked too.
    n, seed, kw = 3, 11, dict(scenario="trot_randomized", state_obs_names=FIELDS, legs_order=("RL", "FR", "RR", "FL"))
    v = gym.make_vec("quadlab/Torque-v0", num_envs=n, **kw)
    singles = [gym.make("quadlab/Torque-v0", **kw) for _ in range(n)]
    obs, _ = v.reset(seed=seed)
    for i, e in enumerate(singles):
        o, _ = e.reset(seed=seed + i)
        for k in FIELDS:
            np.testing.assert_allclose(obs[k][i], o[k], rtol=0, atol=1e-12)  # nalgebra and numpy round differently
    ended, worst = {}, 0.0
    for t, i, (obs, r, term, trunc, info), (o, sr, st, str_, _) in lockstep(v, singles, 0):
        worst = max([worst, abs(r[i] - sr)] + [float(np.abs(obs[k][i] - o[k]).max()) for k in FIELDS])
        assert (term[i], trunc[i]) == (st, str_)
        if st or str_:
            ended[i] = t
    # Random torques fell every robot; until then every value agrees to rounding.
    assert len(ended) == n and all(term_t < 599 for term_t in ended.values()), ended
    assert worst < 1e-9, worst
    # The step after a robot fell restarts it: reward 0, flags false, the next episode's seed.
    first = min(ended, key=ended.get)
    v2 = gym.make_vec("quadlab/Torque-v0", num_envs=n, **kw)
    v2.reset(seed=seed)
    rng = np.random.default_rng(0)
    for t in range(ended[first] + 1):
        v2.step(rng.uniform(-4.0, 4.0, size=(n, 12)).astype(np.float32))
    obs, r, term, trunc, info = v2.step(np.zeros((n, 12)))
    assert r[first] == 0.0 and not term[first] and not trunc[first] and info["time"][first] == 0.0
    fresh, _ = singles[first].reset(seed=_quadlab.episode_seed(seed + first, 1))
    again, _ = singles[first].reset(seed=seed + first)
    for k in FIELDS:
        np.testing.assert_allclose(obs[k][first], fresh[k], rtol=0, atol=1e-12)
    assert max(float(np.abs(fresh[k] - again[k]).max()) for k in FIELDS) > 1e-3
    v.close()
    v2.close()


def test_same_step_autoreset_returns_the_next_episode_and_the_last_observation_beside_it():
    n, seed, kw = 2, 21, dict(scenario="trot_randomized", state_obs_names=FIELDS)
    v = gym.make_vec("quadlab/Torque-v0", num_envs=n, autoreset_mode=AutoresetMode.SAME_STEP, **kw)
    assert v.metadata["autoreset_mode"] == AutoresetMode.SAME_STEP
    singles = [gym.make("quadlab/Torque-v0", **kw) for _ in range(n)]
    v.reset(seed=seed)
    for i, e in enumerate(singles):
        e.reset(seed=seed + i)
    ended = {}
    for t, i, (obs, r, term, trunc, info), (o, sr, st, str_, _) in lockstep(v, singles, 1):
        assert (term[i], trunc[i], r[i]) == (st, str_, pytest.approx(sr, abs=1e-9))
        if not (st or str_):
            assert "final_obs" not in info or not info["_final_obs"][i]
            continue
        ended[i] = t
        # The ended episode's last observation is the single env's; the returned one is
        # the next episode's first (its seed derived from the reset seed).
        assert info["_final_obs"][i]
        for k in FIELDS:
            np.testing.assert_allclose(info["final_obs"][i][k], o[k], rtol=0, atol=1e-9)
        fresh, _ = singles[i].reset(seed=_quadlab.episode_seed(seed + i, 1))
        for k in FIELDS:
            np.testing.assert_allclose(obs[k][i], fresh[k], rtol=0, atol=1e-12)
        assert info["time"][i] == 0.0
    assert len(ended) == n, ended
    v.close()


def test_one_and_two_threads_give_the_same_batch():
    runs = []
    for threads in (1, 2):
        v = gym.make_vec("quadlab/Torque-v0", num_envs=4, threads=threads, scenario="trot_randomized",
                         overrides={"duration": 0.3})
        obs, _ = v.reset(seed=[5, 6, 7, 8])
        rng = np.random.default_rng(1)
        trace = [obs["qpos"].copy()]
        for _ in range(200):  # through the 0.3 s end and the autoreset after it
            obs, r, term, trunc, _ = v.step(rng.uniform(-2.0, 2.0, size=(4, 12)))
            trace.append(np.concatenate([obs["qpos"].ravel(), r, term, trunc]))
        runs.append(trace)
        assert v.threads == threads
        v.close()
    assert all(np.array_equal(a, b) for a, b in zip(*runs))


def test_each_terminal_cost_env_is_its_single_env():
    over = {"duration": 0.6}
    v = gym.make_vec("quadlab/TerminalCost-v0", num_envs=2, scenario="trot_randomized", overrides=over)
    singles = [gym.make("quadlab/TerminalCost-v0", scenario="trot_randomized", overrides=over) for _ in range(2)]
    obs, _ = v.reset(seed=3)
    for i, e in enumerate(singles):
        np.testing.assert_array_equal(obs[i], e.reset(seed=3 + i)[0])
    w = np.full((2, 15), 3.0, dtype=np.float32)
    done = [False, False]
    while not all(done):
        obs, r, term, trunc, _ = v.step(w)
        for i, e in enumerate(singles):
            if done[i]:
                continue
            o, sr, st, str_, _ = e.step(w[i])
            np.testing.assert_allclose(obs[i], o, rtol=0, atol=1e-6)
            assert abs(r[i] - sr) < 1e-12 and (term[i], trunc[i]) == (st, str_)
            done[i] = st or str_
    assert trunc.all() and not term.any()


def test_bad_input_is_named():
    v = gym.make_vec("quadlab/Torque-v0", num_envs=2)
    v.reset(seed=0)
    with pytest.raises(ValueError, match=r"VectorEnv.step: actions must be 2×12, got \[2, 11\]"):
        v.step(np.zeros((2, 11)))
    bad = np.zeros((2, 12))
    bad[1, 3] = np.nan
    with pytest.raises(ValueError, match=r"VectorEnv.step: env 1's action is not finite: NaN"):
        v.step(bad)
    v.close()
    with pytest.raises(ValueError, match="Torque-v0: unknown observation 'qpos_x'"):
        gym.make_vec("quadlab/Torque-v0", num_envs=2, state_obs_names=("qpos_x",))
    with pytest.raises(ValueError, match="num_envs must be >= 1, got 0"):
        TorqueVectorEnv(num_envs=0)
