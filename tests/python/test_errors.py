"""Bad input raises a Python exception naming the file (dexmpc.InputError, a ValueError), not a
crash."""

import pytest

import dexmpc
from conftest import LIFT_TASK


def test_a_missing_task_file_is_named():
    path = "/nonexistent/dir/no_task.xml"
    with pytest.raises(dexmpc.InputError) as error:
        dexmpc.Task(path)
    assert path in str(error.value)
    assert isinstance(error.value, ValueError)


def test_a_task_that_does_not_parse_is_named(tmp_path):
    bad = tmp_path / "broken_task.xml"
    bad.write_text("<mujoco><worldbody><body></mujoco>")
    with pytest.raises(dexmpc.InputError, match="broken_task.xml"):
        dexmpc.Task(bad)  # a pathlib.Path


def test_a_bad_cost_term_is_named(tmp_path):
    task = tmp_path / "bad_cost.xml"
    task.write_text("""<mujoco><worldbody><body><joint type="slide"/><geom size="0.1"/></body></worldbody>
<custom><text name="cost:x" data="sensor=missing_sensor; norm=quadratic; weight=1"/></custom></mujoco>""")
    with pytest.raises(dexmpc.InputError) as error:
        dexmpc.Task(str(task))
    assert "bad_cost.xml" in str(error.value) and "missing_sensor" in str(error.value)


def test_the_runs_name_a_bad_task_or_experiment():
    with pytest.raises(dexmpc.InputError, match="/nonexistent/task.xml"):
        dexmpc.run_loop("/nonexistent/task.xml", 0.1)
    with pytest.raises(dexmpc.InputError, match="no-such-experiment"):
        dexmpc.run_experiment("no-such-experiment")


def test_options_are_checked():
    with pytest.raises(TypeError, match="no_such_option"):
        dexmpc.run_loop(LIFT_TASK, 0.1, no_such_option=1)
    with pytest.raises(ValueError, match="plant: 'wrold'"):
        dexmpc.run_loop(LIFT_TASK, 0.1, plant="wrold")
    with pytest.raises(ValueError, match="hidden_errors"):
        dexmpc.run_loop(LIFT_TASK, 0.1, hidden_errors="some")
    with pytest.raises(TypeError, match="callback"):
        dexmpc.run_loop(LIFT_TASK, 0.1, callback=3)


def test_a_missing_log_is_named(tmp_path):
    with pytest.raises(dexmpc.InputError, match="no_log_here"):
        dexmpc.load_log(str(tmp_path / "no_log_here"))
    with pytest.raises(dexmpc.InputError, match="run.csv: required file is missing"):
        dexmpc.load_log(str(tmp_path))
