"""dexmpc.Planner: the lift task planned from its initial state gives the plan of
`dexmpc plan --out` to the bit; its shapes, reports and errors."""

import csv
import math
import subprocess

import numpy as np
import pytest

import dexmpc
from conftest import FOLLOWER_TASK, LIFT_TASK

ITERATIONS = 3
THREADS = 2


def read_cli_plan(path):
    """plan.csv read with the csv module: states, controls and gains as arrays."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, rows = rows[0], rows[1:]
    values = np.array([[float(x) for x in row] for row in rows])

    def columns(prefix):
        return values[:, [i for i, name in enumerate(header) if name.startswith(prefix)]]

    return columns("state_"), columns("ctrl_"), columns("gain_"), values[:, header.index("time")]


def test_plan_equals_the_command_lines_plan_to_the_bit(tmp_path, dexmpc_binary):
    task = dexmpc.Task(LIFT_TASK)
    planner = dexmpc.Planner(task, threads=THREADS)
    planner.set_state(task.initial_state())
    planner.iterate(ITERATIONS)

    out = tmp_path / "plan.csv"
    subprocess.run([dexmpc_binary, "plan", LIFT_TASK, "--iterations", str(ITERATIONS), "--threads",
                    str(THREADS), "--out", str(out)], check=True, capture_output=True)
    states, controls, gains, times = read_cli_plan(out)

    n = planner.horizon
    assert states.shape == (n + 1, task.nx)
    assert np.array_equal(planner.states, states)
    assert np.array_equal(planner.controls, controls[:n])
    assert np.array_equal(planner.gains.reshape(n, -1), gains[:n])
    assert np.array_equal(planner.times, times)
    # the last knot has no controls or gains
    assert np.isnan(controls[n]).all() and np.isnan(gains[n]).all()


def test_qpos_and_qvel_give_the_plan_of_the_state_vector():
    task = dexmpc.Task(LIFT_TASK)
    x = task.initial_state()
    a = dexmpc.Planner(task, threads=1, horizon=10)
    a.set_state(x, time=0.5)
    a.iterate(2)
    b = dexmpc.Planner(task, threads=1, horizon=10)
    b.set_state(x[:task.nq], x[task.nq:task.nq + task.nv], time=0.5)
    b.iterate(2)
    assert np.array_equal(a.states, b.states)
    assert np.array_equal(a.gains, b.gains)
    assert a.times[0] == 0.5


def test_shapes_and_reports():
    task = dexmpc.Task(LIFT_TASK)
    assert (task.nq, task.nv, task.nu, task.horizon, task.timestep) == (19, 18, 12, 30, 0.01)
    assert task.nx == task.nq + task.nv + task.na and task.ndx == 2 * task.nv + task.na
    planner = dexmpc.Planner(task, threads=2, horizon=8)
    planner.set_state(task.initial_state())
    reports = planner.iterate(2)
    assert len(reports) == 2
    for r in reports:
        assert math.isfinite(r["cost"]) and r["total_ms"] > 0
        assert {"warm_start_cost", "alpha", "regularization", "rollout_ms", "derivatives_ms", "backward_ms",
                "forward_ms", "line_search_rollouts"} <= r.keys()
    assert reports[1]["cost"] <= reports[0]["warm_start_cost"]
    assert planner.states.shape == (9, task.nx)
    assert planner.controls.shape == (8, task.nu)
    assert planner.gains.shape == (8, task.nu, task.ndx)
    assert planner.contact_forces.shape == (8, task.nv)
    assert planner.cost == reports[-1]["cost"]
    # the object's height in the planned states
    z = planner.states[:, task.qpos_index("object") + 2]
    assert np.all((z > 0) & (z < 0.3))


def test_errors_are_python_exceptions():
    task = dexmpc.Task(LIFT_TASK)
    planner = dexmpc.Planner(task)
    with pytest.raises(ValueError, match="set_state"):
        planner.iterate()
    with pytest.raises(ValueError, match="iterate"):
        planner.states
    with pytest.raises(ValueError, match="state: expected 37 values, got 3"):
        planner.set_state([1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="qvel"):
        planner.set_state(np.zeros(task.nq), np.zeros(3))
    with pytest.raises(ValueError, match="mocap_pos"):
        planner.set_state(task.initial_state(), mocap_pos=np.zeros(2))
    with pytest.raises(ValueError, match="mocap_vel"):
        planner.set_state(task.initial_state(), mocap_vel=np.zeros(2))
    with pytest.raises(ValueError, match="horizon"):
        dexmpc.Planner(task, horizon=0)
    with pytest.raises(dexmpc.InputError, match="nonexistent_joint"):
        task.qpos_index("nonexistent_joint")


def test_a_moving_target_is_planned_for_where_it_will_be():
    """mocap_vel moves the target over the horizon: the slider of tests/common/follower_task.xml,
    following a target moving at 0.2 m/s, plans to be near where the target will be at the
    horizon's end, 6 cm on."""
    task = dexmpc.Task(FOLLOWER_TASK)
    ends = {}
    for speed in (0.0, 0.2):
        velocity = np.zeros((task.nmocap, 3))
        velocity[task.mocap_index("target"), 0] = speed
        planner = dexmpc.Planner(task, threads=1)
        planner.set_state(np.zeros(task.nx), time=1.0, mocap_vel=velocity)
        planner.iterate(10)
        ends[speed] = planner.states[-1][task.qpos_index("slider")]
    assert abs(ends[0.0]) < 1e-3
    assert abs(ends[0.2] - 0.06) < 0.006
    with pytest.raises(dexmpc.InputError, match="is not a mocap body"):
        task.mocap_index("cart")


def test_the_identified_object_is_planned_with():
    """set_object gives the planner's model the held object's mass and radius: a NaN keeps the
    value in force, and a heavier object changes the plan."""
    task = dexmpc.Task(LIFT_TASK)
    x = task.initial_state()
    light = dexmpc.Planner(task, threads=1, horizon=10)
    heavy = dexmpc.Planner(task, threads=1, horizon=10)
    model_mass = heavy.object_mass
    assert heavy.object_radius_change == 0
    heavy.set_object(mass=0.4, radius_change=0.001)
    assert heavy.object_mass == 0.4
    assert heavy.object_radius_change == 0.001
    heavy.set_object()  # NaN: both kept
    assert heavy.object_mass == 0.4
    assert heavy.object_radius_change == 0.001
    assert model_mass != 0.4 and light.object_mass == model_mass
    for planner in (light, heavy):
        planner.set_state(x)
        planner.iterate(2)
    assert not np.array_equal(light.controls, heavy.controls)
