"""The Python face against the CLI: the same runs bit for bit, a user terminal that plans
as the frozen critic does, clear errors, and a wheel that installs into a fresh venv."""
import glob
import json
import os
import re
import subprocess
import sys
import venv
import zipfile

import numpy as np
import pytest

import quadlab

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
TARGET = os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))
CLI = os.path.join(TARGET, "release", "quadlab")
# Wall-clock fields differ between any two runs.
WALL = {"wall_time_s", "real_time_factor", "mpc_solve_ms_mean", "mpc_solve_ms_p99", "mpc_solve_ms_max"}


def same(a, b):
    keys = (set(a) | set(b)) - WALL - {"scenario", "versions", "case"}
    return {k: (a.get(k), b.get(k)) for k in keys if a.get(k) != b.get(k)}


def test_the_shipped_scenarios_are_listed():
    names = quadlab.scenarios()
    assert "trot" in names and "trot_randomized" in names and len(names) >= 10
    assert quadlab.MUJOCO_VERSION.startswith("3.17.0")


def test_a_tick_loop_reproduces_the_cli_run_bit_for_bit(tmp_path):
    overrides = {"duration": 2.0, "controller.horizon": 6}
    subprocess.run([CLI, "run", "trot_randomized", "--set", "seed=4", "--set", "duration=2.0",
                    "--set", "controller.horizon=6", "--out", str(tmp_path)], check=True,
                   stdout=subprocess.DEVNULL)
    cli = json.load(open(tmp_path / "summary.json"))
    ticks = 0
    with quadlab.Simulation("trot_randomized", overrides, seed=4) as sim:
        assert sim.plan is None
        while sim.tick():
            ticks += 1
            plan = sim.plan
            assert plan["forces"].shape == (6, 4, 3)
            assert plan["states"].shape == (6, 12) and plan["references"].shape == (6, 12)
            assert plan["contacts"].shape == (6, 4)
            # Swing feet carry no force.
            assert np.all(plan["forces"][plan["contacts"] == 0.0] == 0.0)
        state = sim.state
        summary = sim.finish()
    assert ticks == cli["mpc_ticks"]
    assert same(summary, cli) == {}
    assert state["joint_positions"].shape == (12,) and state["foot_positions"].shape == (4, 3)
    assert 0.2 < state["com_position"][2] < 0.4
    assert same(quadlab.run("trot_randomized", overrides, seed=4), cli) == {}


def test_a_diagonal_user_terminal_plans_as_the_frozen_critic():
    base = {"duration": 2.0}
    frozen = quadlab.run("trot_randomized", {**base, "controller.kind": "rql",
                                             "controller.critic.learn": False,
                                             "controller.critic.initial_scale": 3.0})
    w = np.array(frozen["critic"]["initial_weights"])
    sim = quadlab.Simulation("trot_randomized", {**base, "controller.kind": "mpc"})
    sim.set_terminal(np.diag(w))
    while sim.tick():
        sim.set_terminal(np.diag(w))  # every tick, as a learner would
    summary = sim.finish()
    assert summary["accumulated_running_cost"] == frozen["accumulated_running_cost"]
    assert summary["final_position"] == frozen["final_position"]
    plain = quadlab.run("trot_randomized", {**base, "controller.kind": "mpc"})
    assert plain["accumulated_running_cost"] != frozen["accumulated_running_cost"]


@pytest.mark.parametrize("call, message", [
    (lambda: quadlab.run("trot", {"controller.horizon": 0}), "`controller.horizon` = 0 is out of range"),
    (lambda: quadlab.run("no_such_scenario"), "no_such_scenario"),
    (lambda: quadlab.run("trot", {"controller.nonsense": 1}), "controller.nonsense"),
    (lambda: quadlab.run("trot", {"duration": float("nan")}), "not finite"),
    (lambda: quadlab.Simulation("trot").set_terminal(np.eye(3)), "M must be 15×15"),
    (lambda: quadlab.Simulation("trot").set_terminal(np.full((15, 15), np.nan)), "finite"),
    (lambda: quadlab.Simulation("trot").set_terminal(-np.eye(15)), "terminal Q weights"),
    (lambda: quadlab.Simulation("trot").set_terminal(np.ones((15, 15)) - 2 * np.eye(15)),
     "not symmetric positive semi-definite"),
    (lambda: quadlab.Simulation("trot", {"controller.kind": "rql"}).set_terminal(np.eye(15)),
     "belongs to the RQL critic"),
    (lambda: quadlab.Simulation("trot").step_torques(np.zeros(3)), "torques must be 12 long"),
    (lambda: quadlab.Simulation("trot").step_torques(np.full(12, np.inf)), "torques must be finite"),
    (lambda: quadlab.Simulation("trot", {"plant.kind": "rigid_body"}).step_torques(np.zeros(12)),
     'the rigid-body plant has no joints; joint torques need plant.kind = "mujoco"'),
    (lambda: quadlab.study("no/such/study.toml"), "study no/such/study.toml: "),
    (lambda: quadlab.study(os.path.join(ROOT, "studies", "horizon.toml"), jobs=0), "jobs must be >= 1"),
])
def test_bad_input_is_a_value_error_with_the_cli_message(call, message):
    with pytest.raises(ValueError) as err:
        call()
    assert message in str(err.value), str(err.value)


def test_a_finished_simulation_refuses_to_step():
    sim = quadlab.Simulation("stand", {"duration": 0.1})
    assert sim.summary()["status"] == "running" and sim.summary()["mpc_ticks"] == 0
    sim.tick()
    sim.tick()
    so_far = sim.summary()
    assert so_far["status"] == "running" and so_far["mpc_ticks"] == 2
    assert abs(so_far["sim_time_s"] - sim.time) < 1e-12
    s = sim.finish()
    assert s["status"] == "interrupted" and sim.summary() == s
    assert s["reason"] == f"finished at {sim.summary()['sim_time_s']:.3f} s, before the scenario's end"
    with pytest.raises(RuntimeError, match="finished"):
        sim.step()


def test_the_manylinux_wheel_installs_with_its_gym_extra_and_runs_in_a_fresh_venv(tmp_path):
    wheels = sorted(glob.glob(os.path.join(TARGET, "wheels", "quadlab-*.whl")), key=os.path.getmtime)
    assert wheels, f"no wheel in {TARGET}/wheels: run `make python`"
    wheel = wheels[-1]
    # auditwheel's tag: publishable, for glibc 2.34 and later (what the Rust std links).
    assert re.search(r"-cp39-abi3-manylinux_2_\d+_x86_64\.whl$", wheel), wheel
    # Its only library search path is the mujoco wheel's folder beside it.
    with zipfile.ZipFile(wheel) as z:
        so = next(n for n in z.namelist() if n.endswith(".so"))
        z.extract(so, tmp_path / "unpacked")
    dynamic = subprocess.run(["readelf", "-d", str(tmp_path / "unpacked" / so)],
                             capture_output=True, text=True, check=True).stdout
    paths = re.findall(r"\((?:RPATH|RUNPATH)\)\s+Library r(?:un)?path: \[(.*)\]", dynamic)
    assert paths == ["$ORIGIN/../mujoco"], dynamic
    env_dir = tmp_path / "venv"
    venv.create(env_dir, with_pip=True)
    py = str(env_dir / "bin" / "python")
    subprocess.run([py, "-m", "pip", "install", "--quiet", "--no-input", wheel + "[gym]"], check=True)
    code = ("import quadlab, json, gymnasium; s = quadlab.run('trot', {'duration': 1.0}); "
            "print(json.dumps([s['status'], s['mpc_ticks'], quadlab.MUJOCO_VERSION]))")
    env = {k: v for k, v in os.environ.items() if k not in ("LD_LIBRARY_PATH", "MUJOCO_DYNAMIC_LINK_DIR", "PYTHONPATH")}
    out = subprocess.run([py, "-c", code], cwd=tmp_path, env=env, check=True, capture_output=True, text=True)
    status, ticks, version = json.loads(out.stdout)
    assert status == "completed" and ticks == 34 and version.startswith("3.17.0")
    # It loaded the mujoco wheel's library, not the checkout's.
    ext = glob.glob(str(env_dir / "lib" / "python*" / "site-packages" / "quadlab" / "_quadlab*.so"))[0]
    deps = subprocess.run(["ldd", ext], capture_output=True, text=True, env=env).stdout
    assert "site-packages/quadlab/../mujoco/libmujoco.so.3.17.0" in deps or \
        str(env_dir) in [l for l in deps.splitlines() if "libmujoco" in l][0], deps


def test_outputs_are_written_as_the_cli_writes_them(tmp_path):
    s = quadlab.run("stand", {"duration": 0.3}, out=str(tmp_path / "run"))
    record = json.load(open(tmp_path / "run" / "summary.json"))
    assert record["accumulated_running_cost"] == s["accumulated_running_cost"]
    assert (tmp_path / "run" / "recording.rrd").stat().st_size > 1000
    rrd = tmp_path / "sim.rrd"
    with quadlab.Simulation("stand", {"duration": 0.3}, rrd=str(rrd)) as sim:
        sim.step(50)
    assert rrd.stat().st_size > 1000
    with pytest.raises(ValueError, match="cannot create"):
        quadlab.run("stand", {"duration": 0.1}, out="/proc/no/such/dir")


def test_a_study_runs_resumes_and_gathers(tmp_path):
    path = tmp_path / "tiny.toml"
    path.write_text(f"""name = "tiny"
base = "{ROOT}/scenarios/trot.toml"
seeds = [0, 1]

[grid]
"controller.horizon" = [2, 3]
"duration" = [0.3]
""")
    out = tmp_path / "out"
    report = quadlab.study(str(path), jobs=2, out=str(out))
    assert report == {"name": "tiny", "out": str(out), "cases": 4, "ran": 4, "skipped": 0,
                      "stale": 0, "other_build": 0, "interrupted": 0, "gathered": 4}
    rows = open(out / "results.csv").read().splitlines()
    assert len(rows) == 5 and "controller.horizon" in rows[0]
    again = quadlab.study(str(path), out=str(out))
    assert (again["ran"], again["skipped"], again["gathered"]) == (0, 4, 4)
    # A setting of every case changed: each stored record is stale, and all four run again.
    path.write_text(path.read_text().replace("[grid]", '[set]\n"controller.qp_tolerance" = 1e-5\n\n[grid]'))
    changed = quadlab.study(str(path), out=str(out))
    assert (changed["ran"], changed["stale"], changed["skipped"]) == (4, 4, 0)


def test_joint_torques_from_python_hold_the_stand_and_the_controller_takes_over():
    with quadlab.Simulation("trot", {"duration": 1.0}) as sim:
        limits = sim.torque_limits
        assert limits.shape == (12, 2) and (limits[:, 1] > 0).all()
        stand = np.tile([0.0, 0.9, -1.8], 4)
        for _ in range(100):
            s = sim.estimate
            assert sim.step_torques(80.0 * (stand - s["joint_positions"]) - 3.0 * s["joint_velocities"])
            assert sim.estimate["time"] == sim.state["time"]
        assert sim.plan is None and sim.state["com_position"][2] > 0.2
        assert sim.summary()["mpc_ticks"] == 0
        while sim.tick():
            pass
        summary = sim.finish()
    assert summary["status"] == "completed" and summary["mpc_ticks"] > 20
