"""dexmpc.run_loop: a Python callback drives the closed loop of `dexmpc run` (lockstep, the world
plant), and what it does reaches the log."""

import numpy as np
import pytest

import dexmpc
from conftest import LIFT_TASK, ROTATE_TASK

DURATION = 1.0
MOVE_AT = 0.5
RAISE = np.array([0.01, -0.02, 0.03])


def test_a_callback_that_moves_the_target_moves_the_logged_target(tmp_path):
    seen = []
    start = {}

    def script(time, loop):
        if not start:
            start["target"] = loop.target
        if time >= MOVE_AT and "moved" not in start:
            loop.set_target(start["target"] + RAISE)
            loop.event("moved, by Python")
            start["moved"] = time
        seen.append((time, loop.time, loop.estimate["object_pos"].copy(), loop.truth["object_pos"].copy()))

    result = dexmpc.run_loop(LIFT_TASK, DURATION, script, log=str(tmp_path), hidden_errors="none")

    times = np.array([s[0] for s in seen])
    assert np.array_equal(times, [s[1] for s in seen])
    assert times[0] == 0 and times[-1] < DURATION and np.all(np.diff(times) > 0)
    assert result["plans"] > 0 and result["log"] == str(tmp_path)

    log = dexmpc.load_log(str(tmp_path))
    run = log["run"]
    target = np.stack([run["target_x"], run["target_y"], run["target_z"]], axis=1)
    before, after = run["time"] < MOVE_AT - 1e-9, run["time"] >= MOVE_AT + 0.005
    assert before.any() and after.any()
    assert np.allclose(target[before], start["target"], rtol=1e-8, atol=0)
    assert np.allclose(target[after], start["target"] + RAISE, rtol=1e-8, atol=0)
    assert log["events"]["event"] == ["moved, by Python"]
    assert abs(log["events"]["time"][0] - MOVE_AT) < 0.002
    # the returned samples are the logged ones (run.csv keeps 9 digits, times 6 decimals)
    assert np.allclose(result["samples"]["target"], target, rtol=1e-8, atol=0)
    assert np.allclose(result["samples"]["time"], run["time"], rtol=0, atol=1e-6)
    # the estimate the callback reads follows the world's object within a few millimetres
    late = [s for s in seen if s[0] > 0.2]
    assert max(np.linalg.norm(s[2] - s[3]) for s in late) < 0.01


def test_a_target_set_with_its_velocity_keeps_it_until_set_without():
    velocity = np.array([0.02, -0.01, 0.0])
    seen = []

    def script(time, loop):
        if time < 0.1:
            loop.set_target(loop.target, velocity=velocity)
        elif time < 0.2:
            loop.set_target(loop.target)
        seen.append((time, loop.target_velocity.copy()))
        if time >= 0.2:
            with pytest.raises(ValueError, match="velocity"):
                loop.set_target(loop.target, velocity=[1.0, 2.0])
            with pytest.raises(ValueError, match="velocity: expected finite numbers"):
                loop.set_target(loop.target, velocity=[0.0, float("nan"), 0.0])
            with pytest.raises(ValueError, match="target: expected finite numbers"):
                loop.set_target([0.0, 0.0, float("inf")])

    dexmpc.run_loop(LIFT_TASK, 0.3, script, hidden_errors="none", plant="planning", threads=1)
    assert all(np.array_equal(v, velocity) for t, v in seen if t < 0.1)
    assert all(np.array_equal(v, np.zeros(3)) for t, v in seen if t >= 0.1)


def test_a_target_turned_from_python_reaches_the_planner_and_the_log(tmp_path):
    rate = 0.5
    seen = []

    def script(time, loop):
        if time >= 0.1:
            loop.set_target_yaw(rate * (time - 0.1), rate=rate)
        seen.append((time, loop.target_yaw, loop.target_yaw_rate))
        if time >= 0.25:
            with pytest.raises(ValueError, match="target yaw: expected finite numbers"):
                loop.set_target_yaw(float("nan"))

    dexmpc.run_loop(ROTATE_TASK, 0.3, script, hidden_errors="none", plant="planning", threads=1, log=str(tmp_path))
    run = dexmpc.load_log(str(tmp_path))["run"]
    assert all(y == 0 and r == 0 for t, y, r in seen if t < 0.1 - 1e-9)
    assert all(abs(y - rate * (t - 0.1)) < 1e-12 and r == rate for t, y, r in seen if t >= 0.1)
    # the log's target heading is the yaw set at the sample's step (run.csv keeps 9 digits)
    turned = run["time"] >= 0.1
    assert turned.sum() > 10
    assert np.allclose(run["target_yaw"][turned], rate * (run["time"][turned] - 0.1), rtol=0, atol=1e-8)


def test_an_exception_in_the_callback_ends_the_run():
    kept = []

    def script(time, loop):
        kept.append(loop)
        if time >= 0.05:
            raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        dexmpc.run_loop(LIFT_TASK, DURATION, script, hidden_errors="none")
    with pytest.raises(ValueError, match="the run is over"):
        kept[-1].time


def test_a_loop_without_callback_runs_the_task():
    result = dexmpc.run_loop(dexmpc.Task(LIFT_TASK), 0.3, hidden_errors="none", plant="planning", threads=1)
    assert result["log"] is None and result["plans"] > 0
    assert result["samples"]["time"].shape == (30,)


def test_an_experiment_file_runs_as_the_command_line_runs_it(tmp_path, dexmpc_binary):
    """run_experiment takes an experiment file and gives the summary `dexmpc experiment FILE` writes."""
    import json
    import subprocess
    experiment = tmp_path / "short.toml"
    experiment.write_text(
        f'name = "short"\ntask = "{LIFT_TASK}"\nduration = 0.3\n'
        '[[event]]\nkind = "ramp"\nat = 0.1\nuntil = 0.2\noffset = [0, 0, 0.01]\n'
        '[[figure]]\nname = "error_rms_mm"\nmeasure = "rms"\nerror = "target"\nbelow = 1000\n')
    summary = dexmpc.run_experiment(str(experiment), plant="planning")
    assert summary["experiment"] == "short"
    assert summary["checks"]["error_rms_mm"]["met"] is True
    log = tmp_path / "cli"
    subprocess.run([dexmpc_binary, "experiment", str(experiment), "--plant", "planning", "--no-report",
                    "--log", str(log)], check=True, capture_output=True)
    with open(log / "summary.json") as f:
        assert json.load(f) == summary
