"""Bad input raises a Python exception naming the file (dexmpc.InputError, a ValueError), not a
crash."""

import subprocess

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


def test_a_bound_is_enforced_alike_from_python_and_the_command_line(dexmpc_binary):
    # the run options' table checks both: the same option refused with the same words
    for keyword, flag, value in [("object_mass", "--object-mass", 20.0), ("mocap_latency", "--mocap-latency", -0.01),
                                 ("feedforward", "--feedforward", 1.5)]:
        with pytest.raises(ValueError) as error:
            dexmpc.run_loop(LIFT_TASK, 0.1, **{keyword: value})
        message = str(error.value)
        assert message.startswith(keyword + ": ") and "its m" in message, message
        run = subprocess.run([dexmpc_binary, "experiment", "lift-drop", "--no-report", flag, repr(value)],
                             capture_output=True, text=True, timeout=60)
        assert run.returncode != 0
        assert message in run.stderr, run.stderr


def test_python_refuses_a_value_out_of_range_of_the_wrong_type_or_of_the_command_line_alone():
    with pytest.raises(ValueError, match=r"object_mass: 0 kg is below its minimum 0.001 kg"):
        dexmpc.run_loop(LIFT_TASK, 0.1, object_mass=0)
    with pytest.raises(TypeError, match="mass_identification"):
        dexmpc.run_loop(LIFT_TASK, 0.1, mass_identification=0)
    with pytest.raises(TypeError, match="unknown option 'mode'"):
        dexmpc.run_loop(LIFT_TASK, 0.1, mode="realtime")
