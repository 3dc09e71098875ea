"""stable-baselines3's own environment checker on both envs (`make ppo` installs SB3 in a
venv of its own; skipped where SB3 is not installed, as in `make test`'s venv)."""
import gymnasium as gym
import pytest

import quadlab  # noqa: F401  (registers the envs)

env_checker = pytest.importorskip("stable_baselines3.common.env_checker")


@pytest.mark.parametrize("name,kwargs", [
    ("quadlab/TerminalCost-v0", {"overrides": {"controller.horizon": 2, "duration": 1.0}}),
    ("quadlab/Torque-v0", {"scenario": "stand", "overrides": {"duration": 0.5}}),
])
def test_stable_baselines3_accepts_the_env(name, kwargs):
    env = gym.make(name, **kwargs).unwrapped
    env_checker.check_env(env, warn=True, skip_render_check=True)
    obs, _ = env.reset(seed=3)
    assert env.observation_space.contains(obs)
