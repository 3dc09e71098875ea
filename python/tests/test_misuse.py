"""Misuse: Ctrl-C inside long calls, a simulation used from another thread, a vector env
stepped from two threads at once, and envs sent through pickle."""
import json
import os
import pickle
import signal
import subprocess
import sys
import threading
import time

import gymnasium as gym
import numpy as np
import pytest

import quadlab

# A Ctrl-C must end these long calls well before they would end by themselves (600 s of
# simulation takes minutes here); generous so a slow machine cannot fail it.
PROMPT_S = 5.0


def interrupt_after(code: str, wait_s: float, tmp_path):
    """Runs `code` in a fresh interpreter, sends it SIGINT after `wait_s` and returns the
    seconds it took to exit after the signal, its return code and its stderr."""
    # SIGINT back to its default in the child: a shell runs background jobs with it ignored,
    # and an interpreter that starts with it ignored never raises KeyboardInterrupt.
    proc = subprocess.Popen([sys.executable, "-c", code], stderr=subprocess.PIPE, text=True, cwd=tmp_path,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    time.sleep(wait_s)
    assert proc.poll() is None, f"ended before the signal: {proc.stderr.read()}"
    proc.send_signal(signal.SIGINT)
    sent = time.monotonic()
    _, err = proc.communicate(timeout=60)
    return time.monotonic() - sent, proc.returncode, err


def test_ctrl_c_ends_a_long_run_with_its_summary_and_recording_written(tmp_path):
    out = tmp_path / "out"
    code = f"import quadlab; quadlab.run('trot', {{'duration': 600.0}}, out={str(out)!r})"
    took, rc, err = interrupt_after(code, 3.0, tmp_path)
    assert rc != 0 and "KeyboardInterrupt" in err, err
    assert took < PROMPT_S
    summary = json.load(open(out / "summary.json"))
    assert summary["status"] == "interrupted"
    assert 0.5 < summary["sim_time_s"] < 600.0
    assert (out / "recording.rrd").stat().st_size > 10_000


def test_ctrl_c_stops_a_study_which_then_resumes(tmp_path):
    path = tmp_path / "long.toml"
    path.write_text('name = "long"\nbase = "trot"\nseeds = [0, 1]\n\n[grid]\nduration = [600.0]\n')
    code = f"import quadlab; quadlab.study({str(path)!r}, jobs=2, out={str(tmp_path / 'out')!r})"
    took, rc, err = interrupt_after(code, 3.0, tmp_path)
    assert rc != 0 and "KeyboardInterrupt" in err, err
    assert took < PROMPT_S
    # The interrupted cases wrote no record: a shorter rerun of the same study runs both.
    path.write_text(path.read_text().replace("600.0", "0.2"))
    report = quadlab.study(str(path), jobs=2, out=str(tmp_path / "out"))
    assert (report["ran"], report["skipped"]) == (2, 0)


def test_ctrl_c_inside_a_long_step_leaves_the_simulation_usable():
    sim = quadlab.Simulation("stand", {"duration": 600.0})
    # A real SIGINT, from outside (the step holds the GIL, so no Python thread could send it),
    # with Python's own handler in place even when this process was started with SIGINT
    # ignored (a background job).
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        killer = subprocess.Popen(["sh", "-c", f"sleep 0.5; kill -INT {os.getpid()}"])
        with pytest.raises(KeyboardInterrupt):
            sim.step(10**8)
        killer.wait()
    finally:
        signal.signal(signal.SIGINT, previous)
    stopped = sim.time
    assert 0.0 < stopped < 600.0 and sim.status is None
    assert sim.step(10)
    assert sim.time == pytest.approx(stopped + 10 * sim.timestep)
    assert sim.finish()["status"] == "interrupted"


def test_a_simulation_refuses_another_thread():
    sim = quadlab.Simulation("stand", {"duration": 1.0})
    errors = []

    def use():
        try:
            sim.tick()
        except RuntimeError as e:
            errors.append(str(e))

    worker = threading.Thread(target=use)
    worker.start()
    worker.join()
    assert len(errors) == 1 and "a simulation belongs to the thread that made it" in errors[0]
    assert errors[0].startswith(f"quadlab.Simulation: made on thread {threading.get_ident()}, used from thread ")
    assert sim.tick(), "the owner keeps using it"


def test_a_vector_env_refuses_a_second_thread_mid_step():
    envs = gym.make_vec("quadlab/Torque-v0", num_envs=2, threads=1)
    envs.reset(seed=0)
    errors, stop = [], threading.Event()

    def hammer():
        while not stop.is_set():
            try:
                envs.step(np.zeros((2, 12)))
            except RuntimeError as e:
                errors.append(str(e))

    workers = [threading.Thread(target=hammer) for _ in range(2)]
    for w in workers:
        w.start()
    time.sleep(1.0)
    stop.set()
    for w in workers:
        w.join()
    envs.close()
    assert errors, "two threads stepped one batch at once without an error"
    assert set(errors) == {"TorqueVectorEnv: step() is running on another thread; one batch step at a time"}


@pytest.mark.parametrize("name,kwargs", [
    ("quadlab/Torque-v0", {"scenario": "stand", "state_obs_names": ("qpos", "feet_pos:base")}),
    ("quadlab/TerminalCost-v0", {"overrides": {"controller.horizon": 3}}),
])
def test_an_env_pickles_as_its_settings(name, kwargs):
    env = gym.make(name, **kwargs)
    env.reset(seed=5)
    env.step(env.action_space.sample() * 0)
    copy = pickle.loads(pickle.dumps(env))
    assert copy.unwrapped._settings == env.unwrapped._settings
    a, _ = env.reset(seed=7)
    b, _ = copy.reset(seed=7)
    flat = (lambda o: np.concatenate(list(o.values()))) if isinstance(a, dict) else np.asarray
    np.testing.assert_array_equal(flat(a), flat(b))
    action = env.action_space.sample() * 0
    np.testing.assert_array_equal(flat(env.step(action)[0]), flat(copy.step(action)[0]))


def test_a_simulation_itself_does_not_pickle():
    with pytest.raises(TypeError, match="quadlab.Simulation cannot be pickled"):
        pickle.dumps(quadlab.Simulation("stand", {"duration": 0.1}))
